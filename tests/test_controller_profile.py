"""The trapezoid profile and the PD controller of the robot controller (paper sections F, G), in
the controller's integers: counts Q4, PWM Q10, gains Q10 (docs/CONTROLLER.md)."""
from __future__ import annotations

import pytest

from emulator.controller.pd import PdController
from emulator.controller.profile import (
    PROFILE_ACCEL, PROFILE_CRUISE, PROFILE_DECEL, PROFILE_DONE, TrapezoidProfile, stopping_counts_q4,
)

Q4, Q10 = 16, 1024
# the paper's profile as the board holds it: 0.5 is exact in Q10, 0.7 is 717/1024
PAPER = dict(start_pwm=30 * Q10, max_pwm=120 * Q10, accel_pwm=Q10 // 2, decel_pwm=round(0.7 * Q10),
             decel_counts=100 * Q4)


def paper_profile(total_counts: float, **changes) -> TrapezoidProfile:
    profile = TrapezoidProfile()
    values = dict(PAPER, **changes)
    profile.init(round(total_counts * Q4), values["start_pwm"], values["max_pwm"],
                 values["accel_pwm"], values["decel_pwm"], values["decel_counts"])
    return profile


def drive(profile: TrapezoidProfile, counts_per_tick_per_pwm: float, brake_lead_ticks: float = 0.0):
    """A robot whose speed follows the PWM at once: the PWM of every tick (in PWM) and the counts."""
    travelled_q4 = 0
    speed_q4 = 0
    pwms = []
    for _ in range(100000):
        pwm_q10 = profile.update(travelled_q4, speed_q4, int(speed_q4 * brake_lead_ticks))
        if profile.phase == PROFILE_DONE:
            return pwms, travelled_q4 / Q4
        pwms.append(pwm_q10 / Q10)
        speed_q4 = int(pwm_q10 / Q10 * counts_per_tick_per_pwm * Q4)
        travelled_q4 += speed_q4
    raise AssertionError("the profile never finished")


def test_accelerates_from_the_start_speed_by_the_paper_rate_up_to_the_cruise_speed():
    profile = paper_profile(1e6)
    pwms = [profile.update(0, 0) for _ in range(400)]
    assert pwms[0] == 30 * Q10 + Q10 // 2
    assert pwms[1] - pwms[0] == Q10 // 2
    assert max(pwms) == 120 * Q10
    assert pwms.index(120 * Q10) == 179  # (120 - 30) / 0.5 ticks
    assert profile.phase == PROFILE_CRUISE


def test_decelerates_at_the_paper_rate_within_decel_counts_of_the_target():
    profile = paper_profile(1000)
    profile.pwm_q10 = 100 * Q10
    profile.phase = PROFILE_CRUISE
    profile.update(880 * Q4, 0)  # 120 counts to go, standing still: no early deceleration
    assert profile.phase == PROFILE_CRUISE
    first = profile.update(901 * Q4, 0)  # 99 counts to go
    assert profile.phase == PROFILE_DECEL
    assert first == 100 * Q10 - 717
    assert profile.update(910 * Q4, 0) == 100 * Q10 - 2 * 717


def test_deceleration_never_goes_below_the_start_speed():
    profile = paper_profile(1000)
    profile.pwm_q10 = 31 * Q10
    profile.phase = PROFILE_DECEL
    assert [profile.update((950 + i) * Q4, 0) for i in range(4)] == \
        [31 * Q10 - 717, 30 * Q10, 30 * Q10, 30 * Q10]


def test_finishes_at_the_target_minus_the_brake_lead():
    profile = paper_profile(500)
    assert profile.update(489 * Q4, 4 * Q4, 10 * Q4) > 0
    assert profile.update(490 * Q4, 4 * Q4, 10 * Q4) == 0
    assert profile.phase == PROFILE_DONE
    assert profile.update(0, 0) == 0  # stays done


def test_a_long_fast_move_starts_braking_early_enough_to_reach_the_floor_speed():
    # speed 0.25 counts/tick per PWM: at 120 PWM the robot covers 30 counts a tick, far more than
    # the paper's 100-count deceleration could absorb at 0.7 PWM per tick.
    profile = paper_profile(20000)
    pwms, travelled = drive(profile, 0.25)
    assert max(pwms) == 120.0
    assert pwms[-1] == 30.0  # arrives at the floor speed, not at cruise
    assert travelled == pytest.approx(20000.0, abs=0.25 * 30.0 + 1 / Q4)


def test_a_one_cell_move_is_a_triangle_that_ends_at_the_floor_speed():
    pwms, travelled = drive(paper_profile(752), 0.35)
    peak = pwms.index(max(pwms))
    assert 0 < peak < len(pwms) - 1
    assert all(b >= a for a, b in zip(pwms[:peak], pwms[1:peak + 1]))
    assert all(b <= a for a, b in zip(pwms[peak:], pwms[peak + 1:]))
    assert pwms[-1] == 30.0
    assert 752.0 - travelled < 0.35 * 30.0 + 1 / Q4


def test_the_step_baseline_drives_full_speed_to_the_end():
    profile = paper_profile(2000, start_pwm=255 * Q10, max_pwm=255 * Q10)
    pwms, _ = drive(profile, 0.1)
    assert set(pwms) == {255.0}


def test_stopping_counts_grows_with_the_speed():
    assert stopping_counts_q4(30 * Q10, 30 * Q10, 717, 0) == 0
    slow = stopping_counts_q4(60 * Q10, 30 * Q10, 717, 10 * Q4)
    fast = stopping_counts_q4(120 * Q10, 30 * Q10, 717, 20 * Q4)
    assert 0 < slow < fast
    # (120 - 30) / 0.7 ticks at a mean of 20 * 150 / 240 counts per tick, plus 2 ticks of lag
    assert fast / Q4 == pytest.approx(90 / (717 / Q10) * 12.5 + 40.0, rel=2e-3)


def test_a_zero_length_move_is_done_at_once():
    profile = paper_profile(0)
    assert profile.phase == PROFILE_DONE
    assert profile.update(0, 0) == 0


def test_pd_is_kp_times_error_plus_kd_times_the_change_per_tick():
    pd = PdController()
    kp, kd = Q10 // 2, 51  # 0.5 and 0.0498 (0.05 in Q10)
    assert pd.update(10 * Q4, kp, kd) == 5 * Q10  # no derivative on the first update
    assert pd.update(14 * Q4, kp, kd) == (kp * 14 * Q4 + kd * 4 * Q4) >> 4  # 7.2 PWM
    assert pd.update(4 * Q4, kp, kd) == (kp * 4 * Q4 - kd * 10 * Q4) >> 4  # 1.5 PWM
    assert pd.error_q4 == 4 * Q4
    pd.reset()
    assert pd.update(-6 * Q4, 5 * Q10, kd) == -30 * Q10


def test_the_pd_holds_a_wild_error_to_its_limit():
    pd = PdController()
    assert pd.update(1 << 30, 50 * Q10, 10 * Q10) == (50 * Q10 * ((1 << 14) - 1)) >> 4
    assert pd.error_q4 == (1 << 14) - 1


def test_profile_phases_are_the_documented_values():
    assert (PROFILE_ACCEL, PROFILE_CRUISE, PROFILE_DECEL, PROFILE_DONE) == (0, 1, 2, 3)
