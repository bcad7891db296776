"""Builds the simavr harness (sim/harness/*.c -> mmsim) and the harness's test sketch on demand.

The build runs `make -C sim` (the one build definition) under a file lock, so parallel test
workers never race; make rebuilds only when a source changed. The binaries go to sim/build/, or
to ~/.cache/micromouse-gs/sim when the source tree is read-only. Missing tools raise
SimToolsMissing, whose message names the Debian packages to install.
"""
from __future__ import annotations

import fcntl
import os
import shutil
import subprocess
from contextlib import contextmanager
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
SIM_SOURCE_DIR = REPO_ROOT / "sim"
SIMAVR_HEADER = Path("/usr/include/simavr/sim_avr.h")
HARNESS_PACKAGES = "gcc make libsimavr-dev simavr"
SKETCH_PACKAGES = "gcc-avr avr-libc"
ARDUINO_CORE_DIR = Path("/usr/share/arduino/hardware/arduino/avr/cores/arduino")
DEFAULT_FIRMWARE_ELF = REPO_ROOT / "arduino" / "build" / "micromouse.elf"


class SimToolsMissing(RuntimeError):
    """A tool or library the simulator build needs is not installed."""


class SimBuildFailed(RuntimeError):
    """The harness or sketch did not compile; the message carries the compiler's output."""


def missing_harness_tools() -> list[str]:
    """What is missing to build the harness, as human-readable names; empty when all is there."""
    missing = [tool for tool in ("make",) if shutil.which(tool) is None]
    if shutil.which("cc") is None and shutil.which("gcc") is None:
        missing.append("gcc")
    if not SIMAVR_HEADER.exists():
        missing.append(f"the simavr headers ({SIMAVR_HEADER})")
    if not (SIM_SOURCE_DIR / "Makefile").exists():
        missing.append(f"the harness sources ({SIM_SOURCE_DIR}; run from a checkout of the repo)")
    return missing


def missing_sketch_tools() -> list[str]:
    """What is missing to compile an AVR sketch with avr-gcc."""
    return [tool for tool in ("avr-gcc",) if shutil.which(tool) is None]


def build_dir() -> Path:
    """sim/build/ when the source tree is writable, else a per-user cache directory."""
    local = SIM_SOURCE_DIR / "build"
    try:
        local.mkdir(exist_ok=True)
        if os.access(local, os.W_OK):
            return local
    except OSError:
        pass
    cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "micromouse-gs" / "sim"
    cache.mkdir(parents=True, exist_ok=True)
    return cache


@contextmanager
def build_lock(directory: Path):
    """Holds an exclusive lock on `directory`/.build.lock (created with the directory): one build
    at a time there across processes (parallel test workers, `gs` commands)."""
    directory.mkdir(parents=True, exist_ok=True)
    with open(directory / ".build.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


def _make(target: str, output: Path) -> Path:
    directory = output.parent
    with build_lock(directory):
        result = subprocess.run(
            ["make", "-s", "-C", str(SIM_SOURCE_DIR), f"BUILD={directory}", target],
            capture_output=True, text=True, check=False)
    if result.returncode != 0 or not output.exists():
        raise SimBuildFailed(f"make -C {SIM_SOURCE_DIR} {target} failed:\n{result.stdout}{result.stderr}")
    return output


def _require(missing: list[str], what: str, packages: str) -> None:
    if missing:
        raise SimToolsMissing(f"cannot build {what}: missing {', '.join(missing)}; install the "
                              f"Debian packages {packages} (apt-get install {packages})")


def ensure_harness() -> Path:
    """Builds the harness if needed and returns the path of the mmsim executable."""
    _require(missing_harness_tools(), "the simavr harness", HARNESS_PACKAGES)
    directory = build_dir()
    return _make(str(directory / "mmsim"), directory / "mmsim")


def ensure_testsketch() -> Path:
    """Builds sim/testsketch/testsketch.c with avr-gcc and returns the ELF's path."""
    _require(missing_harness_tools() + missing_sketch_tools(), "the test sketch",
             f"{SKETCH_PACKAGES} {HARNESS_PACKAGES}")
    directory = build_dir()
    return _make(str(directory / "testsketch.elf"), directory / "testsketch.elf")


def ensure_arduino_tick() -> Path:
    """Builds sim/testsketch/arduino_tick.cpp on Debian's Arduino core; returns the ELF's path."""
    missing = missing_harness_tools() + missing_sketch_tools()
    if not ARDUINO_CORE_DIR.is_dir():
        missing.append(f"the Arduino core ({ARDUINO_CORE_DIR})")
    _require(missing, "the Arduino-core test sketch",
             f"arduino-core-avr {SKETCH_PACKAGES} {HARNESS_PACKAGES}")
    directory = build_dir()
    return _make(str(directory / "arduino_tick.elf"), directory / "arduino_tick.elf")
