"""The trapezoid profile and the PD controller of the robot controller (paper sections F, G)."""
from __future__ import annotations

import pytest

from emulator.controller.pd import PdController
from emulator.controller.profile import (
    PROFILE_ACCEL, PROFILE_CRUISE, PROFILE_DECEL, PROFILE_DONE, TrapezoidProfile, stopping_counts,
)

PAPER = dict(start_pwm=30.0, max_pwm=120.0, accel_pwm=0.5, decel_pwm=0.7, decel_counts=100.0)


def paper_profile(total_counts: float, **changes) -> TrapezoidProfile:
    profile = TrapezoidProfile()
    values = dict(PAPER, **changes)
    profile.init(total_counts, values["start_pwm"], values["max_pwm"], values["accel_pwm"],
                 values["decel_pwm"], values["decel_counts"])
    return profile


def drive(profile: TrapezoidProfile, counts_per_tick_per_pwm: float, brake_lead_ticks: float = 0.0):
    """A robot whose speed follows the PWM at once: returns the PWM of every tick and the counts."""
    travelled = 0.0
    speed = 0.0
    pwms = []
    for _ in range(100000):
        pwm = profile.update(travelled, speed, speed * brake_lead_ticks)
        if profile.phase == PROFILE_DONE:
            return pwms, travelled
        pwms.append(pwm)
        speed = pwm * counts_per_tick_per_pwm
        travelled += speed
    raise AssertionError("the profile never finished")


def test_accelerates_from_the_start_speed_by_the_paper_rate_up_to_the_cruise_speed():
    profile = paper_profile(1e9)
    pwms = [profile.update(0.0, 0.0) for _ in range(400)]
    assert pwms[0] == pytest.approx(30.5)
    assert pwms[1] - pwms[0] == pytest.approx(0.5)
    assert max(pwms) == 120.0
    assert pwms.index(120.0) == 179  # (120 - 30) / 0.5 ticks
    assert profile.phase == PROFILE_CRUISE


def test_decelerates_at_the_paper_rate_within_decel_counts_of_the_target():
    profile = paper_profile(1000.0)
    profile.pwm = 100.0
    profile.phase = PROFILE_CRUISE
    profile.update(880.0, 0.0)  # 120 counts to go, standing still: no early deceleration
    assert profile.phase == PROFILE_CRUISE
    first = profile.update(901.0, 0.0)  # 99 counts to go
    assert profile.phase == PROFILE_DECEL
    assert first == pytest.approx(99.3)
    assert profile.update(910.0, 0.0) == pytest.approx(98.6)


def test_deceleration_never_goes_below_the_start_speed():
    profile = paper_profile(1000.0)
    profile.pwm = 31.0
    profile.phase = PROFILE_DECEL
    assert [profile.update(950.0 + i, 0.0) for i in range(4)] == [30.3, 30.0, 30.0, 30.0]


def test_finishes_at_the_target_minus_the_brake_lead():
    profile = paper_profile(500.0)
    assert profile.update(489.0, 4.0, 10.0) > 0
    assert profile.update(490.0, 4.0, 10.0) == 0.0
    assert profile.phase == PROFILE_DONE
    assert profile.update(0.0, 0.0) == 0.0  # stays done


def test_a_long_fast_move_starts_braking_early_enough_to_reach_the_floor_speed():
    # speed 0.25 counts/tick per PWM: at 120 PWM the robot covers 30 counts a tick, far more than
    # the paper's 100-count deceleration could absorb at 0.7 PWM per tick.
    profile = paper_profile(20000.0)
    pwms, travelled = drive(profile, 0.25)
    assert max(pwms) == 120.0
    assert pwms[-1] == pytest.approx(30.0)  # arrives at the floor speed, not at cruise
    assert travelled == pytest.approx(20000.0, abs=0.25 * 30.0 + 1e-9)


def test_a_one_cell_move_is_a_triangle_that_ends_at_the_floor_speed():
    pwms, travelled = drive(paper_profile(752.0), 0.35)
    peak = pwms.index(max(pwms))
    assert 0 < peak < len(pwms) - 1
    assert all(b >= a for a, b in zip(pwms[:peak], pwms[1:peak + 1]))
    assert all(b <= a for a, b in zip(pwms[peak:], pwms[peak + 1:]))
    assert pwms[-1] == pytest.approx(30.0)
    assert 752.0 - travelled < 0.35 * 30.0 + 1e-9


def test_the_step_baseline_drives_full_speed_to_the_end():
    profile = paper_profile(2000.0, start_pwm=255.0, max_pwm=255.0)
    pwms, _ = drive(profile, 0.1)
    assert set(pwms) == {255.0}


def test_stopping_counts_grows_with_the_speed():
    assert stopping_counts(30.0, 30.0, 0.7, 0.0) == 0.0
    slow = stopping_counts(60.0, 30.0, 0.7, 10.0)
    fast = stopping_counts(120.0, 30.0, 0.7, 20.0)
    assert 0 < slow < fast
    # (120 - 30) / 0.7 ticks at a mean of 20 * 150 / 240 counts per tick, plus 2 ticks of lag
    assert fast == pytest.approx(90 / 0.7 * 12.5 + 40.0)


def test_a_zero_length_move_is_done_at_once():
    profile = paper_profile(0.0)
    assert profile.phase == PROFILE_DONE
    assert profile.update(0.0, 0.0) == 0.0


def test_pd_is_kp_times_error_plus_kd_times_the_change_per_tick():
    pd = PdController()
    assert pd.update(10.0, 0.5, 0.05) == pytest.approx(5.0)  # no derivative on the first update
    assert pd.update(14.0, 0.5, 0.05) == pytest.approx(7.0 + 0.2)
    assert pd.update(4.0, 0.5, 0.05) == pytest.approx(2.0 - 0.5)
    assert pd.error == 4.0 and pd.previous_error == 14.0
    pd.reset()
    assert pd.update(-6.0, 5.0, 0.05) == pytest.approx(-30.0)


def test_profile_phases_are_the_documented_values():
    assert (PROFILE_ACCEL, PROFILE_CRUISE, PROFILE_DECEL, PROFILE_DONE) == (0, 1, 2, 3)
