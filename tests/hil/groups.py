"""pytest-xdist groups for the HIL suite: every test of one maze in the group `maze-NAME`, so that
with `pytest -n N --dist loadgroup` one worker runs them all and the session fixtures that run the
maze (`protocol_runs`, `pin_runs`, tests/hil/conftest.py) run it once, not once per worker that
got one of its tests. Without xdist (or with another --dist) the marks change nothing."""
from __future__ import annotations

import pytest


def maze_group(name: str) -> pytest.MarkDecorator:
    return pytest.mark.xdist_group(f"maze-{name}")


def per_maze(names) -> list:
    """The maze names as parametrize values, each with its maze's group."""
    return [pytest.param(name, marks=maze_group(name)) for name in names]
