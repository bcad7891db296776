"""The firmware at a 2 ms control period (500 Hz, issue 15), pin level (--board sim only): the
pin-level co-simulation of paper-4x4 and two 16x16 corpus mazes (corpus-01, corpus-02, the
quickest; docs/HIL.md) with `control_period_ms` set to 2 before the run: the maze solved (goal,
return, the speed run equal to the shortest path, the cell-level simulator's exploration, no
collision), no control tick late by a whole period (DIAGNOSTICS.ticks_overrun 0), and the
planning on entering a cell (region 3) within its budget. The paper's 16 ms stays the default;
only these runs change it. Slow: each run is a whole maze under simavr (about 1-2 minutes)."""
from __future__ import annotations

import pytest

from groundstation.commands.firmware import PLAN_BUDGET_CYCLES
from hil.groups import maze_group
from hil.mazes import CORPUS_MAZES
from hil.test_maze_runs import assert_solved

PERIOD_MS = 2
MAZES = ("paper-4x4",) + tuple(CORPUS_MAZES[:2])
REGION_PLAN = 3

pytestmark = [pytest.mark.firmware, pytest.mark.slow, pytest.mark.timeout(300)]


@pytest.fixture(scope="session")
def fast_period_runs(board_kind, firmware_elf, board_pool):
    """fast_period_runs(maze) -> the HilOutcome of a pin-level run at a 2 ms control period
    (its own harness process, ended before this returns), once per maze."""
    from emulator.maze import load_maze
    from groundstation.hil import HilOptions, PinCosim

    if board_kind != "sim":
        pytest.skip("pin-level co-simulation runs the firmware ELF in simavr: use --board sim")
    outcomes = {}

    def run(name: str):
        if name not in outcomes:
            board_pool.release_simulator()
            with PinCosim(firmware_elf, load_maze(name)) as cosim:
                cosim.client.params.set("control_period_ms", PERIOD_MS)
                outcomes[name] = cosim.run(HilOptions(), say=print)
        return outcomes[name]
    return run


@pytest.mark.parametrize("name", [pytest.param(m, marks=maze_group(f"{m}-2ms")) for m in MAZES])
def test_the_maze_is_solved_at_a_2_ms_control_period(fast_period_runs, name, record_property):
    outcome = fast_period_runs(name)
    report = "\n".join(outcome.lines())
    print(report)
    regions = outcome.simulator["regions"]
    plan = regions.get(REGION_PLAN)
    record_property("ticks_overrun", outcome.diagnostics["ticks_overrun"])
    record_property("tick_cycles_max", regions[1]["max_cycles"])
    record_property("plan_cycles_max", plan["max_cycles"] if plan else None)
    assert_solved(outcome)
    assert outcome.diagnostics["ticks_overrun"] == 0, report
    assert plan is not None and plan["max_cycles"] <= PLAN_BUDGET_CYCLES, report
