"""Switch the maze of the emulator the TUI is attached to, from the maze editor: `gs emulate`'s
(handed to the TUI) or `gs connect emu://MAZE`'s (the link's in-process emulator).

The emulator reboots its board in the new maze (`Emulator.switch_maze`); the TUI forgets what it
had learned, draws the new maze's true walls, and reads the parameters again (the board's maze
size and goal now come from the new maze). A maze with nothing to solve or an open border is
refused, saying why.
"""
from __future__ import annotations

import threading

from emulator.maze.validate import shortest_path_cells, structure_problems
from groundstation.tui import view_for_maze
from groundstation.tui.timeline_source import put_view_in_place

EDITED_MAZE_NAME = "edited-in-the-tui"


def put_maze_in_emulator(app, maze) -> str:
    """What happened, for the status line."""
    source = app.source
    emulator = getattr(source, "emulator", None)
    if emulator is None:
        return ("no emulator to put it in: `gs emulate` and `gs connect emu://MAZE` run one in "
                "this process; a real board (or another process's pty) stands in its own maze")
    problems = structure_problems(maze)
    if shortest_path_cells(maze) is None:
        problems.append("the goal cannot be reached from the start")
    if problems:
        return "not put in the emulator: " + "; ".join(problems)
    maze.name = maze.name if maze.name and maze.name != "learned map" else EDITED_MAZE_NAME
    emulator.switch_maze(maze, maze.name)
    source.true_maze = maze
    put_view_in_place(app.view, view_for_maze(maze))
    threading.Thread(target=_read_parameters, args=(source,), name="tui-params",
                     daemon=True).start()
    return (f"the emulator now runs in {maze.name} ({maze.width}x{maze.height}); its board "
            "rebooted, the learned map is reset")


def _read_parameters(source) -> None:
    try:
        source.list_params()
    except Exception:     # the Params tab's Read all says why, if the user asks
        pass
