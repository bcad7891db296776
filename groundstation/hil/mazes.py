"""The HIL mazes by name: paper-4x4 (built in) and the three quick 16x16 mazes of the project's
corpus (corpus-01..03, emulator/maze/corpus: the shortest flood-fill explorations of the corpus),
so a full run under simavr stays short. All ship in the package; load_maze takes each name as it
is. The HIL suite (tests/hil) and `gs bench hil` take their mazes from here; a real maze
(`mazefiles:classic/NAME` after `gs maze fetch`) or a file may be given to either instead."""
from __future__ import annotations

from emulator.maze.corpus import QUICK_CORPUS

CORPUS_MAZES = QUICK_CORPUS
HIL_MAZES = ("paper-4x4",) + CORPUS_MAZES
