"""The firmware's f32 <-> fixed-point conversions (fixed_point.cpp, native build): the only way
f32 values (PARAM_SET/PARAM_VALUE, TELEMETRY's pose) enter and leave the integer firmware. Both
must round as Python does: round(f * 2**frac_bits) with halves to even, and the nearest f32
(halves to even) of value * 2**-frac_bits."""
from __future__ import annotations

import struct

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from tests.conftest import examples, require_tools

pytestmark = pytest.mark.timeout(120)
SETTINGS = settings(max_examples=examples(500), deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module")
def fw():
    require_tools("g++", "make")
    from tests import firmware_native
    return firmware_native.load()


def f32_bits(value: float) -> int:
    return struct.unpack("<I", struct.pack("<f", value))[0]


def f32(bits: int) -> float:
    return struct.unpack("<f", struct.pack("<I", bits))[0]


@SETTINGS
@given(frac_bits=st.integers(0, 16), data=st.data())
def test_fixed_from_f32_rounds_halves_to_even(fw, frac_bits, data):
    limit = 2.0 ** (30 - frac_bits)  # the result fits an int32 (the parameters' ranges do)
    value = data.draw(st.floats(-limit, limit, width=32) | st.sampled_from([0.5, 1.5, 2.5, -0.5, -2.5, 0.0, -0.0]))
    value = value / 2 ** frac_bits if data.draw(st.booleans()) else value  # halves of the step too
    value = f32(f32_bits(value))
    assert fw.fixed_from_f32_bits(f32_bits(value), frac_bits) == round(value * 2 ** frac_bits)


@SETTINGS
@given(value=st.integers(-(2 ** 31), 2 ** 31 - 1), frac_bits=st.integers(0, 29))
def test_f32_from_fixed_is_the_nearest_f32(fw, value, frac_bits):
    assert fw.f32_bits_from_fixed(value, frac_bits) == f32_bits(value / 2 ** frac_bits)


def test_the_paper_values_in_their_formats(fw):
    assert fw.fixed_from_f32_bits(f32_bits(0.7), 10) == 717
    assert fw.fixed_from_f32_bits(f32_bits(0.05), 10) == 51
    assert fw.fixed_from_f32_bits(f32_bits(30.5), 0) == 30  # an integer parameter: halves to even
    assert fw.fixed_from_f32_bits(f32_bits(-14.0), 4) == -224
    assert f32(fw.f32_bits_from_fixed(717, 10)) == 0.7001953125
