"""The maze editor puts a maze in the running emulator (`gs emulate`'s wiring: an emulator behind a
pty, the TUI's link on the pty): a maze with nothing to solve is refused; a solvable one reboots
the board in it, the TUI draws its walls and reads the new size and goal from the board (pilot,
real emulator and link)."""
from __future__ import annotations

import pytest

from emulator.device.pty_port import PtyPort
from emulator.device.server import Emulator, EmulatorOptions
from emulator.maze import load_maze
from emulator.maze.model import Maze
from groundstation.link import BoardClient, Link
from groundstation.tui import view_for_maze
from groundstation.tui.app import GroundStationApp
from groundstation.tui.screens.maze_editor import MazeEditorScreen
from groundstation.tui.source import ClientSource
from tests.tui_sources import wait_for

pytestmark = pytest.mark.timeout(90)


@pytest.fixture
def emulated_board(tmp_path):
    emulator = Emulator(EmulatorOptions(maze="paper-4x4", seed=4, speed=3,
                                        eeprom=str(tmp_path / "eeprom.json")), PtyPort()).start()
    link = Link(emulator.port.path)
    link.open(wait=True)
    client = BoardClient(link)
    yield emulator, client
    client.close()
    link.close()
    emulator.stop()


def five_by_five() -> Maze:
    maze = Maze.bordered(5, 5, goal=frozenset({(4, 4)}))
    maze.set_wall(0, 0, maze.start_heading.right())      # (0,0) E: the start opens north only
    maze.start_marked = maze.goal_marked = True
    return maze


async def test_the_editor_puts_a_solvable_maze_in_the_running_emulator(emulated_board):
    emulator, client = emulated_board
    paper = load_maze("paper-4x4")
    source = ClientSource(client, true_maze=paper)
    source.emulator = emulator
    app = GroundStationApp(source, view_for_maze(paper))
    async with app.run_test(size=(120, 40)) as pilot:
        view = app.view
        await wait_for(pilot, lambda: view.telemetry is not None and len(view.params) > 40, 20,
                       "telemetry and the parameters")
        boot_before = view.hello.boot_count
        await pilot.press("ctrl+e")
        await wait_for(pilot, lambda: isinstance(app.screen, MazeEditorScreen), 5, "the editor")
        editor = app.screen
        editor.set_maze(Maze.bordered(2, 2), "a 2x2")     # the default goal covers the start
        await pilot.press("E")
        assert editor.last_message.startswith("not put in the emulator: the start (0,0) is "
                                              "inside the goal"), editor.last_message
        assert emulator.board.robot.maze == paper
        editor.set_maze(five_by_five(), "a 5x5")
        await pilot.press("E")
        assert "now runs in edited-in-the-tui (5x5)" in editor.last_message, editor.last_message
        assert emulator.board.robot.maze == five_by_five()
        assert emulator.board.maze_name == "edited-in-the-tui"
        await wait_for(pilot, lambda: view.hello is not None and view.hello.boot_count > boot_before,
                       10, "the board's new HELLO")
        assert (view.hello.maze_width, view.hello.maze_height) == (5, 5)
        await wait_for(pilot, lambda: {p.name: p.value for p in view.params.values()}.get(
            "maze_width") == 5, 10, "the parameters read again")
        assert (view.width, view.height) == (5, 5) and view.goal == frozenset({(4, 4)})
        assert view.true_walls == [five_by_five().cell_walls(i % 5, i // 5) for i in range(25)]
        assert sum(1 for b in view.walls if b & 0xF0) <= 1      # what was learned is forgotten
        assert source.true_maze == five_by_five()


async def test_the_editor_switches_the_maze_of_an_emu_url_board():
    """`gs connect emu://paper-4x4`'s wiring: the link's own in-process emulator, not handed to
    the TUI (connect.py builds ClientSource(client, true_maze=...)); E switches its maze too."""
    paper = load_maze("paper-4x4")
    link = Link("emu://paper-4x4?seed=4&speed=3")
    link.open(wait=True)
    client = BoardClient(link)
    try:
        emulator = link.in_process_emulator
        assert emulator is not None
        source = ClientSource(client, true_maze=paper)
        app = GroundStationApp(source, view_for_maze(paper))
        async with app.run_test(size=(120, 40)) as pilot:
            view = app.view
            await wait_for(pilot, lambda: view.telemetry is not None, 20, "telemetry")
            boot_before = view.hello.boot_count
            await pilot.press("ctrl+e")
            await wait_for(pilot, lambda: isinstance(app.screen, MazeEditorScreen), 5, "editor")
            editor = app.screen
            editor.set_maze(five_by_five(), "a 5x5")
            await pilot.press("E")
            assert "now runs in edited-in-the-tui (5x5)" in editor.last_message, editor.last_message
            assert link.in_process_emulator is emulator       # the same board, rebooted
            assert emulator.board.robot.maze == five_by_five()
            await wait_for(pilot, lambda: view.hello.boot_count > boot_before, 10, "new HELLO")
            assert (view.hello.maze_width, view.hello.maze_height) == (5, 5)
            assert (view.width, view.height) == (5, 5)
    finally:
        client.close()
        link.close()


def test_without_an_emulator_e_says_which_commands_have_one():
    """A source with no emulator (a real board, another process's pty): E names the commands
    that run one, and the maze stays where it is."""
    from types import SimpleNamespace

    from groundstation.tui.emulator_maze import put_maze_in_emulator
    from tests.tui_sources import ScriptedSource

    view = view_for_maze(load_maze("paper-4x4"))
    said = put_maze_in_emulator(SimpleNamespace(source=ScriptedSource(), view=view), five_by_five())
    assert said.startswith("no emulator to put it in: `gs emulate` and `gs connect emu://MAZE` "
                           "run one"), said
    assert (view.width, view.height) == (4, 4)
