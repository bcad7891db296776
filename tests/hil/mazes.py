"""The mazes of the HIL suite: paper-4x4 and the three quick corpus mazes corpus-01..03, all
shipped in the package; the names are groundstation/hil/mazes.py's (shared with `gs bench hil`)."""
from __future__ import annotations

from groundstation.hil.mazes import CORPUS_MAZES, HIL_MAZES

__all__ = ["CORPUS_MAZES", "HIL_MAZES", "maze_name"]


def maze_name(name: str) -> str:
    """What load_maze and `gs emulate --maze` take for a HIL maze: the name itself (every HIL
    maze ships in the package, none is skipped for a missing file)."""
    return name
