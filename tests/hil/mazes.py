"""The mazes of the HIL suite: paper-4x4 and three classic 16x16 mazes, read from
../shared/mazefiles/classic (never copied); the names and files are groundstation/hil/mazes.py's
(shared with `gs bench hil`). A missing classic file skips the test that needs it."""
from __future__ import annotations

import pytest

from groundstation.hil.mazes import CLASSIC_DIR as CLASSIC
from groundstation.hil.mazes import CLASSIC_MAZES, HIL_MAZES, ClassicMazeMissing, hil_maze_path

__all__ = ["CLASSIC", "CLASSIC_MAZES", "HIL_MAZES", "maze_name"]


def maze_name(name: str) -> str:
    """What load_maze and `gs emulate --maze` take: the built-in name or the classic file."""
    try:
        return hil_maze_path(name)
    except ClassicMazeMissing as error:
        pytest.skip(str(error))
