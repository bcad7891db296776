"""`gs maze fetch` and `mazefiles:` names, against a local git repository made here (no network):
clone into the cache folder, update after a new commit, resolution order and clear errors."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

from emulator.maze import MazeNotFoundError, format_text, generate_maze, load_maze
from emulator.maze import mazefiles

pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="needs the git command")

GS = [sys.executable, "-c", "import sys; from groundstation.cli import main; sys.exit(main())"]


def git(folder, *args):
    subprocess.run(["git", "-C", str(folder), "-c", "user.name=test", "-c",
                    "user.email=test@example.invalid", *args],
                   check=True, capture_output=True, text=True)


def commit_maze(upstream, relative: str, seed: int) -> None:
    path = upstream / relative
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(format_text(generate_maze(16, seed)))
    git(upstream, "add", relative)
    git(upstream, "commit", "-q", "-m", f"add {relative}")


@pytest.fixture
def upstream(tmp_path):
    """A git repository laid out like mazefiles, holding two mazes the test generates."""
    folder = tmp_path / "upstream"
    folder.mkdir()
    git(folder, "init", "-q")
    (folder / "README.md").write_text("test collection\n")
    git(folder, "add", "README.md")
    commit_maze(folder, "classic/alpha.txt", 1)
    commit_maze(folder, "training/beta.txt", 2)
    return folder


@pytest.fixture
def env(tmp_path, monkeypatch):
    """A private cache folder; no $GS_MAZEFILES."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv(mazefiles.ENV_FOLDER, raising=False)
    return dict(os.environ)


def gs(env, *args):
    return subprocess.run(GS + list(args), capture_output=True, text=True, timeout=120, env=env)


def test_fetch_clones_into_the_cache_then_updates(upstream, env, tmp_path):
    cache = tmp_path / "cache" / "micromouse-gs" / "mazefiles"
    assert mazefiles.cache_dir() == cache
    done = gs(env, "maze", "fetch", "--url", upstream.as_uri())
    assert done.returncode == 0, done.stderr
    assert "cloned" in done.stdout and (cache / "classic" / "alpha.txt").is_file()
    assert load_maze("mazefiles:classic/alpha") == generate_maze(16, 1)
    assert load_maze("mazefiles:classic/alpha.txt").name == "mazefiles:classic/alpha.txt"
    assert mazefiles.maze_names(cache) == ["classic/alpha", "training/beta"]

    commit_maze(upstream, "classic/gamma.txt", 3)
    with pytest.raises(MazeNotFoundError):
        load_maze("mazefiles:classic/gamma")
    again = gs(env, "maze", "fetch", "--url", upstream.as_uri())
    assert again.returncode == 0, again.stderr
    assert "updated" in again.stdout
    assert load_maze("mazefiles:classic/gamma") == generate_maze(16, 3)
    assert "already up to date" in gs(env, "maze", "fetch", "--url", upstream.as_uri()).stdout

    shown = gs(env, "maze", "show", "mazefiles:training/beta")
    assert shown.returncode == 0 and shown.stdout == format_text(generate_maze(16, 2))
    listing = gs(env, "maze", "list", "--mazefiles").stdout
    assert "mazefiles:classic/gamma" in listing and "README" not in listing


def test_fetch_into_a_chosen_dir(upstream, env, tmp_path):
    target = tmp_path / "elsewhere"
    done = gs(env, "maze", "fetch", "--url", upstream.as_uri(), "--dir", str(target))
    assert done.returncode == 0 and (target / "training" / "beta.txt").is_file()
    assert not mazefiles.cache_dir().exists()


def test_gs_mazefiles_is_looked_in_first(upstream, env, monkeypatch, tmp_path):
    mazefiles.fetch(upstream.as_uri())
    own = tmp_path / "own"
    (own / "classic").mkdir(parents=True)
    (own / "classic" / "alpha.txt").write_text(format_text(generate_maze(16, 9)))
    monkeypatch.setenv(mazefiles.ENV_FOLDER, str(own))
    assert load_maze("mazefiles:classic/alpha") == generate_maze(16, 9)
    assert load_maze("mazefiles:training/beta") == generate_maze(16, 2)  # then the cache
    monkeypatch.setenv(mazefiles.ENV_FOLDER, mazefiles.ENV_OFF)
    assert load_maze("mazefiles:classic/alpha") == generate_maze(16, 1)


def test_names_cannot_leave_the_collection(upstream, env):
    mazefiles.fetch(upstream.as_uri())
    with pytest.raises(MazeNotFoundError):
        load_maze("mazefiles:../upstream/classic/alpha")


def test_without_the_collection_the_error_says_run_gs_maze_fetch(env):
    with pytest.raises(MazeNotFoundError, match=r"run `gs maze fetch`") as error:
        load_maze("mazefiles:classic/japan2011")
    assert str(mazefiles.cache_dir()) in str(error.value)
    done = gs(env, "maze", "show", "mazefiles:classic/japan2011")
    assert done.returncode == 2 and "gs maze fetch" in done.stderr


def test_a_wrong_name_lists_near_matches(upstream, env):
    mazefiles.fetch(upstream.as_uri())
    with pytest.raises(MazeNotFoundError, match=r"did you mean mazefiles:classic/alpha"):
        load_maze("mazefiles:classic/alpah")
    with pytest.raises(MazeNotFoundError, match=r"did you mean .*mazefiles:training/beta"):
        load_maze("mazefiles:beta")


def test_fetch_errors_say_what_and_where(env, tmp_path, monkeypatch):
    missing = (tmp_path / "no-such-repo").as_uri()
    done = gs(env, "maze", "fetch", "--url", missing)
    assert done.returncode == 2
    assert f"cloning {missing} into {mazefiles.cache_dir()} failed" in done.stderr
    not_a_clone = tmp_path / "full"
    not_a_clone.mkdir()
    (not_a_clone / "x").write_text("x")
    with pytest.raises(mazefiles.MazefilesError, match="is not a git clone"):
        mazefiles.fetch(missing, not_a_clone)
    monkeypatch.setattr(mazefiles.shutil, "which", lambda name: None)
    with pytest.raises(mazefiles.MazefilesError, match="needs the git command"):
        mazefiles.fetch(missing)


def test_solve_expands_mazefiles_globs(upstream, env):
    mazefiles.fetch(upstream.as_uri())
    done = gs(env, "solve", "--json", "mazefiles:classic/*")
    assert done.returncode == 0, done.stderr
    assert '"maze": "mazefiles:classic/alpha"' in done.stdout


def test_emulate_and_emu_urls_take_mazefiles_names(upstream, env):
    from emulator.device import protocol_emu
    from emulator.device.host_probe import HostProbe
    mazefiles.fetch(upstream.as_uri())
    protocol_emu.register()
    host = HostProbe("emu://mazefiles:classic/alpha?seed=1")
    try:
        assert host.wait_name("HELLO", 10).maze_width == 16
    finally:
        host.close()
        protocol_emu.shutdown()
