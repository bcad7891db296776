"""Parameter files: a JSON object of parameter name -> value, as `gs params PORT dump FILE`
writes and `gs params PORT load FILE` (and `gs tune`'s result) reads. Names and values are
checked against the schema before anything is sent; errors name the file, the key and the value.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from protocol.schema import PARAM_BY_NAME, PARAMS


class ParamsFileError(Exception):
    """A parameter file that cannot be used as it is."""


def read_params_file(path: str | Path) -> dict[str, float]:
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except OSError as error:
        raise ParamsFileError(f"{path}: cannot read it ({error.strerror})") from None
    except ValueError as error:
        raise ParamsFileError(f"{path}: not JSON ({error})") from None
    if not isinstance(data, dict) or not data:
        raise ParamsFileError(f"{path}: expected a JSON object of parameter name -> value")
    values = {}
    for name, value in data.items():
        spec = PARAM_BY_NAME.get(name)
        if spec is None:
            raise ParamsFileError(f"{path}: key {name!r}: no such parameter in the schema")
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value):
            raise ParamsFileError(f"{path}: key {name} = {value!r}: not a number")
        if not spec.min <= value <= spec.max:
            raise ParamsFileError(f"{path}: key {name} = {value!r}: outside {spec.min:g}.."
                                  f"{spec.max:g} {spec.unit}".rstrip())
        values[name] = float(value)
    return values


def write_params_file(path: str | Path, values: dict[str, float]) -> Path:
    """Written in schema order, whole numbers as integers."""
    path = Path(path)
    order = {p.name: i for i, p in enumerate(PARAMS)}
    ordered = {name: (int(v) if PARAM_BY_NAME[name].type != "F32" else v)
               for name, v in sorted(values.items(), key=lambda item: order[item[0]])}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(ordered, indent=1) + "\n")
    return path
