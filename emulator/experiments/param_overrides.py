"""`NAME=VALUE` board-parameter overrides from a command line, checked against the schema.

`parse_overrides(["kp_straight=2.0", ...])` returns {name: value} or raises ValueError with a
one-line message naming the bad item: unknown name (with the nearest known names), a value that
is not a number, or one outside the parameter's range (ParamStore decides, as the board would).
"""
from __future__ import annotations

import difflib

from emulator.params import ParamStore
from protocol.schema import PARAM_BY_NAME


def parse_overrides(items) -> dict[str, float]:
    overrides: dict[str, float] = {}
    store = ParamStore()
    for item in items or ():
        name, sep, text = item.partition("=")
        name, text = name.strip(), text.strip()
        if not sep or not name or not text:
            raise ValueError(f"--set {item!r}: expected NAME=VALUE, e.g. --set kp_straight=2.0")
        if name not in PARAM_BY_NAME:
            near = difflib.get_close_matches(name, PARAM_BY_NAME, n=3)
            hint = f"; did you mean {', '.join(near)}?" if near else "; protocol/SPEC.md lists them"
            raise ValueError(f"--set {item!r}: no board parameter named {name!r}{hint}")
        try:
            value = float(text)
        except ValueError:
            raise ValueError(f"--set {item!r}: {text!r} is not a number") from None
        result, _ = store.set(store.index_of(name), value)
        if result != "OK":
            param = PARAM_BY_NAME[name]
            unit = f" {param.unit}" if param.unit else ""
            raise ValueError(f"--set {item!r}: {result.replace('_', ' ').lower()}: {name} takes "
                             f"{param.min:g}..{param.max:g}{unit}")
        overrides[name] = store[name]
    return overrides
