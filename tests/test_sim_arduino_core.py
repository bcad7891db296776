"""A sketch on the Debian Arduino core (the firmware's base) under the harness, in lock-step:
HardwareSerial through the pty, attachInterrupt(CHANGE) counting encoder edges, analogRead with
the emitters switched by digitalWrite, analogWrite read back, the control tick measured."""
from __future__ import annotations

import pytest

from conftest import IN_CI
from groundstation.sim import SimAvr, SimToolsMissing
from groundstation.sim.build import ensure_arduino_tick
from sim_support import adc_counts, greeted_link, running

pytestmark = [pytest.mark.firmware, pytest.mark.timeout(120)]


@pytest.fixture(scope="module")
def arduino_elf():
    try:
        return ensure_arduino_tick()
    except SimToolsMissing as error:
        if IN_CI:
            pytest.fail(str(error))
        pytest.skip(str(error))


def test_arduino_core_sketch_runs_against_the_cosimulation(arduino_elf):
    with running(SimAvr(arduino_elf, lockstep=True)) as sim, greeted_link(sim, "HELLO") as link:
        link.write(b"echo me\n")
        assert link.read_lines(1) == ["echo me"]
        sim.set_adc_mv(0, 500, 3000)
        sim.encoder_edges("left", 50, sim.step_cycle, sim.step_cycle + 100 * 16_000)
        report = link.read_lines(1, timeout_s=30)[0]   # every 250 ticks of 2 ms
        assert report == f"T 50 {adc_counts(500)} {adc_counts(3000)}"
        outputs = sim.read_outputs()
        assert outputs.duty_left == (adc_counts(3000) - adc_counts(500)) // 4
        assert outputs.pin("D6") == 1
        # the tick switches the emitters; sampled every 0.1 ms, both levels show
        assert {sim.step_ms(0.1).emitter_side_on for _ in range(40)} == {False, True}
        stats = sim.stats()
    tick = stats.regions[1]
    assert tick.count >= 240 and 0 < tick.min_cycles <= tick.max_cycles
    assert 0 < stats.stack_unused_bytes < stats.ramend + 1 - stats.static_end
