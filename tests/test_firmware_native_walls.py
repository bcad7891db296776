"""Differential test: the firmware's IR conversion (walls.cpp, the table-driven power function
behind ir_distance_mm, native build) against the Python model's raw_to_distance_mm
(emulator/physics/ir_model.py, the one conversion both sides share), over every ADC count and
calibrations across the parameter ranges; and the generated tables are current."""
from __future__ import annotations

import importlib.util
import struct
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from emulator.physics.ir_model import FIRMWARE_DEFAULT_CALIBRATION, raw_to_distance_mm

from tests.conftest import require_tools
from tests.conftest import examples

pytestmark = pytest.mark.timeout(120)
ARDUINO = Path(__file__).resolve().parent.parent / "arduino"
# the firmware's power function is accurate to 2e-5 relative; f32 adds 1e-7
TOLERANCE_RELATIVE = 3e-5
TOLERANCE_MM = 1e-3


@pytest.fixture(scope="module")
def fw():
    require_tools("g++", "make")
    from tests import firmware_native
    return firmware_native.load()


def close(got: float, want: float, c: float = 0.0) -> bool:
    # the relative error is the power term's, a * raw**-b = want - c: after the offset c cancels
    # most of it, what is left may be far smaller than that error
    return abs(got - want) <= TOLERANCE_MM + TOLERANCE_RELATIVE * (abs(want) + abs(c))


def test_default_calibration_every_count(fw):
    cal = FIRMWARE_DEFAULT_CALIBRATION
    for raw in range(0, 1024):
        want = raw_to_distance_mm(raw, cal.a, cal.b, cal.c)
        got = fw.ir_distance_mm(raw, cal.a, cal.b, cal.c)
        assert close(got, want, cal.c), f"raw {raw}: firmware {got} mm, Python {want} mm"


@settings(max_examples=examples(300), deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(raw=st.integers(0, 1023), a=st.floats(0.0, 1e5), b=st.floats(0.01, 5.0), c=st.floats(-500.0, 500.0))
def test_any_calibration_equals_python(fw, raw, a, b, c):
    a, b, c = (struct.unpack("<f", struct.pack("<f", v))[0] for v in (a, b, c))  # the board's f32
    want = raw_to_distance_mm(raw, a, b, c)
    got = fw.ir_distance_mm(raw, a, b, c)
    assert close(got, want, c), f"raw {raw} a {a} b {b} c {c}: firmware {got} mm, Python {want} mm"


def test_generated_tables_are_current():
    spec = importlib.util.spec_from_file_location("gen_ir_tables", ARDUINO / "tools" / "gen_ir_tables.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert (ARDUINO / "micromouse" / "ir_tables.h").read_text() == module.render(), \
        "arduino/micromouse/ir_tables.h is stale: run python arduino/tools/gen_ir_tables.py"
