"""The two maze tiers of the tests.

- The corpus (always): the project's own generated mazes, emulator/maze/corpus (corpus_names()).
- The real tier (when present): real contest mazes in the mazefiles layout (classic/, halfsize/,
  training/). Its folder is `$GS_MAZEFILES` if set, else `../shared/mazefiles` beside the
  repository if it exists, else the `gs maze fetch` cache if it exists, else absent.
  `GS_MAZEFILES=off` switches the real tier off (a run as on a fresh clone).

Real-maze cases carry the `real_mazes` marker. Without the real tier each parametrized test gets
one case that skips, saying why; tests/conftest.py prints the tiers in the report header, and a
run told to use a tier (`GS_MAZEFILES` set) that is missing or empty fails in CI (CI=true) and
skips those cases otherwise.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import pytest

from emulator.maze import mazefiles
from emulator.maze.corpus import corpus_names

REPO_ROOT = Path(__file__).resolve().parents[1]
BESIDE_REPO = REPO_ROOT.parent / "shared" / "mazefiles"
ENV = mazefiles.ENV_FOLDER
OFF = mazefiles.ENV_OFF
REAL = pytest.mark.real_mazes
SUBFOLDERS = ("classic", "halfsize", "training")
HOW_TO_GET = f"set {ENV} to a mazefiles folder or run `gs maze fetch`"


@dataclass(frozen=True)
class RealTier:
    folder: Path | None  # None: absent
    source: str  # where the folder came from, or why there is none
    requested: bool = False  # GS_MAZEFILES named a folder
    problem: str | None = None  # requested, but missing or without mazes

    @property
    def present(self) -> bool:
        return self.folder is not None

    def reason(self) -> str:
        """Why there are no real-maze cases (for a skip)."""
        if self.problem:
            return self.problem
        return f"real maze tier {self.source} ({HOW_TO_GET})"

    def counts(self) -> dict[str, int]:
        names = mazefiles.maze_names(self.folder) if self.folder else []
        counts: dict[str, int] = {}
        for name in names:
            top = name.split("/", 1)[0]
            counts[top] = counts.get(top, 0) + 1
        return counts


def find_real_tier(environ=os.environ, beside: Path = BESIDE_REPO,
                   cache: Path | None = None) -> RealTier:
    """The real tier as the environment and the file system have it now."""
    value = environ.get(ENV, "").strip()
    if value.lower() == OFF:
        return RealTier(None, f"off ({ENV}={OFF})")
    if value:
        folder = Path(value).expanduser()
        if not folder.is_dir():
            return RealTier(None, f"missing ({ENV}={value})", True,
                            f"{ENV}={value}: no such folder")
        if not mazefiles.maze_names(folder):
            return RealTier(None, f"empty ({ENV}={value})", True,
                            f"{ENV}={value}: no maze files in its subfolders")
        return RealTier(folder, f"{ENV}", True)
    if beside.is_dir() and mazefiles.maze_names(beside):
        return RealTier(beside, "beside the repository")
    cache = mazefiles.cache_dir() if cache is None else cache
    if cache.is_dir() and mazefiles.maze_names(cache):
        return RealTier(cache, "gs maze fetch cache")
    return RealTier(None, "absent")


@lru_cache(maxsize=1)
def real_tier() -> RealTier:
    return find_real_tier()


def real_paths(subfolder: str = "classic") -> list[Path]:
    """The real tier's maze files in one subfolder, sorted; [] when the tier is absent."""
    tier = real_tier()
    if not tier.present:
        return []
    return sorted((tier.folder / subfolder).glob("*.txt"))


def corpus_cases(names=None) -> list:
    """One pytest.param per corpus maze name (all of them by default), the name as its id."""
    return [pytest.param(name, id=name) for name in (corpus_names() if names is None else names)]


def real_cases(subfolder: str = "classic", names=None, limit: int | None = None) -> list:
    """pytest.params (marked real_mazes) for the real tier's mazes of a subfolder: the files
    named in `names` (a missing one skips), else the first `limit` (all by default). Without the
    tier: one case that skips with the reason."""
    tier = real_tier()
    if not tier.present:
        return [pytest.param(None, id=f"real-{subfolder}-absent",
                             marks=[REAL, pytest.mark.skip(reason=tier.reason())])]
    if names is None:
        paths = real_paths(subfolder)[:limit]
        return [pytest.param(path, id=f"{subfolder}/{path.stem}", marks=REAL) for path in paths]
    cases = []
    for name in names:
        path = tier.folder / subfolder / name
        marks = [REAL] if path.is_file() else [
            REAL, pytest.mark.skip(reason=f"{path} is not in the real maze tier")]
        cases.append(pytest.param(path, id=f"{subfolder}/{path.stem}", marks=marks))
    return cases


def maze_cases(corpus=None, real_names=None, real_limit: int | None = None,
               subfolder: str = "classic") -> list:
    """The corpus cases, then the real tier's: what most maze-driven tests parametrize over.
    Each value is what load_maze takes (a corpus name or a real maze's path)."""
    return corpus_cases(corpus) + real_cases(subfolder, real_names, real_limit)


def require_real_tier() -> Path:
    """The real tier's folder, or a skip saying why there is none (real-tier-only tests)."""
    tier = real_tier()
    if not tier.present:
        pytest.skip(tier.reason())
    return tier.folder


def header_line() -> str:
    """What the pytest report header says about the tiers."""
    tier = real_tier()
    line = f"mazes: corpus {len(corpus_names())}; "
    if tier.present:
        counts = ", ".join(f"{count} {name}" for name, count in sorted(tier.counts().items(),
                           key=lambda item: (item[0] not in SUBFOLDERS, item[0])))
        return line + f"real tier {tier.folder} ({tier.source}: {counts})"
    return line + (f"real tier: {tier.reason()}" if tier.problem else
                   f"real tier: {tier.source} ({HOW_TO_GET}); the real_mazes cases skip")


def ci_problem(in_ci: bool) -> str | None:
    """In CI, a requested real tier that is missing or empty fails the run: the message."""
    tier = real_tier()
    return f"the real maze tier was requested but {tier.problem}" if in_ci and tier.problem \
        else None
