"""Pin-level co-simulation (--board sim only): the firmware's own IR sampling, encoder interrupts
and motor driver code run unmodified in simavr against the physics (ADC voltages that follow the
emitter pins, quadrature edges, PWM registers and direction pins read back), and the firmware
solves paper-4x4 and three classic 16x16 mazes this way, making the same moves as in protocol
HIL and as the cell-level simulator."""
from __future__ import annotations

import pytest

from groundstation.hil.expected import first_difference
from hil.mazes import HIL_MAZES
from hil.test_maze_runs import assert_solved

pytestmark = [pytest.mark.firmware, pytest.mark.timeout(1200)]


@pytest.mark.parametrize("name", HIL_MAZES)
def test_pin_level_cosimulation_solves_the_maze(pin_runs, name, record_property):
    outcome = pin_runs(name)
    print("\n".join(outcome.lines()))
    record_property("sim_s_per_wall_s", round(outcome.sim_s_per_wall_s, 2))
    assert_solved(outcome)
    regions = outcome.simulator["regions"]
    assert 1 in regions, "the firmware marked no control tick on the debug pin (region 1)"
    assert 2 in regions, "the firmware marked no flood fill on the debug pin (region 2)"


@pytest.mark.parametrize("name", ("paper-4x4", "kirei"))
def test_pins_and_protocol_hil_make_the_same_moves(pin_runs, protocol_runs, name):
    pins, protocol = pin_runs(name), protocol_runs(name)
    assert first_difference(pins.exploration_moves, protocol.exploration_moves) is None
    assert first_difference(pins.speed_run_moves, protocol.speed_run_moves) is None
