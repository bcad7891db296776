"""The HIL mazes by name: paper-4x4 (built in) and three classic 16x16 mazes, read from
../shared/mazefiles/classic (never copied). The three are the quickest of the classic set to
explore (fewest moves in the cell-level simulator), so a full run under simavr stays short.
The HIL suite (tests/hil) and `gs bench hil` take their mazes from here."""
from __future__ import annotations

from pathlib import Path

CLASSIC_DIR = Path(__file__).resolve().parents[3] / "shared" / "mazefiles" / "classic"
CLASSIC_MAZES = ("kirei", "test-maze-classic", "sec93")
HIL_MAZES = ("paper-4x4",) + CLASSIC_MAZES


class ClassicMazeMissing(FileNotFoundError):
    """A classic maze's file is not in ../shared/mazefiles/classic."""


def hil_maze_path(name: str) -> str:
    """What load_maze and `gs emulate --maze` take for `name`: the classic maze's file for the
    three classic names, anything else (a built-in name, a file) as it is."""
    if name in CLASSIC_MAZES:
        path = CLASSIC_DIR / f"{name}.txt"
        if not path.is_file():
            raise ClassicMazeMissing(f"{path} is missing (the shared maze files sit beside the "
                                     f"repository)")
        return str(path)
    return name
