"""Issue 7's timing and stack budgets, cycle-exact: the real firmware ELF in simavr
(groundstation.sim.SimAvr), driven over its pty like a board: the handshake, a parameter list,
START_EXPLORE in the default 16x16 maze (its first SENSE_UPDATE floods the unknown maze: a full
16x16 flood fill over all 256 cells), a second of control ticks of the forward motion that
follows, DIAGNOSTICS, STOP. The firmware marks its regions on the debug pin (docs/SIM.md:
region 1 control tick, region 2 flood fill); the harness counts the cycles between the edges and
scans the stack paint. Budgets: flood <= 48,000 cycles, tick <= 8,000 cycles, >= 256 B of SRAM
never used. The figures go to docs/BENCHMARKS.md (## Firmware (issue 7))."""
from __future__ import annotations

import time

import pytest

from groundstation.commands import firmware
from groundstation.link import BoardClient, Link
from groundstation.link.params import Params
from tests.conftest import require_tools
from tests.sim_support import require_sim_tools

pytestmark = pytest.mark.timeout(300)

FLOOD_BUDGET_CYCLES = 48_000
TICK_BUDGET_CYCLES = 8_000
STACK_UNUSED_BUDGET_BYTES = 256
REGION_TICK, REGION_FLOOD = 1, 2
RUN_WALL_S = 3.0  # the simulator runs at about 3x real time here: ~1 s of simulated ticks


@pytest.fixture(scope="module")
def run():
    """One simavr run of the firmware doing real work; its statistics and DIAGNOSTICS."""
    require_tools("avr-gcc", "avr-g++", "avr-size", "make", "gcc")
    require_sim_tools()  # the harness (skips naming the Debian packages; fails in CI)
    from groundstation.sim import SimAvr
    elf = firmware.build(quiet=True)
    sim = SimAvr(elf, reset_on_open=True)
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


def test_full_flood_fill_within_48000_cycles(run, record_property):
    stats, diagnostics = run
    flood = stats.regions.get(REGION_FLOOD)
    assert flood is not None and flood.count >= 1, "no flood fill was measured (region 2)"
    record_property("flood_cycles_max", flood.max_cycles)
    print(f"flood fill: {flood.count} floods, cycles min {flood.min_cycles} max {flood.max_cycles}; "
          f"DIAGNOSTICS.flood_cycles {diagnostics.flood_cycles}")
    assert flood.max_cycles <= FLOOD_BUDGET_CYCLES
    # the firmware's own figure (its last flood, on the board clock's 64-cycle steps plus the two
    # clock reads) is one of the harness's floods
    clock_slack_cycles = 256
    assert flood.min_cycles - clock_slack_cycles <= diagnostics.flood_cycles <= flood.max_cycles + clock_slack_cycles


def test_control_tick_within_8000_cycles(run, record_property):
    stats, diagnostics = run
    tick = stats.regions.get(REGION_TICK)
    assert tick is not None and tick.count >= 20, "too few control ticks were measured (region 1)"
    record_property("tick_cycles_max", tick.max_cycles)
    print(f"control tick: {tick.count} ticks, cycles min {tick.min_cycles} mean "
          f"{tick.mean_cycles:.0f} max {tick.max_cycles}; DIAGNOSTICS.tick_cycles_max "
          f"{diagnostics.tick_cycles_max}")
    assert tick.max_cycles <= TICK_BUDGET_CYCLES


def test_stack_leaves_256_bytes_unused(run, record_property):
    stats, diagnostics = run
    record_property("stack_unused_bytes", stats.stack_unused_bytes)
    print(f"stack: {stats.stack_unused_bytes} B of SRAM never used (firmware's own scan: "
          f"{diagnostics.stack_free_bytes} B)")
    assert stats.stack_unused_bytes >= STACK_UNUSED_BUDGET_BYTES
