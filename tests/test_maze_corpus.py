"""The project's test maze corpus: the committed files are what the tool makes, every maze is a
valid contest maze, and the corpus is found by name wherever a maze is taken."""
from __future__ import annotations

import subprocess
import sys
from importlib import resources

import pytest

from emulator.maze import contest_problems, load_maze
from emulator.maze.corpus import CORPUS_PACKAGE, QUICK_CORPUS, corpus_names
from emulator.maze.corpus_tool import (
    INDEX_NAME, SOURCE_DIR, build_corpus, check_corpus, corpus_files,
)

MIN_CORPUS = 32
GS = [sys.executable, "-c", "import sys; from groundstation.cli import main; sys.exit(main())"]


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


def test_check_finds_a_changed_missing_or_stale_file(built, tmp_path):
    expected = corpus_files(built)
    for name, data in expected.items():
        (tmp_path / name).write_bytes(data)
    assert check_corpus(tmp_path, expected) == []
    (tmp_path / "corpus-05.txt").write_bytes(expected["corpus-05.txt"].replace(b"|", b" ", 1))
    (tmp_path / "corpus-06.txt").unlink()
    (tmp_path / "corpus-99.txt").write_text("x")
    problems = check_corpus(tmp_path, expected)
    assert [problem.split(": ")[-1] for problem in problems] == [
        "missing", "not produced by the tool (stale)", "differs from what the tool produces"]


def test_gs_maze_corpus_write_check_and_list(built, tmp_path, monkeypatch, capsys):
    from emulator.maze import corpus_tool
    from groundstation.cli import main
    files = corpus_files(built)
    monkeypatch.setattr(corpus_tool, "corpus_files", lambda: files)  # built once per module
    assert main(["maze", "corpus", "--check"]) == 0
    assert main(["maze", "corpus", "--write", str(tmp_path)]) == 0
    assert main(["maze", "corpus", "--check", str(tmp_path)]) == 0
    (tmp_path / "INDEX.md").write_text("edited\n")
    assert main(["maze", "corpus", "--check", str(tmp_path)]) == 1
    assert "INDEX.md: differs" in capsys.readouterr().err
    listing = subprocess.run(GS + ["maze", "list"], capture_output=True, text=True,
                             timeout=60).stdout
    assert all(name in listing for name in corpus_names()) and "paper-4x4" in listing


def test_hil_and_bench_mazes_ship_in_the_package():
    from emulator.device.bench import DEFAULT_BENCH_MAZE
    from groundstation.hil.mazes import HIL_MAZES
    assert HIL_MAZES == ("paper-4x4",) + QUICK_CORPUS
    for name in HIL_MAZES + (DEFAULT_BENCH_MAZE,):
        assert load_maze(name).name == name


def test_no_product_code_reaches_beside_the_repository():
    root = SOURCE_DIR.parents[2]
    offenders = [f"{path.relative_to(root)}:{number}"
                 for package in ("protocol", "emulator", "groundstation")
                 for path in sorted((root / package).rglob("*.py"))
                 for number, line in enumerate(path.read_text().splitlines(), 1)
                 if '"shared"' in line or "../shared" in line or "parents[3]" in line]
    assert offenders == []


def test_emu_url_takes_a_corpus_name():
    from emulator.device import protocol_emu
    from emulator.device.host_probe import HostProbe
    protocol_emu.register()
    host = HostProbe("emu://corpus-07?seed=1")
    try:
        hello = host.wait_name("HELLO", 10)
        assert (hello.maze_width, hello.maze_height) == (16, 16)
    finally:
        host.close()
        protocol_emu.shutdown()
