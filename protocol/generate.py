"""`python -m protocol.generate`: regenerate every file derived from protocol/schema.py.

Writes protocol/golden_vectors.json (protocol.golden), the generated tables of protocol/SPEC.md
(protocol.spec) and, when protocol/gen_c_header.py is there, the sketch's C header. With
`--check` it writes nothing and exits 1 naming each stale file.
"""
from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys

from protocol import golden, spec


class _MainOnly:
    """A generator module with only main(argv) (`--check` exits 1 when stale)."""

    def __init__(self, module) -> None:
        self.module = module

    def write(self) -> str:
        return f"{self.module.__name__}.main() -> {self.module.main([])}"

    def is_stale(self) -> bool:
        return self.module.main(["--check"]) != 0


def generators() -> list:
    """(name, generator) of every generator; each has write() and is_stale()."""
    found = [("golden vectors", golden), ("SPEC.md tables", spec)]
    if importlib.util.find_spec("protocol.gen_c_header") is not None:
        header = importlib.import_module("protocol.gen_c_header")
        if hasattr(header, "write") and hasattr(header, "is_stale"):
            found.append(("C header", header))
        elif hasattr(header, "main"):
            found.append(("C header", _MainOnly(header)))
    return found


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m protocol.generate",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 when a generated file is stale")
    args = parser.parse_args(argv)
    stale = []
    for name, module in generators():
        if args.check:
            if module.is_stale():
                stale.append(name)
        else:
            print(f"{name}: {module.write()}")
    if stale:
        print(f"stale: {', '.join(stale)}: run `python -m protocol.generate`", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
