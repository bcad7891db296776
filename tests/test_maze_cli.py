"""`gs maze generate|show|list|check` as a user runs them."""
from __future__ import annotations

import subprocess
import sys

from emulator.maze import contest_problems, load_maze, parse_text


GS = [sys.executable, "-c", "import sys; from groundstation.cli import main; sys.exit(main())"]


def gs(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(GS + [*args], capture_output=True,
                          text=True, timeout=60)


def test_generate_writes_a_valid_contest_maze(tmp_path):
    out = tmp_path / "m.txt"
    done = gs("maze", "generate", "--size", "12", "--seed", "5", "--output", str(out))
    assert done.returncode == 0 and done.stderr == ""
    maze = load_maze(str(out))
    assert (maze.width, maze.height) == (12, 12) and contest_problems(maze) == []
    again = gs("maze", "generate", "--size", "12", "--seed", "5")
    assert again.stdout == out.read_text()
    binary = tmp_path / "m.maz"
    assert gs("maze", "generate", "--seed", "5", "--format", "maz", "-o", str(binary)).returncode == 0
    assert len(binary.read_bytes()) == 256
    assert gs("maze", "generate", "--size", "12", "--format", "maz").returncode == 2
    assert "outside" in gs("maze", "generate", "--size", "40").stderr


def test_show_and_list_builtin_mazes():
    shown = gs("maze", "show", "paper-4x4")
    assert shown.returncode == 0 and parse_text(shown.stdout) == load_maze("paper-4x4")
    listing = gs("maze", "list").stdout
    assert "paper-4x4" in listing and "generated-16x16-1" in listing
    missing = gs("maze", "show", "nope")
    assert missing.returncode == 2 and "no built-in maze of that name" in missing.stderr


def test_check_reports_bad_files_with_line_and_column(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("o---o---o\n|   |   |\no   o - o\n| S   G |\no---o---o\n")
    done = gs("maze", "check", "generated-16x16-1", str(bad), "--contest")
    assert done.returncode == 1
    good_line, bad_line = done.stdout.splitlines()
    assert good_line.endswith(": ok")
    assert "bad.txt:3:6: bad wall segment" in bad_line
