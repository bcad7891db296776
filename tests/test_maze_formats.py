"""Maze files: every real maze (the real tier, tests/maze_tiers.py) reads and re-writes
identically; bad files say where they are bad."""
from __future__ import annotations

import pytest

from emulator.maze import (
    MazeFormatError, MazeNotFoundError, builtin_names, format_text, load_maze, parse_text,
)
from emulator.maze.maz_format import format_maz, parse_maz
from emulator.maze.num_format import format_num, parse_num
from maze_tiers import REAL, SUBFOLDERS, real_cases, require_real_tier

SMALL = "o---o---o\n|   |   |\no   o   o\n| S   G |\no---o---o\n"
ALL_REAL = [case for subfolder in SUBFOLDERS for case in real_cases(subfolder)]


def manifest_or_skip():
    """The real tier's folder and its MANIFEST.txt lines (a fetched clone may have none)."""
    folder = require_real_tier()
    manifest = folder / "MANIFEST.txt"
    if not manifest.is_file():
        pytest.skip(f"{manifest} is missing (only some copies of the collection carry one)")
    return folder, manifest.read_text().splitlines()


@REAL
def test_the_collection_is_there_and_complete():
    folder, manifest = manifest_or_skip()
    files = sorted(folder.glob("*/*.txt"))
    listed = [line.split()[0] for line in manifest if line and not line.startswith("#")]
    assert len(files) == len(listed) > 150


@pytest.mark.parametrize("path", ALL_REAL)
def test_every_mazefile_reads_and_rewrites_identically(path):
    text = path.read_text()
    maze = parse_text(text, str(path))
    written = format_text(maze)
    if text.endswith("\n\n"):
        # japan2008hes.txt ends with an extra blank line; blank lines carry no maze data, so
        # the writer does not keep them: compare with that trailing blank line removed.
        assert written == text.rstrip("\n") + "\n"
    else:
        assert written == text
    assert parse_text(written) == maze


@REAL
def test_manifest_sizes_and_marks_match_what_is_read():
    folder, manifest = manifest_or_skip()
    for line in manifest:
        if not line or line.startswith("#"):
            continue
        name, size, goals, starts = line.split()[:4]
        maze = load_maze(folder / name)
        assert f"{maze.width}x{maze.height}" == size, name
        if goals == "G=0":  # unmarked training mazes: start (0,0), goal the 2x2 centre
            assert not maze.goal_marked and maze.start == (0, 0) and len(maze.goal) == 4
        else:
            assert len(maze.goal) == int(goals[2:]), name


def test_plus_posts_crlf_and_trailing_spaces_are_read():
    plus = SMALL.replace("o", "+")
    maze = parse_text(plus)
    assert format_text(maze) == plus
    crlf = parse_text(SMALL.replace("\n", "  \r\n"))
    assert crlf == parse_text(SMALL)
    assert crlf.start == (0, 0) and crlf.goal == {(1, 0)}


def test_walls_land_on_the_right_sides():
    maze = parse_text(SMALL)
    assert (maze.width, maze.height) == (2, 2)
    assert maze.has_wall(0, 1, maze.start_heading.E)  # '|' between the two north cells
    assert not maze.has_wall(0, 0, maze.start_heading.E)
    assert maze.cell_walls(0, 0) == 4 | 8 and maze.cell_walls(1, 1) == 1 | 2 | 8


@pytest.mark.parametrize("text, line, column, words", [
    ("o---o---o\n|   |   |\no   o   o\n| S   G |\no---o---\n", 5, 9, "ragged line"),
    ("o---o---o\n|   |   |\no   o   o\n| S   G  \no---o---o\n", 4, 9, "open border"),
    ("o---o---o\n|   |   |\no   o   o\n| S   G |\no---o   o\n", 5, 6, "open border"),
    ("o---o---o\n|   |   |\no   o - o\n| S   G |\no---o---o\n", 3, 6, "bad wall segment"),
    ("o---o---o\n|   |   |\no   x   o\n| S   G |\no---o---o\n", 3, 5, "expected a post"),
    ("o---o---o\n|   | 7 |\no   o   o\n| S   G |\no---o---o\n", 2, 6, "inside cell (1, 1)"),
    ("o---o---o\n|   |   |\no   o   o\n| S   S |\no---o---o\n", 4, 7, "more than one start"),
    ("o---o---o\n|   |   |\no   o   o\n|     G |\no---o---o\n", 0, 0, "no start"),
    ("o---o---o\n|   |   |\n", 2, 0, "odd number"),
])
def test_bad_text_names_line_column_and_problem(text, line, column, words):
    with pytest.raises(MazeFormatError) as caught:
        parse_text(text, "bad.txt")
    error = caught.value
    assert (error.line, error.column) == (line, column)
    assert words in str(error) and str(error).startswith("bad.txt")


def test_num_and_maz_round_trip_a_real_maze():
    maze = load_maze("generated-16x16-1")
    assert parse_num(format_num(maze)) == maze
    assert parse_maz(format_maz(maze)) == maze
    assert format_maz(maze)[0] == maze.cell_walls(0, 0) == 0b1110  # x-major, bit0 = N


def test_num_twin_disagreement_names_both_cells():
    text = format_num(load_maze("paper-4x4")).replace("0 0 0 1 1 1", "0 0 1 1 1 1")
    with pytest.raises(MazeFormatError) as caught:
        parse_num(text, "m.num")
    assert caught.value.line == 1
    assert "(0, 0)" in str(caught.value) and "(0, 1)" in str(caught.value)


def test_num_bad_field_and_missing_cell():
    with pytest.raises(MazeFormatError, match=r"m.num:1:5: wall flag N is 2"):
        parse_num("0 0 2 1 1 1\n", "m.num")
    with pytest.raises(MazeFormatError, match="missing"):
        parse_num("0 0 0 1 1 1\n1 1 1 1 0 1\n", "m.num")


def test_maz_size_twin_and_border_errors():
    data = bytearray(format_maz(load_maze("generated-16x16-2")))
    with pytest.raises(MazeFormatError, match="256 bytes"):
        parse_maz(bytes(data[:100]), "m.maz")
    data[0] &= ~8
    with pytest.raises(MazeFormatError, match="open border: byte 0"):
        parse_maz(bytes(data), "m.maz")


def test_load_maze_takes_names_and_paths_of_every_format(tmp_path):
    assert {"paper-4x4", "generated-16x16-1"} <= set(builtin_names())
    maze = load_maze("generated-16x16-3")
    for suffix, data in ((".txt", format_text(maze).encode()), (".num", format_num(maze).encode()),
                         (".maz", format_maz(maze)), (".bin", format_maz(maze))):
        path = tmp_path / f"m{suffix}"
        path.write_bytes(data)
        assert load_maze(str(path)) == maze
    with pytest.raises(MazeNotFoundError, match="paper-4x4"):
        load_maze("no-such-maze")
