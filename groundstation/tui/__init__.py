"""The Textual TUI: dashboard, maze view, plots, parameter editor, calibration, replay.

`run_tui(source, true_maze=None)` opens it on a `BoardSource` (groundstation/tui/source.py):
`ClientSource(client)` for a live board or emulator, `ReplayBoardSource(replay)` for a recording.
The header names what is shown (`title`: the port, "emulator on /dev/pts/N") and starts with a
"● REC FILE" mark while the session is recorded (`recording`). `run(..., emulator=)` hands
`gs emulate`'s emulator to the source, so that the maze editor can switch its maze.
"""
from __future__ import annotations


def view_for_maze(maze=None, width: int = 16, height: int = 16, goal=None):
    """A RobotView sized for the maze (with its true walls beneath, when the maze is known)."""
    from groundstation.tui.model import RobotView

    view = RobotView()
    if maze is not None:
        view.resize(maze.width, maze.height)
        view.goal = frozenset(maze.goal)
        view.true_walls = [maze.cell_walls(i % maze.width, i // maze.width)
                           for i in range(maze.width * maze.height)]
    else:
        view.resize(width, height)
        if goal:
            view.goal = frozenset(goal)
    return view


def header_title(base: str, title: str | None = None, recording=None) -> str:
    """The app's title line, most telling first (Textual cuts a long one at the end): the REC
    mark with the file's name while recording, what is shown, then the app's name."""
    from pathlib import Path

    parts = [f"● REC {Path(recording).name}"] if recording is not None else []
    return " · ".join(parts + ([title] if title else []) + [base])


def run_tui(source, true_maze=None, width: int = 16, height: int = 16, goal=None,
            title: str | None = None, recording=None) -> int:
    from groundstation.tui.app import GroundStationApp

    view = view_for_maze(true_maze or source.true_maze, width, height, goal)
    app = GroundStationApp(source, view)
    app.title = header_title(app.TITLE, title, recording)
    app.run()
    return 0


def run(port: str, true_maze=None, baud: int = 115200, record_path=None,
        title: str | None = None, emulator=None) -> int:
    """Connect to a board (device, pty or URL) and open the TUI on it; LinkError if it fails."""
    from groundstation.link import BoardClient, Link
    from groundstation.tui.source import ClientSource

    link = Link(port, baud)
    link.open(wait=True)
    recorder = None
    try:
        if record_path is not None:
            from groundstation.link import Recorder
            recorder = Recorder(record_path)
            recorder.attach(link)
        client = BoardClient(link)
        hello = link.hello
        source = ClientSource(client, true_maze=true_maze)
        source.emulator = emulator     # gs emulate's own: the maze editor can put a maze in it
        width = getattr(hello, "maze_width", 16) or 16
        height = getattr(hello, "maze_height", 16) or 16
        return run_tui(source, true_maze, width, height, title=title or port,
                       recording=record_path)
    finally:
        if recorder is not None:
            recorder.close()
        link.close()
