"""The second maze tier: real contest mazes from the public mazefiles collection
(https://github.com/micromouseonline/mazefiles), never shipped with the package.

`gs maze fetch` clones it into the user's cache folder (`$XDG_CACHE_HOME/micromouse-gs/mazefiles`,
default `~/.cache/micromouse-gs/mazefiles`) or brings that clone up to date; a maze of it is then
named `mazefiles:classic/japan2011` (`.txt` optional) wherever a maze is taken. `$GS_MAZEFILES`,
when set, names a folder of the same layout that is looked in first.
"""
from __future__ import annotations

import difflib
import fnmatch
import os
import shutil
import subprocess
from pathlib import Path

from emulator.maze.errors import MazeError, MazeNotFoundError

PREFIX = "mazefiles:"
DEFAULT_URL = "https://github.com/micromouseonline/mazefiles"
ENV_FOLDER = "GS_MAZEFILES"
ENV_OFF = "off"  # GS_MAZEFILES=off: no folder from the environment (tests: no real tier)
CACHE_SUBDIR = Path("micromouse-gs") / "mazefiles"
MAZE_SUFFIXES = (".txt", ".num", ".maz")
NEAR_MATCHES = 5
GIT_TIMEOUT_S = 600


class MazefilesError(MazeError):
    """`gs maze fetch` could not clone or update the collection."""


def cache_dir() -> Path:
    """Where `gs maze fetch` puts the collection by default."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / CACHE_SUBDIR


def env_dir() -> Path | None:
    """The folder $GS_MAZEFILES names, None when unset, empty or `off`."""
    value = os.environ.get(ENV_FOLDER, "").strip()
    return None if value in ("", ENV_OFF) else Path(value).expanduser()


def search_dirs() -> list[Path]:
    """The folders a `mazefiles:` name is looked up in, in order."""
    folders = [env_dir(), cache_dir()]
    return [folder for folder in folders if folder is not None]


def is_mazefiles_name(text: str) -> bool:
    return text.startswith(PREFIX)


def maze_names(folder: Path) -> list[str]:
    """Every maze under `folder` as the part after `mazefiles:` (`classic/japan2011`), sorted:
    the maze files in its subfolders (the top level holds the README, MANIFEST ...)."""
    names = []
    for path in folder.rglob("*"):
        relative = path.relative_to(folder)
        if path.is_file() and path.suffix.lower() in MAZE_SUFFIXES and len(relative.parts) > 1 \
                and not any(part.startswith(".") for part in relative.parts):
            names.append(str(relative.with_suffix("")) if path.suffix == ".txt"
                         else str(relative))
    return sorted(names)


def expand(pattern: str) -> list[str]:
    """`mazefiles:` names matching a glob (`mazefiles:classic/*`), from the first folder of
    search_dirs() that holds any; empty when none does."""
    relative = pattern[len(PREFIX):] if is_mazefiles_name(pattern) else pattern
    for folder in search_dirs():
        if folder.is_dir():
            matches = fnmatch.filter(maze_names(folder), relative)
            if matches:
                return [PREFIX + name for name in matches]
    return []


def _inside(folder: Path, relative: str) -> Path | None:
    """folder/relative (or with .txt) when it is a file inside folder."""
    root = folder.resolve()
    for candidate in (relative, relative + ".txt"):
        path = (folder / candidate).resolve()
        if path.is_file() and path.is_relative_to(root):
            return path
    return None


def resolve(name: str) -> Path:
    """The file of a `mazefiles:` name; MazeNotFoundError saying where it looked, what to run
    and, when the name is wrong, the nearest names."""
    relative = name[len(PREFIX):] if is_mazefiles_name(name) else name
    folders = search_dirs()
    for folder in folders:
        path = _inside(folder, relative)
        if path is not None:
            return path
    present = [folder for folder in folders if folder.is_dir()]
    looked = " and ".join(str(folder) for folder in folders)
    if not present:
        raise MazeNotFoundError(
            f"{name}: the mazefiles collection is not on this machine (looked in {looked}); "
            f"run `gs maze fetch` to download it (or set {ENV_FOLDER} to a copy)")
    known = sorted({known for folder in present for known in maze_names(folder)})
    near = difflib.get_close_matches(relative, known, n=NEAR_MATCHES, cutoff=0.5)
    near += [known_name for known_name in known if known_name.endswith("/" + relative)
             and known_name not in near][:NEAR_MATCHES]
    hint = ("; did you mean " + ", ".join(PREFIX + match for match in near) + "?") if near else \
        f"; `gs maze list --mazefiles` lists the {len(known)} names"
    raise MazeNotFoundError(f"{name}: no such maze in {looked}{hint} (run `gs maze fetch` to "
                            "update the collection)")


def _git(args: list[str], what: str) -> subprocess.CompletedProcess:
    git = shutil.which("git")
    if git is None:
        raise MazefilesError("gs maze fetch needs the git command, which is not installed "
                             "(Debian/Ubuntu: sudo apt-get install git)")
    env = dict(os.environ, GIT_TERMINAL_PROMPT="0")  # fail instead of asking for a password
    try:
        done = subprocess.run([git, *args], capture_output=True, text=True, env=env,
                              timeout=GIT_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise MazefilesError(f"{what}: git gave no answer within {GIT_TIMEOUT_S} s") from None
    if done.returncode != 0:
        lines = [line.strip() for line in (done.stderr or done.stdout).splitlines()]
        detail = " ".join([line for line in lines if line][-4:])
        raise MazefilesError(f"{what} failed (git exit {done.returncode}): {detail}")
    return done


def fetch(url: str = DEFAULT_URL, folder: Path | None = None) -> str:
    """Clone `url` into `folder` (default cache_dir()), or fast-forward an existing clone there;
    a one-line report of what happened. MazefilesError says what failed and where."""
    folder = cache_dir() if folder is None else Path(folder)
    if (folder / ".git").exists():
        before = _git(["-C", str(folder), "rev-parse", "HEAD"], f"reading {folder}").stdout
        _git(["-C", str(folder), "pull", "--ff-only", "--quiet", url, "HEAD"],
             f"updating {folder} from {url} (git pull --ff-only)")
        after = _git(["-C", str(folder), "rev-parse", "HEAD"], f"reading {folder}").stdout
        state = "already up to date" if before == after else \
            f"updated {before.strip()[:10]} -> {after.strip()[:10]}"
        return f"{folder}: {state} ({len(maze_names(folder))} mazes)"
    if folder.exists() and any(folder.iterdir()):
        raise MazefilesError(f"{folder} exists and is not a git clone; remove it or choose "
                             "another --dir")
    folder.parent.mkdir(parents=True, exist_ok=True)
    _git(["clone", "--quiet", "--depth", "1", url, str(folder)],
         f"cloning {url} into {folder}")
    return f"{folder}: cloned from {url} ({len(maze_names(folder))} mazes)"
