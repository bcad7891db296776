"""The emulator's larger physics step (EMULATOR_CONFIG: 4 ms, implicit back-EMF damping) stays
close to the 1 ms reference: on an open floor within a small bound, and in a whole contest with
the same moves and a contest time within the noise seeds' own spread (or 1 %)."""
from __future__ import annotations

import pytest

from emulator.maze import load_maze
from emulator.physics.config import EMULATOR_CONFIG
from emulator.physics.step_error import PROFILES, contest_error, drive_error


def test_emulator_config_is_the_large_step():
    assert EMULATOR_CONFIG.substep_s == 0.004 and EMULATOR_CONFIG.implicit_motor_damping


@pytest.mark.parametrize("profile", sorted(PROFILES))
def test_open_floor_error_is_bounded(profile):
    error = drive_error(profile)
    assert error.position_mm <= 1.5 + 0.005 * error.distance_mm, error
    assert error.heading_deg <= 2.0, error
    assert error.encoder_counts <= 12, error       # 12 counts = 2.9 mm of wheel travel


def test_whole_contest_same_moves_and_time_within_the_noise():
    error = contest_error(load_maze("paper-4x4"), seeds=[0, 1])
    assert error.same_moves and error.all_succeeded, error
    bound = max(error.reference_spread_s, 0.01 * error.reference_mean_s)
    assert abs(error.mean_difference_s) <= bound, error
