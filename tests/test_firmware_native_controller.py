"""Differential tests: the firmware's trapezoid profile and PD (native build) against the Python
controller (emulator/controller/profile.py and pd.py) for the same inputs. Both compute in the
same integers (counts Q4, PWM Q10, gains Q10: docs/CONTROLLER.md), so the outputs are equal."""
from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from emulator.controller.pd import PdController
from emulator.controller.profile import PROFILE_DONE, TrapezoidProfile, stopping_counts_q4

from tests.conftest import require_tools
from tests.conftest import examples

pytestmark = pytest.mark.timeout(120)
SETTINGS = settings(max_examples=examples(200), deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])
Q4, Q10 = 16, 1024
# the parameters' ranges in the controller's formats (protocol/schema.py)
PWM = st.integers(0, 255 * Q10)
PWM_RATE = st.integers(10, 50 * Q10)            # 0.01..50 per tick
COUNTS = st.integers(0, 5000 * Q4)
SPEED = st.integers(0, (1 << 15) - 1)           # the motion's SPEED_LIMIT_Q4


@pytest.fixture(scope="module")
def fw():
    require_tools("g++", "make")
    from tests import firmware_native
    return firmware_native.load()


@SETTINGS
@given(total=COUNTS, start=st.integers(0, 100 * Q10), max_pwm=st.integers(1 * Q10, 255 * Q10),
       accel=PWM_RATE, decel=PWM_RATE, decel_counts=COUNTS,
       speeds=st.lists(SPEED.map(lambda s: s // 64), min_size=1, max_size=400),
       brake_lead=st.integers(0, 30 * Q4))
def test_profile_equals_python(fw, total, start, max_pwm, accel, decel, decel_counts, speeds, brake_lead):
    python = TrapezoidProfile()
    python.init(total, start, max_pwm, accel, decel, decel_counts)
    fw.profile_init(total, start, max_pwm, accel, decel, decel_counts)
    travelled = 0
    for speed in speeds:
        expected = python.update(travelled, speed, brake_lead)
        got, phase = fw.profile_update(travelled, speed, brake_lead)
        assert (got, phase) == (expected, python.phase), f"at {travelled} counts (Q4)"
        travelled += speed


@SETTINGS
@given(pwm=PWM, floor_pwm=PWM, decel=PWM_RATE, speed=SPEED)
def test_stopping_counts_equals_python(fw, pwm, floor_pwm, decel, speed):
    assert fw.stopping_counts(pwm, floor_pwm, decel, speed) == \
        stopping_counts_q4(pwm, floor_pwm, decel, speed)


@SETTINGS
@given(errors=st.lists(st.integers(-(1 << 20), 1 << 20), min_size=1, max_size=100),
       kp=st.integers(0, 50 * Q10), kd=st.integers(0, 10 * Q10))
def test_pd_equals_python(fw, errors, kp, kd):
    """Errors beyond the PD's limit included: both hold them to PD_ERROR_LIMIT_Q4."""
    python = PdController()
    fw.pd_reset()
    for error in errors:
        assert fw.pd_update(error, kp, kd) == python.update(error, kp, kd)


def test_paper_profile_shape(fw):
    """The paper's numbers: start 30, +0.5 per tick (exact in Q10), cruise, then -0.7 per tick
    (717/1024) near the end."""
    fw.profile_init(750 * Q4, 30 * Q10, 120 * Q10, Q10 // 2, round(0.7 * Q10), 100 * Q4)
    pwms = []
    travelled = 0
    while True:
        pwm, phase = fw.profile_update(travelled, 1 * Q4)
        if phase == PROFILE_DONE:
            break
        pwms.append(pwm)
        travelled += 1 * Q4
    assert pwms[0] == 30 * Q10 + Q10 // 2 and pwms[1] == 31 * Q10
    assert max(pwms) <= 120 * Q10 and pwms[-1] >= 30 * Q10
    assert pwms[-2] - pwms[-1] in (0, 717)
