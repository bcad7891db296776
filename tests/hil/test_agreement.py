"""On the same maze the board under test and the emulator enter the same cells in the same order,
facing the same way: the board's protocol-HIL run against the emulator's own full-physics run
(its Python controller in this process). With --board sim this is the firmware (C++) against the
emulator (Python); with --board emu it checks that the HIL loop changes nothing."""
from __future__ import annotations

import pytest

from emulator.maze import load_maze
from groundstation.hil.expected import emulator_run, first_difference
from hil.groups import per_maze
from hil.mazes import HIL_MAZES

pytestmark = pytest.mark.timeout(300)


@pytest.mark.parametrize("name", per_maze(HIL_MAZES[:2]))
def test_board_and_emulator_make_the_same_moves(protocol_runs, name):
    outcome = protocol_runs(name)
    emulator_exploration, emulator_speed_run = emulator_run(load_maze(name),
                                                            "floodfill", None)
    assert len(emulator_exploration) > 0 and len(emulator_speed_run) > 0
    assert first_difference(outcome.exploration_moves, emulator_exploration) is None
    assert first_difference(outcome.speed_run_moves, emulator_speed_run) is None
