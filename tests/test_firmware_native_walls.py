"""The IR conversion in integers: the firmware's (walls.cpp, native build) equals the Python
controller's (emulator/controller/ir_conversion.py) for every ADC count and calibrations across
the parameter ranges, and both stay close to the float model they stand for
(emulator/physics/ir_model.py raw_to_distance_mm); and the generated tables are current."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from emulator.controller.ir_conversion import ir_distance_q4
from emulator.physics.ir_model import FIRMWARE_DEFAULT_CALIBRATION, raw_to_distance_mm

from tests.conftest import require_tools
from tests.conftest import examples

pytestmark = pytest.mark.timeout(120)
ARDUINO = Path(__file__).resolve().parent.parent / "arduino"
Q4, Q12 = 16, 4096
# Against the float model with the same (quantized) a, b, c: the result's step (1/16 mm), and
# the power term's relative error (the Q16 exponent and the tables' 2^-16)
TOLERANCE_MM = 1 / 16
TOLERANCE_RELATIVE = 2e-4


@pytest.fixture(scope="module")
def fw():
    require_tools("g++", "make")
    from tests import firmware_native
    return firmware_native.load()


def quantized(a: float, b: float, c: float) -> tuple[int, int, int]:
    return round(a * Q4), round(b * Q12), round(c * Q4)


def close_to_model(got_q4: int, raw: int, a_q4: int, b_q12: int, c_q4: int) -> bool:
    a, b, c = a_q4 / Q4, b_q12 / Q12, c_q4 / Q4
    want = raw_to_distance_mm(raw, a, b, c)
    power_term = a * raw ** -b if raw > 0 else 0.0
    return abs(got_q4 / Q4 - want) <= TOLERANCE_MM + TOLERANCE_RELATIVE * power_term


def test_default_calibration_every_count(fw):
    cal = FIRMWARE_DEFAULT_CALIBRATION
    a, b, c = quantized(cal.a, cal.b, cal.c)
    for raw in range(0, 1024):
        got = fw.ir_distance_q4(raw, a, b, c)
        assert got == ir_distance_q4(raw, a, b, c), f"raw {raw}: firmware {got}, Python differs"
        assert close_to_model(got, raw, a, b, c), f"raw {raw}: {got / Q4} mm"


@settings(max_examples=examples(300), deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(raw=st.integers(0, 65535), a=st.integers(0, 10_000_000 * Q4), b=st.integers(41, 5 * Q12),
       c=st.integers(-500 * Q4, 500 * Q4))
def test_any_calibration_equals_python(fw, raw, a, b, c):
    """Any reading a HIL frame can carry (uint16), any calibration the parameters allow."""
    got = fw.ir_distance_q4(raw, a, b, c)
    assert got == ir_distance_q4(raw, a, b, c), f"raw {raw} a {a} b {b} c {c}"
    assert close_to_model(got, raw, a, b, c), f"raw {raw} a {a} b {b} c {c}: {got / Q4} mm"


def test_generated_tables_are_current():
    spec = importlib.util.spec_from_file_location("gen_ir_tables", ARDUINO / "tools" / "gen_ir_tables.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert (ARDUINO / "micromouse" / "ir_tables.h").read_text() == module.render(), \
        "arduino/micromouse/ir_tables.h is stale: run python arduino/tools/gen_ir_tables.py"
