"""The campaign file (TOML): what to run, checked key by key.

Every error names the file, the key and the value (CampaignError). The format is in
docs/CAMPAIGNS.md; in short:

    name = "regression"            # optional; default: the file's stem
    board = "emulator"             # emulator | cells | firmware-protocol | firmware-pins
    firmware = "arduino/build/micromouse.elf"   # the ELF, for the firmware boards
    mazes = ["paper-4x4", "corpus-0[1-3]", "mazefiles:classic/japan*", "mazes/*.txt"]
    seeds = [0, 1, 2]              # or {from = 0, count = 10}
    modes = ["paper"]              # the motion mode; "contest" does not exist yet (issue 18)
    algorithms = ["floodfill"]     # floodfill | dfs
    output = "results/regression"  # relative to the campaign file

    [timeouts]
    sim_s = 1800                   # simulated seconds per contest
    wall_s = 900                   # wall-clock seconds per contest

    [settings.default]             # a parameter set (empty: the defaults)
    [settings.fast]
    profile_max_pwm = 160
    [settings.kp]                  # lists and ranges expand into one set per combination
    kp_straight = {from = 0.25, to = 1.0, steps = 4}
    kd_straight = [0.02, 0.05]
"""
from __future__ import annotations

import fnmatch
import glob
import itertools
import math
import os
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from protocol.schema import PARAM_BY_NAME

BOARDS = ("emulator", "cells", "firmware-protocol", "firmware-pins")
FIRMWARE_BOARDS = ("firmware-protocol", "firmware-pins")
MODES = ("paper",)
FUTURE_MODES = {"contest": "issue 18 (contest-grade motion) has not built it yet"}
ALGORITHMS = ("floodfill", "dfs")
# set from the maze of each run, or fixed by what a campaign cell is (a whole contest)
RESERVED_PARAMS = ("maze_width", "maze_height", "goal_x", "goal_y", "goal_width", "goal_height",
                   "explore_until_proven")
TOP_KEYS = ("name", "board", "firmware", "step_ms", "mazes", "seeds", "modes", "algorithms",
            "output", "timeouts", "settings")
TIMEOUT_KEYS = {"sim_s": 1800.0, "wall_s": 900.0}
RANGE_KEYS = ("from", "to", "steps")
GLOB_CHARS = "*?["
MAX_CELLS = 1_000_000


class CampaignError(Exception):
    """A campaign file the user can fix: the message names the file, the key and the value."""


@dataclass(frozen=True)
class MazeRef:
    label: str          # as the rows name it: the built-in/corpus/mazefiles name or the path
    source: str         # what load_maze takes


@dataclass
class CampaignSpec:
    path: Path
    name: str
    board: str
    firmware: str | None
    step_ms: int
    mazes: list[MazeRef]
    seeds: list[int]
    modes: list[str]
    algorithms: list[str]
    settings: dict[str, dict[str, float]]       # name -> {param: value}
    timeouts: dict[str, float]
    output: Path
    raw: dict = field(default_factory=dict, repr=False)


def _error(path: Path, key: str, value, why: str) -> CampaignError:
    return CampaignError(f"{path}: key {key} = {value!r}: {why}")


def load_campaign(path: str | Path) -> CampaignSpec:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as error:
        raise CampaignError(f"{path}: cannot read the campaign file ({error.strerror})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise CampaignError(f"{path}: not valid TOML: {error}") from None
    return parse_campaign(data, path)


def parse_campaign(data: dict, path: Path) -> CampaignSpec:
    for key in data:
        if key not in TOP_KEYS:
            raise _error(path, key, data[key], f"unknown key (known: {', '.join(TOP_KEYS)})")
    base = path.parent
    name = _string(data, "name", path, path.stem)
    board = _choice(data, "board", path, BOARDS, "emulator")
    firmware = data.get("firmware")
    if firmware is not None and not isinstance(firmware, str):
        raise _error(path, "firmware", firmware, "must be the path of the firmware ELF")
    if firmware is not None and board not in FIRMWARE_BOARDS:
        raise _error(path, "firmware", firmware, f"only for the boards {', '.join(FIRMWARE_BOARDS)}"
                                                 f" (board is {board})")
    if firmware is not None:
        firmware = str((base / firmware).resolve()) if not Path(firmware).is_absolute() \
            else firmware
    step_ms = data.get("step_ms", 1)
    if not isinstance(step_ms, int) or isinstance(step_ms, bool) or step_ms < 1:
        raise _error(path, "step_ms", step_ms, "must be a whole number of milliseconds >= 1")
    modes = _list_of_choices(data, "modes", path, MODES, ["paper"])
    algorithms = _list_of_choices(data, "algorithms", path, ALGORITHMS, ["floodfill"])
    spec = CampaignSpec(
        path=path, name=name, board=board, firmware=firmware, step_ms=step_ms,
        mazes=_mazes(data, path, base), seeds=_seeds(data, path), modes=modes,
        algorithms=algorithms, settings=_settings(data, path), timeouts=_timeouts(data, path),
        output=Path(os.path.normpath(base / _string(data, "output", path,
                                                   f"{path.stem}.results"))), raw=data)
    cells = len(spec.mazes) * len(spec.seeds) * len(spec.settings) * len(modes) * len(algorithms)
    if cells > MAX_CELLS:
        raise CampaignError(f"{path}: {cells} cells; at most {MAX_CELLS} in one campaign")
    return spec


def _string(data, key, path, default):
    value = data.get(key, default)
    if not isinstance(value, str) or not value:
        raise _error(path, key, value, "must be a non-empty string")
    return value


def _choice(data, key, path, choices, default):
    value = data.get(key, default)
    if value not in choices:
        raise _error(path, key, value, f"choose one of {', '.join(choices)}")
    return value


def _list_of_choices(data, key, path, choices, default):
    values = data.get(key, default)
    if isinstance(values, str):
        values = [values]
    if not isinstance(values, list) or not values:
        raise _error(path, key, values, "must be a non-empty list")
    for value in values:
        if value in FUTURE_MODES and key == "modes":
            raise _error(path, key, value, f"the {value} mode does not exist yet: "
                                           f"{FUTURE_MODES[value]}; use {', '.join(choices)}")
        if value not in choices:
            raise _error(path, key, value, f"choose from {', '.join(choices)}")
    if len(set(values)) != len(values):
        raise _error(path, key, values, "lists a value twice")
    return list(values)


def _seeds(data, path) -> list[int]:
    value = data.get("seeds", [0])
    if isinstance(value, dict):
        unknown = set(value) - {"from", "count"}
        if unknown or "count" not in value:
            raise _error(path, "seeds", value, "a table needs count (and optionally from), "
                                               "e.g. {from = 0, count = 10}")
        start, count = value.get("from", 0), value["count"]
        if not all(isinstance(v, int) and not isinstance(v, bool) for v in (start, count)) \
                or count < 1 or start < 0:
            raise _error(path, "seeds", value, "from >= 0 and count >= 1, whole numbers")
        return list(range(start, start + count))
    if not isinstance(value, list) or not value:
        raise _error(path, "seeds", value, "must be a list of seeds or {from = N, count = M}")
    for seed in value:
        if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed < 2**32:
            raise _error(path, "seeds", seed, "a seed is a whole number 0..2^32-1")
    if len(set(value)) != len(value):
        raise _error(path, "seeds", value, "lists a seed twice")
    return list(value)


def _timeouts(data, path) -> dict[str, float]:
    table = data.get("timeouts", {})
    if not isinstance(table, dict):
        raise _error(path, "timeouts", table, "must be a table ([timeouts])")
    timeouts = dict(TIMEOUT_KEYS)
    for key, value in table.items():
        if key not in TIMEOUT_KEYS:
            raise _error(path, f"timeouts.{key}", value,
                         f"unknown key (known: {', '.join(TIMEOUT_KEYS)})")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise _error(path, f"timeouts.{key}", value, "must be a number of seconds > 0")
        timeouts[key] = float(value)
    return timeouts


def _mazes(data, path, base: Path) -> list[MazeRef]:
    from emulator.maze import mazefiles
    from emulator.maze.corpus import corpus_names
    from emulator.maze.library import named_mazes

    entries = data.get("mazes")
    if entries is None:
        raise CampaignError(f"{path}: key mazes is missing (e.g. mazes = [\"paper-4x4\"])")
    if isinstance(entries, str):
        entries = [entries]
    if not isinstance(entries, list) or not entries:
        raise _error(path, "mazes", entries, "must be a non-empty list of maze names or files")
    refs: list[MazeRef] = []
    for entry in entries:
        if not isinstance(entry, str) or not entry:
            raise _error(path, "mazes", entry, "a maze is a name, a file or a glob (a string)")
        if entry == "corpus":
            found = [MazeRef(name, name) for name in corpus_names()]
        elif mazefiles.is_mazefiles_name(entry):
            found = _mazefiles_refs(entry, path)
        elif any(char in entry for char in GLOB_CHARS):
            found = [MazeRef(name, name) for name in named_mazes() if fnmatch.fnmatch(name, entry)]
            for file in sorted(glob.glob(str(base / entry))):
                found.append(MazeRef(_relative_label(Path(file), base), str(Path(file))))
            if not found:
                raise _error(path, "mazes", entry, "matches no built-in or corpus maze and no "
                                                   f"file under {base}")
        elif entry in named_mazes():
            found = [MazeRef(entry, entry)]
        elif (base / entry).is_file():
            found = [MazeRef(entry, str(base / entry))]
        else:
            raise _error(path, "mazes", entry, f"no built-in or corpus maze of that name and no "
                                               f"file {base / entry}")
        refs.extend(found)
    labels = [ref.label for ref in refs]
    doubles = sorted({label for label in labels if labels.count(label) > 1})
    if doubles:
        raise _error(path, "mazes", entries, f"names these mazes more than once: "
                                             f"{', '.join(doubles)}")
    return refs


def _relative_label(file: Path, base: Path) -> str:
    try:
        return str(file.relative_to(base))
    except ValueError:
        return str(file)


def _mazefiles_refs(entry: str, path: Path) -> list[MazeRef]:
    from emulator.maze import MazeError, mazefiles

    if any(char in entry for char in GLOB_CHARS):
        names = mazefiles.expand(entry)
        if not names:
            folders = " or ".join(str(folder) for folder in mazefiles.search_dirs())
            raise _error(path, "mazes", entry, f"matches no maze in {folders} (run `gs maze "
                                               "fetch` to download the collection)")
        return [MazeRef(name, name) for name in names]
    try:
        mazefiles.resolve(entry)
    except MazeError as error:
        raise _error(path, "mazes", entry, str(error)) from None
    return [MazeRef(entry, entry)]


def _settings(data, path) -> dict[str, dict[str, float]]:
    table = data.get("settings", {"default": {}})
    if not isinstance(table, dict) or not table:
        raise _error(path, "settings", table, "must be tables of parameter sets ([settings.NAME])")
    sets: dict[str, dict[str, float]] = {}
    for set_name, params in table.items():
        key = f"settings.{set_name}"
        if not isinstance(params, dict):
            raise _error(path, key, params, "must be a table of parameter = value")
        choices = [[(param, v) for v in _param_values(path, f"{key}.{param}", param, value)]
                   for param, value in params.items()]
        varied = {c[0][0] for c in choices if len(c) > 1}
        for combination in itertools.product(*choices):
            label = set_name
            if varied:
                label += "[" + ",".join(f"{p}={v:g}" for p, v in combination if p in varied) + "]"
            if label in sets:
                raise _error(path, key, params, f"gives the set name {label} twice")
            sets[label] = dict(combination)
    return sets


def _param_values(path, key, param, value) -> list[float]:
    if param not in PARAM_BY_NAME:
        import difflib
        near = difflib.get_close_matches(param, list(PARAM_BY_NAME), n=3)
        hint = f"; did you mean {', '.join(near)}?" if near else ""
        raise _error(path, key, value, f"{param} is no parameter of the schema{hint}")
    if param in RESERVED_PARAMS:
        raise _error(path, key, value, f"{param} is set by the campaign itself (from the maze, "
                                       "and every cell is a whole contest)")
    if isinstance(value, dict):
        values = _range(path, key, value)
    elif isinstance(value, list):
        if not value:
            raise _error(path, key, value, "an empty list")
        values = value
    else:
        values = [value]
    spec = PARAM_BY_NAME[param]
    checked = []
    for item in values:
        if isinstance(item, bool) or not isinstance(item, (int, float)) or not math.isfinite(item):
            raise _error(path, key, item, "must be a number")
        if not spec.min <= item <= spec.max:
            raise _error(path, key, item, f"outside {param}'s range {spec.min:g}..{spec.max:g}"
                                          f"{' ' + spec.unit if spec.unit else ''}")
        if spec.type != "F32" and float(item) != int(item):
            raise _error(path, key, item, f"{param} is a whole number ({spec.type})")
        checked.append(float(item))
    if len(set(checked)) != len(checked):
        raise _error(path, key, value, "gives a value twice")
    return checked


def _range(path, key, value) -> list[float]:
    unknown = set(value) - set(RANGE_KEYS)
    if unknown or not set(RANGE_KEYS) <= set(value):
        raise _error(path, key, value, "a range is {from = A, to = B, steps = N}")
    start, stop, steps = value["from"], value["to"], value["steps"]
    if not isinstance(steps, int) or isinstance(steps, bool) or steps < 1:
        raise _error(path, f"{key}.steps", steps, "must be a whole number >= 1")
    for part, number in (("from", start), ("to", stop)):
        if isinstance(number, bool) or not isinstance(number, (int, float)):
            raise _error(path, f"{key}.{part}", number, "must be a number")
    if steps == 1:
        return [float(start)]
    return [round(start + (stop - start) * i / (steps - 1), 9) for i in range(steps)]
