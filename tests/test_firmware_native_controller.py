"""Differential tests: the firmware's trapezoid profile and PD (native build, f32) against the
Python controller (emulator/controller/profile.py and pd.py) for the same inputs."""
from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from emulator.controller.pd import PdController
from emulator.controller.profile import TrapezoidProfile, stopping_counts

from tests.conftest import require_tools
from tests.conftest import examples

pytestmark = pytest.mark.timeout(120)
SETTINGS = settings(max_examples=examples(200), deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module")
def fw():
    require_tools("g++", "make")
    from tests import firmware_native
    return firmware_native.load()


def close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-3 * max(1.0, abs(a), abs(b))  # f32 against Python's f64


@SETTINGS
@given(total=st.floats(0, 5000), start=st.floats(0, 100), max_pwm=st.floats(1, 255),
       accel=st.floats(0.01, 50), decel=st.floats(0.01, 50), decel_counts=st.floats(0, 5000),
       speeds=st.lists(st.floats(0, 40), min_size=1, max_size=400),
       brake_lead=st.floats(0, 30))
def test_profile_equals_python(fw, total, start, max_pwm, accel, decel, decel_counts, speeds, brake_lead):
    python = TrapezoidProfile()
    python.init(total, start, max_pwm, accel, decel, decel_counts)
    fw.profile_init(total, start, max_pwm, accel, decel, decel_counts)
    travelled = 0.0
    for speed in speeds:
        expected = python.update(travelled, speed, brake_lead)
        got, phase = fw.profile_update(travelled, speed, brake_lead)
        if abs(total - travelled - brake_lead) < 1e-3 or abs(total - travelled - decel_counts) < 1e-3:
            return  # on a threshold f32 and f64 may round either way
        assert phase == python.phase, f"at {travelled} counts"
        assert close(got, expected), f"at {travelled} counts: C++ {got}, Python {expected}"
        travelled += speed


@SETTINGS
@given(pwm=st.floats(0, 255), floor_pwm=st.floats(0, 255), decel=st.floats(0.01, 50),
       speed=st.floats(0, 50))
def test_stopping_counts_equals_python(fw, pwm, floor_pwm, decel, speed):
    assert close(fw.stopping_counts(pwm, floor_pwm, decel, speed),
                 stopping_counts(pwm, floor_pwm, decel, speed))


@SETTINGS
@given(errors=st.lists(st.floats(-2000, 2000), min_size=1, max_size=100),
       kp=st.floats(0, 50), kd=st.floats(0, 10))
def test_pd_equals_python(fw, errors, kp, kd):
    python = PdController()
    fw.pd_reset()
    for error in errors:
        assert close(fw.pd_update(error, kp, kd), python.update(error, kp, kd))


def test_paper_profile_shape(fw):
    """The paper's numbers: start 30, +0.5 per tick, cruise, then -0.7 per tick near the end."""
    fw.profile_init(750.0, 30.0, 120.0, 0.5, 0.7, 100.0)
    pwms = []
    travelled = 0.0
    while True:
        pwm, phase = fw.profile_update(travelled, 1.0)
        if phase == 3:
            break
        pwms.append(pwm)
        travelled += 1.0
    assert pwms[0] == pytest.approx(30.5) and pwms[1] == pytest.approx(31.0)
    assert max(pwms) <= 120.0 and pwms[-1] >= 30.0
