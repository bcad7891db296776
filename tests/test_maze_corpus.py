"""The project's test maze corpus: the committed files are what the tool makes, every maze is a
valid contest maze, and the corpus is found by name wherever a maze is taken."""
from __future__ import annotations

from importlib import resources

import pytest

from emulator.maze import contest_problems, load_maze
from emulator.maze.corpus import CORPUS_PACKAGE, QUICK_CORPUS, corpus_names
from emulator.maze.corpus_tool import INDEX_NAME, SOURCE_DIR, build_corpus, corpus_files

MIN_CORPUS = 32


@pytest.fixture(scope="module")
def built():
    return build_corpus()


def test_corpus_names_are_stable_and_sorted():
    names = corpus_names()
    assert len(names) >= MIN_CORPUS
    assert names == [f"corpus-{number:02d}" for number in range(1, len(names) + 1)]
    assert list(QUICK_CORPUS) == names[:3]


def test_the_package_resources_hold_the_corpus():
    folder = resources.files(CORPUS_PACKAGE)
    assert folder.joinpath("corpus-01.txt").is_file()
    assert folder.joinpath(INDEX_NAME).is_file()


def test_committed_files_are_byte_identical_to_the_tool(built):
    expected = corpus_files(built)
    on_disk = {path.name: path.read_bytes() for path in SOURCE_DIR.iterdir()
               if path.name.startswith("corpus-") or path.name == INDEX_NAME}
    assert sorted(on_disk) == sorted(expected)
    differing = [name for name in expected if on_disk[name] != expected[name]]
    assert not differing, f"{differing}: run python -m emulator.maze.corpus_tool --write"


@pytest.mark.parametrize("name", corpus_names())
def test_every_corpus_maze_is_a_contest_maze(name):
    maze = load_maze(name)
    assert (maze.width, maze.height) == (16, 16)
    assert contest_problems(maze) == []
    assert maze.name == name


def test_the_first_three_are_the_quickest_real_mazes(built):
    quick = [entry.figures.explore_moves for entry in built[:3]]
    rest = [entry.figures.explore_moves for entry in built[3:]
            if entry.figures.dead_ends >= 10 and entry.figures.optimal >= 16]
    assert max(quick) <= min(rest)


def test_every_purpose_is_covered(built):
    purposes = {entry.category.key for entry in built}
    assert {"long-path", "dead-ends", "loops", "straight", "detour", "equal-paths", "spiral",
            "trap"} <= purposes
