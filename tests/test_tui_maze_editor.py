"""The maze editor (ctrl+e): the learned map or the true maze as a maze, walls drawn with keys and
the mouse, start and goal set, checked, saved in the mazefiles text format (pilot)."""
from __future__ import annotations

import pytest

import protocol
from emulator.maze import load_maze
from emulator.maze.model import Direction, Maze
from groundstation.tui import view_for_maze
from groundstation.tui.app import GroundStationApp
from groundstation.tui.learned_maze import maze_from_view
from groundstation.tui.screens.maze_editor import MazeEditorScreen
from tests.tui_sources import ScriptedSource, wait_for

pytestmark = pytest.mark.timeout(60)


def learned_view():
    """A 4x4 view that has seen the start cell only: walls W, S, E known, N known open."""
    view = view_for_maze(None, 4, 4, goal=[(1, 2)])
    view.apply(protocol.Walls(cell_x=0, cell_y=0, walls=0b1110 | 0xF0, flood=3))
    return view


def test_the_learned_map_becomes_a_maze_with_its_unknown_sides_counted():
    maze, unknown = maze_from_view(learned_view())
    assert maze.has_wall(0, 0, Direction.E) and not maze.has_wall(0, 0, Direction.N)
    assert maze.has_wall(1, 0, Direction.W)                        # the same wall, seen from (1,0)
    assert maze.has_wall(3, 3, Direction.N) and maze.has_wall(3, 3, Direction.E)   # the border
    inner_sides = 2 * 4 * 3                                         # 24 in a 4x4
    assert unknown == inner_sides - 2                               # all but (0,0) N and E
    assert maze.goal == frozenset({(1, 2)})


def test_a_side_known_from_one_cell_only_is_not_unknown():
    """A downloaded map (MAP_CHUNK) may hold a wall in one of its two cells only."""
    view = view_for_maze(None, 2, 2, goal=[(1, 1)])
    view.walls[2] = 0b0100 | (1 << 6)          # (0,1) knows its S wall; (0,0) knows nothing
    maze, unknown = maze_from_view(view)
    assert maze.has_wall(0, 0, Direction.N) and maze.has_wall(0, 1, Direction.S)
    assert unknown == 4 - 1                    # a 2x2 has 4 inner sides; one is known


async def test_keys_and_clicks_draw_a_maze_that_is_checked_and_saved(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = GroundStationApp(ScriptedSource(), learned_view())
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("ctrl+e")
        await wait_for(pilot, lambda: isinstance(app.screen, MazeEditorScreen), 5, "the editor")
        editor = app.screen
        await wait_for(pilot, lambda: "learned map" in editor.last_message, 5, "the message")
        assert "22 inner sides never seen" in editor.last_message
        assert editor.maze.has_wall(0, 0, Direction.E)
        await pilot.press("shift+up")                 # (0,0) N: open -> wall
        assert editor.maze.has_wall(0, 0, Direction.N) and editor.maze.has_wall(0, 1, Direction.S)
        await pilot.press("shift+left")               # the border: stays closed
        assert editor.maze.has_wall(0, 0, Direction.W) and "stays closed" in editor.last_message
        await pilot.press("shift+up")                 # back to open
        await pilot.press("right", "up", "up")        # to (1,2)
        assert editor.cursor == (1, 2)
        await pilot.press("G")                        # (1,2) was the goal: removing the last cell
        assert "needs a cell" in editor.last_message and editor.maze.goal == {(1, 2)}
        await pilot.press("right", "G")               # (2,2) joins the goal
        assert editor.maze.goal == {(1, 2), (2, 2)}
        await pilot.press("c")
        assert "shortest path" in editor.last_message
        editor.query_one("#editor-file").value = "drawn.txt"
        await pilot.press("ctrl+s")
        assert f"saved to {tmp_path / 'drawn.txt'}" in editor.last_message
        saved = load_maze(str(tmp_path / "drawn.txt"))
        assert saved == editor.maze
        text = (tmp_path / "drawn.txt").read_text()
        assert text.splitlines()[0] == "o---o---o---o---o" and " S " in text and text.count("G") == 2
        await pilot.press("escape")
        assert not isinstance(app.screen, MazeEditorScreen)

        # the mouse, on a fresh bordered 4x4: rows of the text: 0 the north border, 1 cells y=3,
        # 2 the boundary between y=3 and y=2, ...
        app.push_screen(MazeEditorScreen(Maze.bordered(4, 4)))
        await pilot.pause(0.2)
        editor = app.screen
        await pilot.click("#editor-grid", offset=(6, 2))     # the segment over cell (1,2)
        assert editor.maze.has_wall(1, 2, Direction.N) and editor.maze.has_wall(1, 3, Direction.S)
        await pilot.click("#editor-grid", offset=(8, 3))     # between (1,2) and (2,2)
        assert editor.maze.has_wall(1, 2, Direction.E)
        await pilot.click("#editor-grid", offset=(14, 7))    # inside cell (3,0)
        assert editor.cursor == (3, 0)
        await pilot.click("#editor-grid", offset=(6, 8))     # the south border: stays closed
        assert editor.maze.has_wall(1, 0, Direction.S)
        await pilot.click("#editor-grid", offset=(10, 3))    # inside cell (2,2)
        await pilot.press("t")                               # the exploration's target
        assert app.target == (2, 2) and not isinstance(app.screen, MazeEditorScreen)
        await pilot.press("e")
        await wait_for(pilot, lambda: app.source.calls, 5, "the explore command")
        assert app.source.calls[-1] == ("explore", 0, (2, 2))


async def test_the_true_maze_loads_and_saves_as_the_same_maze(tmp_path):
    source = ScriptedSource()
    source.true_maze = load_maze("paper-4x4")
    app = GroundStationApp(source, view_for_maze(source.true_maze))
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("ctrl+e")
        await wait_for(pilot, lambda: isinstance(app.screen, MazeEditorScreen), 5, "the editor")
        editor = app.screen
        assert editor.maze == source.true_maze
        await pilot.press("c")
        # as `gs maze check --contest paper-4x4` says: solvable in 3, not a contest maze
        assert editor.last_message == ("4x4, shortest path 3: the goal area has 2 entrances, "
                                       "expected exactly 1")
        editor.query_one("#editor-file").value = str(tmp_path / "copy.txt")
        await pilot.press("ctrl+s")
        assert load_maze(str(tmp_path / "copy.txt")) == source.true_maze
        editor.query_one("#editor-file").value = "corpus-07"      # a maze by name, then a file
        await pilot.press("O")
        assert editor.maze == load_maze("corpus-07") and "opened corpus-07" in editor.last_message
        editor.query_one("#editor-file").value = str(tmp_path / "copy.txt")
        await pilot.press("O")
        assert editor.maze == source.true_maze
        editor.query_one("#editor-file").value = str(tmp_path / "missing.txt")
        await pilot.press("O")
        assert editor.last_message.startswith("cannot open") and editor.maze == source.true_maze
