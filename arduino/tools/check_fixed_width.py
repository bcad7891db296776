"""Find plain C integer and floating-point types in the firmware's sources: the firmware computes
with fixed-width types only (int8_t .. int32_t, uint8_t .. uint64_t), so the native x86 build
computes what the AVR computes (where `int` is 16 bits), and it has no floating point at all.

`python arduino/tools/check_fixed_width.py` lists each use as file:line: the type, and the line;
exit status 1 when there is one. Comments, strings and character literals are not looked at.
Allowed: the C entry point `int main()` (the language requires its type). A test runs the
check (tests/test_firmware_source_types.py)."""
from __future__ import annotations

import re
import sys
from pathlib import Path

SKETCH = Path(__file__).resolve().parent.parent / "micromouse"
PLAIN_TYPES = re.compile(r"\b(int|unsigned|signed|long|short|float|double|char16_t|wchar_t)\b")
ALLOWED_LINES = (re.compile(r"^\s*int\s+main\s*\(\s*(void)?\s*\)"),)


def code_only(text: str) -> str:
    """`text` with comments, strings and character literals blanked (line breaks kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        if text.startswith("//", i):
            end = text.find("\n", i)
            i = n if end < 0 else end
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append("\n" * text.count("\n", i, end))
            i = end
        elif text[i] in "\"'":
            quote, j = text[i], i + 1
            while j < n and text[j] != quote and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" ")
            i = j + 1
        else:
            out.append(text[i])
            i += 1
    return "".join(out)


def plain_type_uses(sketch: Path = SKETCH) -> list[str]:
    """Every use of a plain type in the sketch's .cpp, .h and .ino files, as
    "file:line: `type` in: code"."""
    found = []
    for path in sorted([*sketch.glob("*.cpp"), *sketch.glob("*.h"), *sketch.glob("*.ino")]):
        for number, line in enumerate(code_only(path.read_text()).split("\n"), start=1):
            match = PLAIN_TYPES.search(line)
            if match and not any(allowed.match(line) for allowed in ALLOWED_LINES):
                found.append(f"{path.relative_to(sketch.parent.parent)}:{number}: "
                             f"`{match.group(1)}` in: {line.strip()}")
    return found


def main() -> int:
    uses = plain_type_uses()
    for use in uses:
        print(use)
    if uses:
        print(f"{len(uses)} plain type(s): use a fixed-width type (int16_t, uint32_t, ...)",
              file=sys.stderr)
    return 1 if uses else 0


if __name__ == "__main__":
    raise SystemExit(main())
