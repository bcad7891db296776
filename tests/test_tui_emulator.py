"""The TUI through Textual's pilot against the real emulator (in-process emu:// port)."""
from __future__ import annotations


import pytest

from emulator.maze import load_maze
from groundstation.link import BoardClient, Link
from groundstation.tui import view_for_maze
from groundstation.tui.app import GroundStationApp
from groundstation.tui.source import ClientSource
from tests.tui_sources import wait_for

pytestmark = pytest.mark.timeout(120)


@pytest.fixture
def emulated_client(tmp_path):
    link = Link(f"emu://paper-4x4?seed=3&speed=3&eeprom={tmp_path / 'eeprom.json'}")
    link.open(wait=True)
    client = BoardClient(link)
    try:
        yield client
    finally:
        client.close()
        link.close()




async def test_keys_run_the_emulated_robot_and_the_maze_fills_in(emulated_client):
    maze = load_maze("paper-4x4")
    source = ClientSource(emulated_client, true_maze=maze)
    app = GroundStationApp(source, view_for_maze(maze))
    async with app.run_test(size=(100, 40)) as pilot:
        view = app.view
        await wait_for(pilot, lambda: view.telemetry is not None, 10, "telemetry")
        known_before = sum(1 for b in view.walls if b & 0xF0)
        await pilot.press("e")
        await wait_for(pilot, lambda: view.phase_name() == "SEARCH", 10, "the search to start")
        await wait_for(pilot, lambda: sum(1 for b in view.walls if b & 0xF0) > known_before + 2,
                       30, "walls to be learned")
        await pilot.press("space")      # emergency stop
        await wait_for(pilot, lambda: view.telemetry.flags & 0x08, 5, "the estop flag")
        await wait_for(pilot, lambda: view.telemetry.pwm_left == 0 and view.telemetry.pwm_right == 0,
                       5, "the motors to stop")
        assert "EMERGENCY STOP" in app.sub_title
        await pilot.press("s")
        await wait_for(pilot, lambda: not view.telemetry.flags & 0x08, 5, "stop to clear the estop")


CELL_MM = 180.0
HEADING_UNIT = ((0, 1), (1, 0), (0, -1), (-1, 0))       # N, E, S, W


def offset_from_centre_mm(telemetry) -> float:
    """How far the robot is ahead (+) or behind (-) the centre of the cell it is in, along its heading."""
    dx, dy = HEADING_UNIT[telemetry.heading % 4]
    centre_x, centre_y = (telemetry.cell_x + 0.5) * CELL_MM, (telemetry.cell_y + 0.5) * CELL_MM
    return (telemetry.pose_x_mm - centre_x) * dx + (telemetry.pose_y_mm - centre_y) * dy


def last_event(view):
    """A mark in the view's events (a bounded deque: indices shift once it is full)."""
    return view.events[-1] if view.events else None


def kinds_since(view, mark) -> list[str]:
    """The kinds of the events after `mark` (last_event's answer; None: all of them)."""
    from groundstation.tui.model import EVENT_ENUM
    events = list(view.events)
    start = 0
    for i in range(len(events) - 1, -1, -1):
        if events[i] is mark:
            start = i + 1
            break
    return [EVENT_ENUM.name_of(event.kind) for event in events[start:]]


def check_flood_after_the_run(view, maze) -> None:
    """The overlay after a paper-4x4 run: the goal 0, every pair of cells with a side not known
    to be a wall between them 1 apart (the grid is bipartite), the robot's cell aside."""
    from tests.test_tui_live import shown_flood
    values = shown_flood(view)
    robot = (view.telemetry.cell_x, view.telemetry.cell_y)
    for goal in maze.goal:
        assert values[goal] == 0 or goal == robot, values
    for (x, y), value in values.items():
        for side, (dx, dy) in enumerate(((0, 1), (1, 0))):       # N and E of each cell
            other = (x + dx, y + dy)
            if other not in values or robot in ((x, y), other):
                continue
            if not view.cell_byte(x, y) & (1 << side):
                assert abs(values[other] - value) == 1, ((x, y), other, values)


async def run_to_its_end(pilot, view, key: str) -> list[str]:
    """Press `key` (a run), wait for its end; the events of the run, none a failure or a collision."""
    first = last_event(view)
    await pilot.press(key)
    await wait_for(pilot, lambda: {"RUN_FINISHED", "RUN_FAILED"} & set(kinds_since(view, first)),
                   40, f"the run of {key!r} to end")
    kinds = kinds_since(view, first)
    assert "RUN_FAILED" not in kinds and "COLLISION" not in kinds, kinds
    return kinds


async def test_stop_mid_move_then_return_and_speed_run_drive_from_the_cell_centre(tmp_path):
    """Issue 20, defect 5: explore, `d`, space, `s`, `r`, `f` on paper-4x4. An emergency stop
    between two cell centres left the robot off the centre the controller held; the return and the
    speed run then started from there as if it stood square in the centre: collisions with walls,
    failed runs, the robot pushing a wall. Now the next run first drives back to that centre."""
    link = Link(f"emu://paper-4x4?seed=3&speed=5&eeprom={tmp_path / 'eeprom.json'}")
    link.open(wait=True)
    client = BoardClient(link)
    maze = load_maze("paper-4x4")
    app = GroundStationApp(ClientSource(client, true_maze=maze), view_for_maze(maze))
    try:
        async with app.run_test(size=(100, 40)) as pilot:
            view = app.view
            await wait_for(pilot, lambda: view.telemetry is not None, 10, "telemetry")
            await pilot.press("e")                              # learn the maze: a path is proven
            await wait_for(pilot, lambda: "RUN_FINISHED" in kinds_since(view, None), 40,
                           "the exploration to finish")
            await pilot.pause(0.3)
            await pilot.press("w")                              # defect 3: the current flood
            check_flood_after_the_run(view, maze)
            await pilot.press("w")
            await pilot.press("d")
            # the emergency stop while driving, well away from a cell centre
            await wait_for(pilot, lambda: view.telemetry.state == 3
                           and abs(offset_from_centre_mm(view.telemetry)) > 40, 20,
                           "a forward move between two centres")
            await pilot.press("space")
            await wait_for(pilot, lambda: view.telemetry.flags & 0x08, 5, "the estop flag")
            await pilot.press("s")
            await wait_for(pilot, lambda: not view.telemetry.flags & 0x08, 5, "the stop")
            kinds = await run_to_its_end(pilot, view, "r")
            assert "START_REACHED" in kinds, kinds
            await pilot.pause(0.3)
            home = view.telemetry
            assert (home.cell_x, home.cell_y) == (0, 0)
            assert abs(home.pose_x_mm - 90) < 20 and abs(home.pose_y_mm - 90) < 20, home
            kinds = await run_to_its_end(pilot, view, "f")
            assert "GOAL_REACHED" in kinds, kinds
    finally:
        client.close()
        link.close()
