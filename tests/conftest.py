"""Shared pytest configuration: firmware skips become failures in CI (CI=true)."""
from __future__ import annotations

import os
import shutil

import pytest

IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")
FIRMWARE_PACKAGES = "gcc-avr avr-libc arduino-core-avr arduino-builder simavr libsimavr-dev"


def require_tools(*tools: str) -> None:
    """Skip (or, in CI, fail) when a command-line tool the test needs is missing."""
    missing = [tool for tool in tools if shutil.which(tool) is None]
    if missing:
        message = (f"missing {', '.join(missing)}: install the Debian packages "
                   f"{FIRMWARE_PACKAGES} (apt-get install ...)")
        if IN_CI:
            pytest.fail(message)
        pytest.skip(message)


def pytest_addoption(parser):
    """--board for the HIL suite (its fixtures are in tests/hil/conftest.py)."""
    parser.addoption("--board", default="emu", metavar="emu|sim|PORT",
                     help="board for tests/hil: emu (default), sim (firmware in simavr) or a port")
