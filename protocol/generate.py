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


def generators() -> list:
    """(name, module) of every generator; each module has write() and is_stale()."""
    found = [("golden vectors", golden), ("SPEC.md tables", spec)]
    if importlib.util.find_spec("protocol.gen_c_header") is not None:
        header = importlib.import_module("protocol.gen_c_header")
        if hasattr(header, "write"):
            found.append(("C header", header))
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
