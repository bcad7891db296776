"""The project's own test maze corpus: contest-style 16x16 mazes made by the project's generator
with fixed seeds (see emulator/maze/corpus_tool.py, which writes and checks these files and the
INDEX.md beside them). Names are `corpus-01` ... `corpus-NN`; `corpus-01..03` are the quickest
to explore with flood fill (for slow simulators)."""
from __future__ import annotations

from importlib import resources

CORPUS_PACKAGE = "emulator.maze.corpus"
CORPUS_PREFIX = "corpus-"
QUICK_CORPUS = ("corpus-01", "corpus-02", "corpus-03")  # quickest flood-fill exploration


def corpus_names() -> list[str]:
    """The corpus maze names, sorted (`corpus-01`, `corpus-02`, ...)."""
    folder = resources.files(CORPUS_PACKAGE)
    return sorted(item.name[:-4] for item in folder.iterdir()
                  if item.name.startswith(CORPUS_PREFIX) and item.name.endswith(".txt"))


def corpus_text(name: str) -> str:
    """The committed text of one corpus maze (KeyError-free: FileNotFoundError when absent)."""
    return resources.files(CORPUS_PACKAGE).joinpath(name + ".txt").read_text()
