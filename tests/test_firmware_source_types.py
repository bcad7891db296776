"""The firmware's sources use fixed-width types only (arduino/tools/check_fixed_width.py): no
plain int, unsigned, long, short, float or double outside comments and strings, so the native
build computes what the AVR computes and nothing is floating point."""
from __future__ import annotations

import importlib.util
from pathlib import Path

TOOL = Path(__file__).resolve().parent.parent / "arduino" / "tools" / "check_fixed_width.py"


def _tool():
    spec = importlib.util.spec_from_file_location("check_fixed_width", TOOL)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_firmware_uses_fixed_width_types_only():
    uses = _tool().plain_type_uses()
    assert not uses, "plain types in the firmware (use int16_t, uint32_t, ...):\n" + "\n".join(uses)


def test_the_check_names_file_and_line_and_skips_comments_and_strings(tmp_path):
    (tmp_path / "micromouse").mkdir()
    (tmp_path / "micromouse" / "a.cpp").write_text(
        "/* an int in a comment */\n#include <stdint.h>\nint main() {\n"
        "  const char *s = \"long text\"; // float here too\n  unsigned n = 3;\n"
        "  uint16_t ok = 1; double d = 0;\n}\n")
    uses = _tool().plain_type_uses(tmp_path / "micromouse")
    where = f"{tmp_path.name}/micromouse/a.cpp"
    assert uses == [f"{where}:5: `unsigned` in: unsigned n = 3;",
                    f"{where}:6: `double` in: uint16_t ok = 1; double d = 0;"]
