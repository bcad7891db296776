"""The TUI through Textual's pilot, on scripted data: keys, maze view, parameters."""
from __future__ import annotations

import asyncio

import pytest

import protocol
from groundstation.tui.app import GroundStationApp
from groundstation.tui.model import RobotView
from groundstation.tui.widgets.maze_view import MazeView, render_maze
from tests.tui_sources import ScriptedSource

pytestmark = pytest.mark.timeout(60)


def four_by_four_view() -> RobotView:
    view = RobotView()
    view.resize(4, 4)
    view.set_goal(3, 3, 1, 1)
    return view


async def settle(pilot, app, predicate, timeout_s: float = 5.0) -> None:
    deadline = asyncio.get_running_loop().time() + timeout_s
    while not predicate():
        if asyncio.get_running_loop().time() > deadline:
            raise AssertionError("condition not reached in time")
        await pilot.pause(0.05)


async def test_keys_send_commands_and_estop_is_always_bound():
    source = ScriptedSource()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(100, 40)) as pilot:
        await pilot.press("e")
        await settle(pilot, app, lambda: ("explore", 0, None) in source.calls)
        await pilot.press("s")
        await settle(pilot, app, lambda: ("stop",) in source.calls)
        await pilot.press("space")
        await settle(pilot, app, lambda: ("estop",) in source.calls)
        # the emergency stop works from the other tabs too
        await pilot.press("3")
        source.calls.clear()
        await pilot.press("space")
        await settle(pilot, app, lambda: ("estop",) in source.calls)
        footer_keys = {key for key, b in app.active_bindings.items() if b.binding.show}
        assert "space" in footer_keys


async def test_maze_view_fills_in_as_walls_are_learned():
    source = ScriptedSource()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(100, 40)) as pilot:
        before = render_maze(app.view).plain
        # cell (1, 0): walls S and E known present, N and W known absent
        walls = 0x4 | 0x2 | 0xF0
        source.deliver(protocol.Walls(cell_x=1, cell_y=0, walls=walls, flood=4))
        source.deliver(protocol.Telemetry(time_ms=100, cell_x=1, cell_y=0, heading=1))
        await settle(pilot, app, lambda: app.view.walls[1] == walls)
        after = render_maze(app.view).plain
        assert before != after
        bottom = after.splitlines()[-1]          # the south border row
        assert bottom[4:9] == "·━━━·"             # the known south wall of (1, 0)
        robot_row = after.splitlines()[-2]
        assert "▶" in robot_row[4:9]               # the robot in (1, 0) facing east
        # the neighbour to the east learned the shared wall
        assert app.view.walls[2] & (16 << 3) and app.view.walls[2] & 8
        await pilot.press("w")
        assert app.query_one(MazeView).show_flood


async def test_parameter_edit_is_validated_then_read_back():
    source = ScriptedSource()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("3")
        pane = app.query_one("#params-pane")
        pane.read_all()
        await settle(pilot, app, lambda: len(app.view.params) == len(protocol.PARAMS))
        pane.selected = "kp_straight"
        field = app.query_one("#param-input")
        field.value = "999"        # outside 0..50: refused before sending
        await field.action_submit()
        await pilot.pause(0.1)
        assert not [c for c in source.calls if c[0] == "set_param"]
        status = str(app.query_one("#param-status").render())
        assert "outside" in status and "kp_straight" in status
        field.value = "2.0"
        await field.action_submit()
        await settle(pilot, app, lambda: ("set_param", "kp_straight", 2.0) in source.calls)
        await settle(pilot, app, lambda: "read back" in str(app.query_one("#param-status").render()))
        index = [p.name for p in protocol.PARAMS].index("kp_straight")
        # the PARAM_VALUE the board sent travels as its own message: it may land after the status
        await settle(pilot, app, lambda: app.view.params[index].value == 2.0)
