"""Issue 7's timing and stack budgets, cycle-exact, on the real firmware ELF in simavr
(groundstation.sim.SimAvr). The firmware marks its regions on the debug pin (docs/SIM.md: region 1
control tick, region 2 flood fill); the harness counts the cycles between the edges and scans the
stack paint. Budgets: tick <= 8,000 cycles, flood <= 48,000 cycles, >= 256 B of SRAM never used
(groundstation/commands/firmware.py). Two runs:

- the moving robot (`moving_run`): the pin-level co-simulation of paper-4x4 (groundstation.hil
  PinCosim: the physics drives the ADC and encoder pins, the firmware's own IR sampling, encoder
  interrupts and motor code run in NORMAL mode): exploration, return and speed run, every control
  tick of it measured. This is the control-tick budget where the robot moves (forward, turns,
  front-wall alignment); the HIL pass (`pytest tests/hil --board sim`) asserts the same on every
  HIL maze, and in protocol HIL.
- the robot stalled (`stalled_run`): the ELF free-running with no plant, driven over its pty like
  a board: the handshake, a parameter list, START_EXPLORE in the default 16x16 maze (its first
  SENSE_UPDATE floods the unknown maze: a full 16x16 flood over all 256 cells), about a second of
  control ticks, DIAGNOSTICS, STOP. The encoders never change and the IR reads 0, so its ticks are
  a stalled forward motion and then idle ones: cheap ticks, not the moving-robot budget. It is the
  run for the worst flood (every cell unknown) and checks DIAGNOSTICS.flood_cycles.

The figures go to docs/BENCHMARKS.md (## Firmware (issue 7))."""
from __future__ import annotations

import time

import pytest

from groundstation.commands import firmware
from groundstation.commands.firmware import (FLOOD_BUDGET_CYCLES, STACK_UNUSED_BUDGET_BYTES,
                                             TICK_BUDGET_CYCLES)
from groundstation.link import BoardClient, Link
from groundstation.link.params import Params
from tests.conftest import require_tools
from tests.sim_support import require_sim_tools

# with `--dist loadgroup` the module's tests (and its runs) stay on one pytest-xdist worker
pytestmark = [pytest.mark.timeout(300), pytest.mark.xdist_group("firmware-sim-timing")]

REGION_TICK, REGION_FLOOD = 1, 2
RUN_WALL_S = 3.0  # the simulator runs at about 3x real time here: ~1 s of simulated ticks
# the firmware's own figures read the board clock (64-cycle steps) around the region
CLOCK_SLACK_CYCLES = 256
MOVING_MAZE = "paper-4x4"
MOVING_RUN_MIN_TICKS = 1_000      # ~30 s simulated at one tick per 16 ms: about 1,850


def _firmware_elf():
    require_tools("avr-gcc", "avr-g++", "avr-size", "make", "gcc")
    require_sim_tools()  # the harness (skips naming the Debian packages; fails in CI)
    return firmware.build(quiet=True)


@pytest.fixture(scope="module")
def stalled_run():
    """One free-running simavr run of the firmware with no plant; its statistics and
    DIAGNOSTICS."""
    from groundstation.sim import SimAvr
    sim = SimAvr(_firmware_elf(), reset_on_open=True)
    link = None
    try:
        sim.start()
        link = Link(sim.pty_path, hello_timeout_s=20.0)
        link.open()  # waits for HELLO (NoHello says so)
        client = BoardClient(link)
        params = Params(client).list()
        assert len(params) == link.hello.param_count
        run_started = client.long_command("START_EXPLORE", 0, 255, 255)  # a run: IN_PROGRESS
        assert run_started.ack.result in (0, 1), run_started.ack
        time.sleep(RUN_WALL_S)
        diagnostics = client.diagnostics()
        client.command("STOP")
        stats = sim.stats()
        yield stats, diagnostics
    finally:
        if link is not None:
            link.close()
        sim.stop()


@pytest.fixture(scope="module")
def moving_run():
    """The pin-level co-simulation of paper-4x4 (its own harness process, ended before this
    returns): the HilOutcome, with the harness's regions and the board's DIAGNOSTICS."""
    from emulator.maze import load_maze
    from groundstation.hil import HilOptions, PinCosim

    with PinCosim(_firmware_elf(), load_maze(MOVING_MAZE)) as cosim:
        return cosim.run(HilOptions(), say=print)


def test_moving_robot_control_tick_within_8000_cycles(moving_run, record_property):
    """Every control tick of a whole maze run with the robot moving (region 1 over the run), and
    the flood fills and the stack of that run."""
    outcome = moving_run
    report = "\n".join(outcome.lines())
    print(report)
    assert outcome.success, f"the co-simulated run did not solve {MOVING_MAZE}:\n{report}"
    regions = outcome.simulator["regions"]
    tick, flood = regions.get(REGION_TICK), regions.get(REGION_FLOOD)
    assert tick is not None and tick["count"] >= MOVING_RUN_MIN_TICKS, \
        f"too few control ticks were measured (region 1): {tick}"
    assert flood is not None, "no flood fill was measured (region 2)"
    record_property("moving_tick_cycles_max", tick["max_cycles"])
    record_property("moving_flood_cycles_max", flood["max_cycles"])
    assert tick["max_cycles"] <= TICK_BUDGET_CYCLES, \
        f"control tick of the moving robot over budget: {tick} (budget {TICK_BUDGET_CYCLES})"
    assert flood["max_cycles"] <= FLOOD_BUDGET_CYCLES, flood
    assert outcome.simulator["stack_unused_bytes"] >= STACK_UNUSED_BUDGET_BYTES
    # the board's own figure (what DIAGNOSTICS reports on a real Nano) is the harness's maximum
    reported = outcome.diagnostics["tick_cycles_max"]
    assert abs(reported - tick["max_cycles"]) <= CLOCK_SLACK_CYCLES, (reported, tick)


def test_full_flood_fill_within_48000_cycles(stalled_run, record_property):
    """The flood of the unknown 16x16 maze (all 256 cells), the worst a flood gets."""
    stats, diagnostics = stalled_run
    flood = stats.regions.get(REGION_FLOOD)
    assert flood is not None and flood.count >= 1, "no flood fill was measured (region 2)"
    record_property("flood_cycles_max", flood.max_cycles)
    print(f"flood fill: {flood.count} floods, cycles min {flood.min_cycles} max {flood.max_cycles}; "
          f"DIAGNOSTICS.flood_cycles {diagnostics.flood_cycles}")
    assert flood.max_cycles <= FLOOD_BUDGET_CYCLES
    # the firmware's own figure (its last flood) is one of the harness's floods
    assert (flood.min_cycles - CLOCK_SLACK_CYCLES <= diagnostics.flood_cycles
            <= flood.max_cycles + CLOCK_SLACK_CYCLES)


def test_stalled_robot_tick_within_8000_cycles(stalled_run, record_property):
    """The ticks of a stalled forward motion and of idling (no plant: the encoders never move):
    not the moving robot's budget, which test_moving_robot_control_tick_within_8000_cycles
    checks."""
    stats, diagnostics = stalled_run
    tick = stats.regions.get(REGION_TICK)
    assert tick is not None and tick.count >= 20, "too few control ticks were measured (region 1)"
    record_property("stalled_tick_cycles_max", tick.max_cycles)
    print(f"control tick, robot stalled: {tick.count} ticks, cycles min {tick.min_cycles} mean "
          f"{tick.mean_cycles:.0f} max {tick.max_cycles}; DIAGNOSTICS.tick_cycles_max "
          f"{diagnostics.tick_cycles_max}")
    assert tick.max_cycles <= TICK_BUDGET_CYCLES


def test_stack_leaves_256_bytes_unused(stalled_run, record_property):
    stats, diagnostics = stalled_run
    record_property("stack_unused_bytes", stats.stack_unused_bytes)
    print(f"stack: {stats.stack_unused_bytes} B of SRAM never used (firmware's own scan: "
          f"{diagnostics.stack_free_bytes} B)")
    assert stats.stack_unused_bytes >= STACK_UNUSED_BUDGET_BYTES
