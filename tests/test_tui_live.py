"""The live TUI's truthfulness and discoverability (issue 20): the flood overlay and the planned
path come from the known map (defects 3 and 7), the status line follows the run to its end
(defect 4), a lost link and a latched emergency stop show a banner (defect 8), the parameter
buttons are on screen and a mistyped name gets "did you mean" (defect 7), and the help screen and
the palette list every key and command. Pilot tests key by key, each failing on the old code."""
from __future__ import annotations

import io
import json

import pytest
from rich.console import Console

import protocol
from emulator.maze import load_maze
from groundstation.tui import view_for_maze
from groundstation.tui.app import COMMANDS, GroundStationApp
from groundstation.tui.model import EVENT_ENUM, PHASE_ENUM
from groundstation.tui.widgets.maze_view import render_maze
from tests.test_tui_app import four_by_four_view, settle
from tests.tui_sources import ScriptedSource

pytestmark = pytest.mark.timeout(60)


def learned_view(maze_name: str):
    """A view of `maze_name` whose map is fully learned, as after a run, with the flood values
    the board sent along (each from the moment its cell was sensed: stale, here all 1)."""
    maze = load_maze(maze_name)
    view = view_for_maze(maze)
    return maze, view


def deliver_learned_map(source, maze, stale_flood: int = 1) -> None:
    for y in range(maze.height):
        for x in range(maze.width):
            source.deliver(protocol.Walls(cell_x=x, cell_y=y, walls=maze.cell_walls(x, y) | 0xF0,
                                          flood=stale_flood))


def shown_flood(view) -> dict:
    """The flood values as drawn (scale 1): (x, y) -> int, or None for '·'."""
    lines = render_maze(view, show_flood=True).plain.splitlines()
    values = {}
    for y in range(view.height):
        line = lines[(view.height - 1 - y) * 2 + 1]
        for x in range(view.width):
            text = line[4 * x + 1:4 * x + 4].strip()
            values[(x, y)] = int(text) if text.isdigit() else None
    return values


def open_neighbours(maze, x, y):
    from emulator.maze.model import Direction
    for d in Direction:
        if not maze.has_wall(x, y, d):
            yield maze.neighbour(x, y, d)


async def test_flood_overlay_is_the_current_flood_of_the_target():
    """Defect 3: the overlay showed each cell's value from when it was last sensed (the goal 1).
    Now the host floods the known map: the goal 0, open neighbours differ by exactly 1, and the
    view says the target."""
    maze, view = learned_view("paper-4x4")
    source = ScriptedSource()
    app = GroundStationApp(source, view)
    async with app.run_test(size=(120, 40)) as pilot:
        deliver_learned_map(source, maze)
        source.deliver(protocol.Telemetry(time_ms=100, cell_x=0, cell_y=0, heading=0, phase=6))
        await settle(pilot, app, lambda: app.view.plan is not None and app.view.walls[0] & 0xF0)
        await pilot.pause(0.2)
        await pilot.press("w")
        values = shown_flood(app.view)
        for goal in maze.goal:
            assert values[goal] == 0, values
        for (x, y), value in values.items():
            if (x, y) == (0, 0):
                continue                     # the robot's arrow
            for neighbour in set(open_neighbours(maze, x, y)) - {(0, 0)}:
                assert abs(values[neighbour] - value) == 1, ((x, y), neighbour, values)
        await pilot.pause(0.1)
        title = str(app.query_one("#maze").border_title)
        assert "flood to goal (1,2)" in title, title


async def test_planned_path_is_drawn_and_follows_the_phase():
    """Defect 7: RobotView.path was never filled. The path runs downhill from the robot to the
    target; while returning, the target is the start."""
    maze, view = learned_view("paper-4x4")
    source = ScriptedSource()
    app = GroundStationApp(source, view)
    async with app.run_test(size=(120, 40)) as pilot:
        deliver_learned_map(source, maze)
        source.deliver(protocol.Telemetry(time_ms=100, cell_x=0, cell_y=0, heading=0))
        await settle(pilot, app, lambda: len(app.view.path) > 1)
        path = app.view.path
        assert path[0] == (0, 0) and path[-1] in maze.goal
        for a, b in zip(path, path[1:]):
            assert b in set(open_neighbours(maze, *a)), path
        assert "•" in render_maze(app.view).plain
        source.deliver(protocol.Telemetry(time_ms=200, cell_x=1, cell_y=2, heading=0,
                                          phase=PHASE_ENUM.value("RETURN")))
        await settle(pilot, app, lambda: app.view.path and app.view.path[-1] == (0, 0))
        assert "start (0,0)" in str(app.query_one("#maze").border_title)


def event(kind: str, time_ms: int, **fields):
    return protocol.Event(kind=EVENT_ENUM.value(kind), time_ms=time_ms, **fields)


async def test_status_line_follows_the_run_to_its_end():
    """Defect 4: "explore (flood fill): running (1 ms)" stayed after RUN_FINISHED."""
    source = ScriptedSource()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(100, 30)) as pilot:
        status = app.query_one("#run-status")
        await pilot.press("e")
        await settle(pilot, app, lambda: ("explore", 0, None) in source.calls)
        source.deliver(event("PHASE_CHANGED", 1000, phase=PHASE_ENUM.value("SEARCH")))
        source.deliver(event("CELL_ENTERED", 1500, count=1))
        source.deliver(event("CELL_ENTERED", 2000, count=2))
        source.deliver(protocol.Telemetry(time_ms=3500, phase=PHASE_ENUM.value("SEARCH")))
        await settle(pilot, app, lambda: "2 cells moved" in str(status.render()))
        text = str(status.render())
        assert "exploration running, phase SEARCH, 2.5 s" in text, text
        source.deliver(event("PHASE_CHANGED", 4000, phase=PHASE_ENUM.value("RETURN")))
        source.deliver(event("RUN_FINISHED", 9000, count=7, turns=3, duration_ms=8000))
        source.deliver(event("PHASE_CHANGED", 9000, phase=PHASE_ENUM.value("FINISHED")))
        await settle(pilot, app, lambda: "RUN_FINISHED" in str(status.render()))
        text = str(status.render())
        assert "exploration ended in RETURN: RUN_FINISHED, 7 cells, 3 turns in 8.0 s" in text
        assert "running" not in app.last_status


class LinkBoard(ScriptedSource):
    def __init__(self) -> None:
        super().__init__()
        self.state = "CONNECTED"

    def link_status(self):
        return self.state, {"frames": 0, "loss_pct": 0.0}


async def test_a_lost_link_and_an_emergency_stop_show_a_banner():
    """Defect 8: a lost link was only "link LOST" in the telemetry panel."""
    source = LinkBoard()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(100, 30)) as pilot:
        banner = app.query_one("#alert")
        await settle(pilot, app, lambda: app.link_state == "CONNECTED", 10)
        assert not banner.display
        source.state = "LOST"
        await settle(pilot, app, lambda: banner.display)
        assert "LINK LOST" in str(banner.render())
        log = "\n".join(str(line) for line in app.query_one("#events").lines)
        assert "link CONNECTED -> LOST" in log
        source.state = "CONNECTED"
        await settle(pilot, app, lambda: not banner.display)
        source.deliver(protocol.Telemetry(time_ms=100, flags=8, phase=7))   # estop latched
        await settle(pilot, app, lambda: banner.display)
        assert "EMERGENCY STOP latched" in str(banner.render())
        assert "Press s to clear it" in str(banner.render())


@pytest.mark.parametrize("size", [(100, 30), (120, 40), (200, 60)])
async def test_params_file_buttons_are_on_screen(size):
    """Defect 7: Save file / Load file were off screen at every width."""
    app = GroundStationApp(ScriptedSource(), four_by_four_view())
    async with app.run_test(size=size) as pilot:
        await pilot.press("3")
        await pilot.pause(0.2)
        screen = app.screen.region
        for button in ("#param-save-file", "#param-load-file", "#param-read", "#param-save"):
            region = app.query_one(button).region
            assert region.area > 0 and screen.contains_region(region), (button, region, screen)


async def test_a_mistyped_name_in_a_params_file_says_did_you_mean(tmp_path):
    source = ScriptedSource()
    app = GroundStationApp(source, four_by_four_view())
    path = tmp_path / "params.json"
    path.write_text(json.dumps({"kp_straigth": 1.5}))
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("3")
        app.query_one("#param-file").value = str(path)
        await pilot.click("#param-load-file")
        await settle(pilot, app, lambda: "not loaded" in str(app.query_one("#param-status").render()))
        assert "did you mean kp_straight" in str(app.query_one("#param-status").render())
        assert not [call for call in source.calls if call[0] == "set_param"]


def test_gs_params_says_did_you_mean_for_a_transposed_name():
    """docs/GROUNDSTATION.md promised it; the old hint only matched names containing the typo."""
    from groundstation.link.errors import ParamError
    from groundstation.link.params import Params

    class Table(Params):
        def __init__(self):
            self._table = {p.name: p for p in protocol.PARAMS}

    with pytest.raises(ParamError, match="did you mean kp_straight"):
        Table().info("kp_straigth")


async def test_help_lists_every_key_and_command():
    app = GroundStationApp(ScriptedSource(), four_by_four_view())
    async with app.run_test(size=(120, 40)) as pilot:
        for key in ("question_mark", "f1"):
            await pilot.press(key)
            await pilot.pause(0.2)
            assert type(app.screen).__name__ == "HelpScreen"
            console = Console(width=120, record=True, file=io.StringIO())
            console.print(app.screen.table)
            text = console.export_text()
            for binding in app.BINDINGS:
                assert binding.description in text, binding
            for key in ("ctrl+q", "tab", "ctrl+p"):            # Textual's own keys too
                assert key in text, key
            for title, _help, _action in COMMANDS:
                assert title in text, title
            await pilot.press("escape")
            await pilot.pause(0.2)
            assert type(app.screen).__name__ != "HelpScreen"
        shown = {b.key for b in app.BINDINGS if b.show}
        assert {"space", "question_mark", "q"} <= shown     # the way to the rest is in the footer


async def test_palette_lists_the_apps_commands_first():
    app = GroundStationApp(ScriptedSource(), four_by_four_view())
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("ctrl+p")
        await pilot.pause(0.5)
        options = app.screen.query_one("CommandList")
        first = [str(options.get_option_at_index(i).prompt) for i in range(3)]
        assert first[0].startswith(COMMANDS[0][0]), first


class GoalBoard(ScriptedSource):
    """A board whose robot stands in the goal after a speed run: a second one is BAD_STATE."""

    def speed_run(self):
        from groundstation.link import BoardRefused
        self._record("speed_run")
        ack = protocol.Ack(acked_type=0, acked_seq=1, result=5, progress_pct=0, detail=-1)
        raise BoardRefused("the board refused COMMAND SPEED_RUN: BAD_STATE", ack)


@pytest.mark.parametrize("cell, expected", [
    ((3, 3), "speed run: refused, the robot is in the goal: press r to return to the start first"),
    ((0, 0), "speed run: refused, no explored path from here to the goal: explore first (e or d), "
             "or r to return to the start")])
async def test_a_refused_speed_run_says_why_and_what_to_press(cell, expected):
    """Defect 6: the hint "e.g. a speed run before exploring" was wrong for a second speed run
    at the goal."""
    source = GoalBoard()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(100, 30)) as pilot:
        source.deliver(protocol.Telemetry(time_ms=100, cell_x=cell[0], cell_y=cell[1], phase=6))
        await settle(pilot, app, lambda: app.view.telemetry is not None)
        await pilot.press("f")
        await settle(pilot, app, lambda: "refused" in app.last_status)
        assert app.last_status == expected


@pytest.mark.parametrize("size", [(100, 30), (200, 60)])
async def test_maze_view_scales_with_the_terminal_and_follows_the_robot(size):
    """Layout: the 16x16 view stayed 65 columns whatever the terminal; when it cannot fit (100x30:
    33 rows needed) the window follows the robot, here in the far corner (14, 13)."""
    maze, view = learned_view("generated-16x16-1")
    small_maze, small_view = learned_view("paper-4x4")
    for chosen in (view, small_view):
        source = ScriptedSource()
        app = GroundStationApp(source, chosen)
        async with app.run_test(size=size) as pilot:
            robot = (14, 13) if chosen is view else (3, 3)
            source.deliver(protocol.Telemetry(time_ms=100, cell_x=robot[0], cell_y=robot[1],
                                              heading=0))
            await settle(pilot, app, lambda: app.view.telemetry is not None)
            await pilot.pause(0.2)
            maze_view = app.query_one("#maze")
            lines = str(maze_view.render()).splitlines()
            assert any("▲" in line for line in lines), lines
            widest = max(len(line) for line in lines)
            assert widest <= maze_view.content_size.width and len(lines) <= maze_view.content_size.height
            if chosen is small_view:
                # 4x4 takes a good part of the space: wider cells than 4 columns a cell
                assert widest >= 0.5 * maze_view.content_size.width, (widest, maze_view.content_size)
            elif size == (100, 30):
                assert " x" in str(maze_view.border_title) and "y" in str(maze_view.border_title)
