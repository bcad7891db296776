"""The mazes of the HIL suite: paper-4x4 and three classic 16x16 mazes, read from
../shared/mazefiles/classic (never copied). The three are the quickest to explore of the
classic set (fewest moves in the cell-level simulator), so a full run under simavr stays short."""
from __future__ import annotations

from pathlib import Path

import pytest

CLASSIC = Path(__file__).resolve().parents[3] / "shared" / "mazefiles" / "classic"
CLASSIC_MAZES = ("kirei", "test-maze-classic", "sec93")
HIL_MAZES = ("paper-4x4",) + CLASSIC_MAZES


def maze_name(name: str) -> str:
    """What load_maze and `gs emulate --maze` take: the built-in name or the classic file."""
    if name in CLASSIC_MAZES:
        path = CLASSIC / f"{name}.txt"
        if not path.is_file():
            pytest.skip(f"{path} is missing (the shared maze files sit beside the repository)")
        return str(path)
    return name
