"""Issue 20's CLI rough edges, as a user meets them (real processes): a closed pipe, a file that is
not a serial port, a folder to `gs solve`, a maze with nothing to solve, the outcome of
`gs run --wait` and its `--record`, what an `emu://` board keeps, the HELLO wait's message."""
from __future__ import annotations

import os
import pty
import subprocess
import sys
import time

import pytest

from emulator.device.pty_port import PtyPort
from emulator.device.server import Emulator, EmulatorOptions
from emulator.maze import generate_maze, load_maze, maze_bytes
from emulator.maze.model import Maze
from emulator.maze.validate import structure_problems
from groundstation.cli import main
from groundstation.link.recording import RecordingReader, RecordKind

pytestmark = pytest.mark.timeout(120)

GS = [sys.executable, "-c", "import sys; from groundstation.cli import main; sys.exit(main())"]
WALL_LESS_2X2 = "o---o---o\n|       |\no   o   o\n|       |\no---o---o\n"


def gs(*args: str, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run(GS + [*args], capture_output=True, text=True, timeout=90, **kwargs)


@pytest.fixture
def fast_emulator():
    emulator = Emulator(EmulatorOptions(maze="paper-4x4", seed=2, fast=True), PtyPort()).start()
    yield emulator          # pytest runs the rest after a failed test too
    emulator.stop()


@pytest.mark.parametrize("argv", [("maze", "list"), ("solve", "paper-4x4", "--json")])
def test_a_reader_that_stops_early_ends_the_command_quietly(argv):
    process = subprocess.Popen(GS + list(argv), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()          # like `| head` that has read what it wanted
    try:
        _, stderr = process.communicate(timeout=60)
    finally:
        process.kill()
    assert b"Traceback" not in stderr and b"BrokenPipe" not in stderr, stderr.decode()
    assert process.returncode == 141


def test_a_file_or_folder_as_port_says_it_is_not_a_serial_port(tmp_path, capsys):
    regular = tmp_path / "notes.txt"
    regular.write_text("not a board\n")
    done = gs("params", str(regular), "list")            # as a user runs it
    assert done.returncode == 2, done
    assert "is a regular file, not a serial port" in done.stderr and "gs ports" in done.stderr
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
    assert regular.read_text() == "not a board\n"       # never opened for writing
    for port, what in ((str(tmp_path), "is a folder"), ("/dev/null", "is not a serial port")):
        assert main(["params", port, "list"]) == 2       # the same code, in this process
        error = capsys.readouterr().err
        assert what in error and "gs ports" in error and "ioctl" not in error, error


def test_solve_takes_a_folder_of_mazes_and_says_what_to_do_with_an_empty_one(tmp_path):
    folder = tmp_path / "mazes"
    folder.mkdir()
    (folder / "a-paper.txt").write_bytes(maze_bytes(load_maze("paper-4x4")))
    (folder / "b-six.txt").write_bytes(maze_bytes(generate_maze(6, 3)))
    (folder / "notes.md").write_text("not a maze\n")
    done = gs("solve", str(folder))
    assert done.returncode == 0, done.stderr
    rows = done.stdout.splitlines()[1:]
    assert [row.split()[-1] for row in rows] == [str(folder / "a-paper.txt"),
                                                 str(folder / "b-six.txt")]
    empty = tmp_path / "empty"
    empty.mkdir()
    done = gs("solve", str(empty))
    assert done.returncode == 1
    assert "a folder without maze files" in done.stdout and "*.txt" in done.stdout


def test_maze_check_refuses_a_maze_with_nothing_to_solve(tmp_path):
    wall_less = tmp_path / "wall-less.txt"
    wall_less.write_text(WALL_LESS_2X2)
    done = gs("maze", "check", str(wall_less), "paper-4x4")
    assert done.returncode == 1
    bad, good = done.stdout.splitlines()
    assert "the start (0,0) is inside the goal" in bad and "no cell is marked 'G'" in bad, bad
    assert not bad.endswith("ok") and good.endswith(": ok")


def test_an_open_outer_wall_is_named_where_it_is_open():
    maze = Maze(3, 2)                                 # no walls at all, the goal marked apart
    maze.goal = frozenset({(2, 1)})
    problems = structure_problems(maze)
    assert problems and "outer wall is open at 10 places" in problems[0]
    assert "(0,1) N" in problems[0] and "(0,0) S" in problems[0]
    assert structure_problems(load_maze("paper-4x4")) == []


def test_run_wait_ends_with_the_outcome_and_records_the_session(fast_emulator, tmp_path):
    recording = tmp_path / "explore.rec"
    done = gs("run", fast_emulator.port.path, "explore", "--wait", "--record", str(recording))
    assert done.returncode == 0, done.stderr
    last = done.stdout.splitlines()[-1]
    assert last.startswith("explore: finished OK"), done.stdout
    assert "reached the goal at (" in last and " cells, " in last and " s" in last, last
    reader = RecordingReader(recording)
    assert reader.check_format()["port"] == fast_emulator.port.path
    kinds = [record.kind for record in reader]
    assert kinds.count(RecordKind.RX_FRAME) > 20 and RecordKind.TX_FRAME in kinds
    assert f"to {recording}" in done.stderr


def test_an_emu_board_says_it_ends_with_the_command():
    done = gs("params", "emu://paper-4x4", "set", "kp_straight", "2")
    assert done.returncode == 0, done.stderr
    assert "kp_straight = 2" in done.stdout and "it ends now" in done.stdout
    assert "gs emulate --headless" in done.stdout and "save` keeps it" not in done.stdout
    run = gs("run", "emu://paper-4x4", "explore")
    assert run.returncode == 0 and "stops with it" in run.stderr and "--wait" in run.stderr


def test_connect_says_what_it_waits_for_before_the_tui_takes_the_screen():
    board_master, board_slave = pty.openpty()        # a port where no board ever answers
    terminal_master, terminal_slave = pty.openpty()  # gs's own terminal: so it would open the TUI
    port = os.ttyname(board_slave)
    try:
        started = time.monotonic()
        done = subprocess.run(GS + ["connect", port, "--hello-timeout", "1"],
                              stdin=terminal_slave, stdout=terminal_slave,
                              stderr=subprocess.PIPE, text=True, timeout=60)
        assert time.monotonic() - started < 30
    finally:
        for descriptor in (board_master, board_slave, terminal_master, terminal_slave):
            os.close(descriptor)
    assert done.returncode == 2
    first, error = done.stderr.splitlines()[:2]
    assert first == (f"connecting to {port}... (waiting up to 1 s for the "
                     "board's HELLO)")
    assert "HELLO" in error
