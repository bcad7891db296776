"""pytest-xdist groups for the HIL suite: every test of one maze in the group `maze-NAME`, so that
with `pytest -n N --dist loadgroup` one worker runs them all and the session fixtures that run the
maze (`protocol_runs`, `pin_runs`, tests/hil/conftest.py) run it once, not once per worker that
got one of its tests. Without xdist (or with another --dist) the marks change nothing.

`runs_first(items)` (called by tests/hil/conftest.py) puts, within each group, the tests that make
the maze's runs before the ones that only judge them: xdist hands a worker the next group as soon
as at most two of its tests are left, so those two must be the quick ones, or the worker takes a
second maze while one long run of the first is still ahead and the other worker goes idle."""
from __future__ import annotations

import pytest

# the tests whose call makes a maze's run (the others of the group read the outcome)
RUN_MAKERS = ("test_protocol_hil_solves_the_maze", "test_pin_level_cosimulation_solves_the_maze")


def maze_group(name: str) -> pytest.MarkDecorator:
    return pytest.mark.xdist_group(f"maze-{name}")


def per_maze(names) -> list:
    """The maze names as parametrize values, each with its maze's group."""
    return [pytest.param(name, marks=maze_group(name)) for name in names]


def runs_first(items: list) -> None:
    """Reorders `items` in place: in each maze group the RUN_MAKERS first, the rest after, each
    in collection order; the group keeps the places its tests had, other items do not move."""
    places: dict[str, list[int]] = {}
    for index, item in enumerate(items):
        mark = item.get_closest_marker("xdist_group")
        if mark is not None and mark.args and str(mark.args[0]).startswith("maze-"):
            places.setdefault(mark.args[0], []).append(index)
    for indexes in places.values():
        group = sorted((items[i] for i in indexes),
                       key=lambda item: getattr(item, "originalname", item.name) not in RUN_MAKERS)
        for index, item in zip(indexes, group):
            items[index] = item
