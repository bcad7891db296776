"""The mazes of the HIL suite: paper-4x4 and the three quick corpus mazes corpus-01..03, all
shipped in the package, so load_maze and `gs emulate --maze` take each name as it is; the names
are groundstation/hil/mazes.py's (shared with `gs bench hil`)."""
from __future__ import annotations

from groundstation.hil.mazes import CORPUS_MAZES, HIL_MAZES

__all__ = ["CORPUS_MAZES", "HIL_MAZES"]
