"""tests/maze_tiers.py: where the real maze tier comes from, and what a run says without it."""
from __future__ import annotations

from emulator.maze import format_text, generate_maze
from maze_tiers import OFF, find_real_tier


def collection(folder):
    (folder / "classic").mkdir(parents=True)
    (folder / "classic" / "one.txt").write_text(format_text(generate_maze(16, 1)))
    return folder


def test_gs_mazefiles_comes_first_then_beside_the_repository_then_the_cache(tmp_path):
    own, beside, cache = (collection(tmp_path / name) for name in ("own", "beside", "cache"))
    assert find_real_tier({"GS_MAZEFILES": str(own)}, beside, cache).folder == own
    assert find_real_tier({}, beside, cache).folder == beside
    assert find_real_tier({}, tmp_path / "none", cache).source == "gs maze fetch cache"
    absent = find_real_tier({}, tmp_path / "none", tmp_path / "none")
    assert not absent.present and not absent.requested and "gs maze fetch" in absent.reason()


def test_off_and_a_requested_folder_that_is_missing_or_empty(tmp_path):
    beside = collection(tmp_path / "beside")
    off = find_real_tier({"GS_MAZEFILES": OFF}, beside, beside)
    assert not off.present and not off.requested and off.problem is None
    missing = find_real_tier({"GS_MAZEFILES": str(tmp_path / "nowhere")}, beside, beside)
    assert not missing.present and missing.requested and "no such folder" in missing.problem
    (tmp_path / "empty" / "classic").mkdir(parents=True)
    empty = find_real_tier({"GS_MAZEFILES": str(tmp_path / "empty")}, beside, beside)
    assert not empty.present and "no maze files" in empty.problem


def test_counts_per_subfolder(tmp_path):
    folder = collection(tmp_path / "c")
    (folder / "training").mkdir()
    (folder / "training" / "t.txt").write_text(format_text(generate_maze(16, 2)))
    (folder / "MANIFEST.txt").write_text("not a maze\n")
    assert find_real_tier({"GS_MAZEFILES": str(folder)}).counts() == {"classic": 1, "training": 1}
