"""Make and check the project's test maze corpus (emulator/maze/corpus/).

Every maze comes from the project's generator (generate_maze) with a fixed seed and fixed knobs;
for each purpose a range of candidate seeds is generated, measured (emulator/maze/figures.py) and
the best by that purpose's figure are kept. The three whose flood-fill exploration is shortest
come first (corpus-01..03, for slow simulators); the rest follow in the order of CATEGORIES.
The tool also writes INDEX.md, each maze's purpose, generator call and figures.

    python -m emulator.maze.corpus_tool --write [DIR]   # (re)write the files
    python -m emulator.maze.corpus_tool --check [DIR]   # exit 1 when a file differs
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from emulator.maze.corpus import CORPUS_PREFIX
from emulator.maze.figures import ESCAPE_RADIUS, NOT_RUN, MazeFigures, measure
from emulator.maze.generator import LOOP_OPENINGS_PER_CELL, generate_maze
from emulator.maze.text_format import format_text
from emulator.maze.validate import contest_problems

SIZE = 16
CANDIDATES = 24  # seeds tried per purpose
QUICK_COUNT = 3  # corpus-01..03: the shortest flood-fill explorations
QUICK_MIN_OPTIMAL = 16  # ... of mazes that still need more than the straight-line 14 moves
QUICK_MIN_DEAD_ENDS = 10  # ... and are a real maze (not an open, loop-rich field)
SOURCE_DIR = Path(__file__).resolve().parent / "corpus"
INDEX_NAME = "INDEX.md"


def _real_maze(figures: MazeFigures) -> bool:
    return figures.optimal >= QUICK_MIN_OPTIMAL and figures.dead_ends >= QUICK_MIN_DEAD_ENDS


@dataclass(frozen=True)
class Category:
    key: str
    purpose: str
    count: int
    first_seed: int
    knobs: dict
    score: Callable[[MazeFigures], object]  # larger is better (a number or a tuple)
    eligible: Callable[[MazeFigures], bool] = lambda figures: True
    needs_run: bool = False  # the score or eligibility reads the flood-fill run's figures


CATEGORIES = (
    Category("quick", "quick to explore (slow simulators): the shortest flood-fill "
             f"explorations among seeds whose optimal path is at least {QUICK_MIN_OPTIMAL} "
             f"moves with at least {QUICK_MIN_DEAD_ENDS} dead ends",
             QUICK_COUNT, 100, {}, lambda f: -f.explore_moves,
             lambda f: _real_maze(f), needs_run=True),
    Category("long-path", "long optimal path (few loops, the most moves start to goal)",
             4, 200, {"loop_share": 0.02}, lambda f: f.optimal),
    Category("dead-ends", "dead ends (a near-perfect tree: the most one-sided cells)",
             4, 300, {"loop_share": 0.0}, lambda f: f.dead_ends),
    Category("loops", "loops (a quarter of the cells' walls opened after the tree)",
             4, 400, {"loop_share": 0.25}, lambda f: (f.loops, f.optimal)),
    Category("straight", "long straight corridors (the tree goes straight on when it can)",
             4, 500, {"straight_bias": 0.85}, lambda f: (f.longest_straight, f.optimal)),
    Category("detour", "goal reachable only by a long detour (the cells touching the goal are "
             "far from its one entrance)", 4, 600, {}, lambda f: f.ring_detour),
    Category("equal-paths", "many equal shortest paths (loop-rich, yet a real maze: at least "
             f"{QUICK_MIN_DEAD_ENDS} dead ends)", 4, 700, {"loop_share": 0.18},
             lambda f: f.shortest_paths, lambda f: f.dead_ends >= QUICK_MIN_DEAD_ENDS),
    Category("spiral", "spiral-ish approach (the shortest path keeps turning one way)",
             4, 800, {"left_bias": 0.9, "loop_share": 0.02}, lambda f: f.winding),
    Category("trap", f"near-start traps (flood fill wastes the most moves before it is "
             f"{ESCAPE_RADIUS} cells from the start)", 4, 900, {}, lambda f: f.escape_waste,
             needs_run=True),
)


@dataclass
class Entry:
    category: Category
    seed: int
    text: str
    figures: MazeFigures
    name: str = field(default="")

    @property
    def call(self) -> str:
        knobs = "".join(f", {key}={value}" for key, value in self.category.knobs.items())
        return f"generate_maze({SIZE}, {self.seed}{knobs})"


def _candidates(category: Category, taken: set[str]):
    for seed in range(category.first_seed, category.first_seed + CANDIDATES):
        maze = generate_maze(SIZE, seed, **category.knobs)
        text = format_text(maze)
        if text in taken or contest_problems(maze):
            continue
        figures = measure(maze, run=category.needs_run)
        if category.eligible(figures):
            yield Entry(category, seed, text, figures)


def _with_run(entry: Entry) -> Entry:
    """The entry with every figure (the run ones measured now if they were skipped)."""
    if entry.figures.explore_moves == NOT_RUN:
        maze = generate_maze(SIZE, entry.seed, **entry.category.knobs)
        entry.figures = measure(maze)
    return entry


def build_corpus() -> list[Entry]:
    """The corpus, named and ordered (deterministic: fixed seeds, fixed knobs)."""
    chosen: list[Entry] = []
    taken: set[str] = set()
    for category in CATEGORIES:
        ranked = sorted(_candidates(category, taken), reverse=True,
                        key=lambda entry: (category.score(entry.figures), -entry.seed))
        for entry in ranked[:category.count]:
            chosen.append(_with_run(entry))
            taken.add(entry.text)
    quick = sorted((entry for entry in chosen if _real_maze(entry.figures)),
                   key=lambda entry: (entry.figures.explore_moves,
                                      CATEGORIES.index(entry.category), entry.seed))
    first = quick[:QUICK_COUNT]
    ordered = first + [entry for entry in chosen if entry not in first]
    for number, entry in enumerate(ordered, 1):
        entry.name = f"{CORPUS_PREFIX}{number:02d}"
    return ordered


def index_text(entries: list[Entry]) -> str:
    lines = [
        "# The test maze corpus",
        "",
        "Generated by `python -m emulator.maze.corpus_tool --write` (also `gs maze corpus "
        "--write`); do not edit: a test checks that these files are byte-identical to what the "
        "tool produces. Every maze is a contest-style 16x16 maze from the project's own "
        "generator (`emulator/maze/generator.py`) with the seed and knobs shown "
        f"(default loop_share {LOOP_OPENINGS_PER_CELL}), chosen among {CANDIDATES} candidate "
        "seeds by the figure of its purpose. `corpus-01..03` are the quickest to explore.",
        "",
        "Figures: *optimal* moves start to goal; *dead ends* cells open on one side; *loops* "
        "independent cycles (goal area as one node); *straight* the longest straight open run; "
        "*paths* distinct shortest paths; *winding* the most the shortest path turns one way "
        "(degrees); *ring* mean moves into the goal from the cells touching it; *trap* "
        f"flood-fill moves wasted before it is {ESCAPE_RADIUS} cells from the start; *explore* "
        "flood-fill search + exploration moves.",
        "",
        "## Purposes",
        "",
    ]
    lines += [f"- **{category.key}**: {category.purpose}." for category in CATEGORIES]
    lines += ["", "## Mazes", "",
              "| name | purpose | generator | optimal | dead ends | loops | straight | paths "
              "| winding | ring | trap | explore |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for entry in entries:
        f = entry.figures
        lines.append(f"| {entry.name} | {entry.category.key} | `{entry.call}` | {f.optimal} "
                     f"| {f.dead_ends} | {f.loops} | {f.longest_straight} | {f.shortest_paths} "
                     f"| {f.winding} | {f.ring_detour:.2f} | {f.escape_waste} "
                     f"| {f.explore_moves} |")
    return "\n".join(lines) + "\n"


def corpus_files(entries: list[Entry] | None = None) -> dict[str, bytes]:
    """File name -> the bytes the tool writes (the mazes and INDEX.md)."""
    entries = build_corpus() if entries is None else entries
    files = {f"{entry.name}.txt": entry.text.encode() for entry in entries}
    files[INDEX_NAME] = index_text(entries).encode()
    return files


def _existing(folder: Path) -> set[str]:
    return {path.name for path in folder.glob(f"{CORPUS_PREFIX}*.txt")} | (
        {INDEX_NAME} if (folder / INDEX_NAME).exists() else set())


def check_corpus(folder: Path = SOURCE_DIR, expected: dict[str, bytes] | None = None) -> list[str]:
    """Differences between the folder and what the tool produces (empty when identical)."""
    expected = corpus_files() if expected is None else expected
    problems = [f"{folder / name}: missing" for name in sorted(set(expected) - _existing(folder))]
    problems += [f"{folder / name}: not produced by the tool (stale)"
                 for name in sorted(_existing(folder) - set(expected))]
    problems += [f"{folder / name}: differs from what the tool produces"
                 for name, data in sorted(expected.items())
                 if (folder / name).exists() and (folder / name).read_bytes() != data]
    return problems


def write_corpus(folder: Path = SOURCE_DIR) -> list[str]:
    """Write the corpus into `folder` (stale corpus files removed); the names written."""
    folder.mkdir(parents=True, exist_ok=True)
    files = corpus_files()
    for name in _existing(folder) - set(files):
        (folder / name).unlink()
    for name, data in files.items():
        (folder / name).write_bytes(data)
    return sorted(files)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m emulator.maze.corpus_tool",
                                     description="write or check the test maze corpus")
    action = parser.add_mutually_exclusive_group(required=True)
    action.add_argument("--write", action="store_true", help="(re)write the corpus files")
    action.add_argument("--check", action="store_true", help="exit 1 when a file differs")
    parser.add_argument("dir", nargs="?", type=Path, default=SOURCE_DIR,
                        help=f"the corpus folder (default {SOURCE_DIR})")
    args = parser.parse_args(argv)
    return run(args.dir, args.write)


def run(folder: Path, write: bool) -> int:
    """The --write / --check action on `folder`, reported on stdout / stderr; the exit code."""
    if write:
        names = write_corpus(folder)
        print(f"wrote {len(names) - 1} mazes and {INDEX_NAME} to {folder}")
        return 0
    problems = check_corpus(folder)
    for problem in problems:
        print(problem, file=sys.stderr)
    if problems:
        print(f"run `python -m emulator.maze.corpus_tool --write {folder}` to regenerate",
              file=sys.stderr)
        return 1
    print(f"{folder}: the corpus is what the tool produces")
    return 0


if __name__ == "__main__":
    sys.exit(main())
