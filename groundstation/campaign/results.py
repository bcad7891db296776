"""The results file: one CSV row per run, appended as each run ends.

CSV (Python's csv module) rather than Parquet: a campaign that is killed must keep every row it
finished, so rows are appended one by one and flushed to disk (a Parquet file is written whole,
at the end, or as one file per row group); a torn last line (killed mid-write) is detected and
dropped on the next start. Any tool reads it (pandas, a spreadsheet, `column -s, -t`).
`cell_id` identifies the cell (matrix.cell_id); `worker` and `wall_s` say what ran it and how
long it took: they are the only columns that depend on the executor.
"""
from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

RESULTS_FILE = "results.csv"
COLUMNS = (
    "cell_id", "maze", "seed", "setting", "mode", "algorithm", "board", "params",
    "success", "failures", "reached_goal", "returned", "proven", "speed_run_reached_goal",
    "timed_out", "time_search_s", "time_explore_s", "time_return_s", "exploration_s",
    "time_speed_run_s", "contest_s", "cells_search", "cells_explore", "cells_return",
    "cells_speed_run", "shortest_cells", "turns", "collisions", "sim_s",
    "tick_cycles_max", "tick_budget_cycles", "tick_budget_used", "flood_cycles", "ticks_overrun",
    "stack_free_bytes", "traceback_tail", "worker", "wall_s")
EXECUTOR_COLUMNS = ("worker", "wall_s")
BOOL_COLUMNS = ("success", "reached_goal", "returned", "proven", "speed_run_reached_goal",
                "timed_out")
INT_COLUMNS = ("seed", "cells_search", "cells_explore", "cells_return", "cells_speed_run",
               "shortest_cells", "turns", "collisions", "tick_cycles_max", "tick_budget_cycles",
               "flood_cycles", "ticks_overrun", "stack_free_bytes")
FLOAT_COLUMNS = ("time_search_s", "time_explore_s", "time_return_s", "exploration_s",
                 "time_speed_run_s", "contest_s", "sim_s", "tick_budget_used", "wall_s")


class ResultsFileError(Exception):
    """A results file that is not one this campaign wrote."""


def empty_row(task: dict) -> dict:
    row = {column: None for column in COLUMNS}
    for key in ("cell_id", "maze", "seed", "setting", "mode", "algorithm", "board"):
        row[key] = task[key]
    row["params"] = json.dumps(task["params"], sort_keys=True)
    row.update(success=False, failures="", reached_goal=False, returned=False, proven=False,
               speed_run_reached_goal=False, timed_out=False, collisions=0, traceback_tail="")
    return row


def _text(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _value(column: str, text: str):
    if column in BOOL_COLUMNS:
        return text == "true"
    if text == "":
        return "" if column in ("failures", "traceback_tail") else None
    if column in INT_COLUMNS:
        return int(text)
    if column in FLOAT_COLUMNS:
        return float(text)
    return text


def row_line(row: dict) -> str:
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerow([_text(row.get(c)) for c in COLUMNS])
    return buffer.getvalue()


def read_rows(path: Path) -> list[dict]:
    """The rows of a results file, typed; a torn last line (a killed writer) is left out."""
    if not path.exists():
        return []
    text = path.read_text()
    if not text:
        return []
    complete = text if text.endswith("\n") else text[:text.rfind("\n") + 1]
    reader = csv.reader(io.StringIO(complete))
    header = next(reader, None)
    if header is None:
        return []
    if tuple(header) != COLUMNS:
        raise ResultsFileError(f"{path}: its columns are not this version's (first line "
                               f"{','.join(header)[:80]}...); move it away or choose another "
                               "--out")
    rows = []
    for number, fields in enumerate(reader, start=2):
        if len(fields) != len(COLUMNS):
            raise ResultsFileError(f"{path}:{number}: {len(fields)} fields, expected "
                                   f"{len(COLUMNS)}")
        rows.append({c: _value(c, f) for c, f in zip(COLUMNS, fields)})
    return rows


class ResultsWriter:
    """Appends rows to the results file, each flushed to disk before the next."""

    def __init__(self, path: Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        if path.exists():
            text = path.read_bytes()
            if text and not text.endswith(b"\n"):       # a torn line from a killed run
                with open(path, "r+b") as handle:
                    handle.truncate(text.rfind(b"\n") + 1)
        fresh = not path.exists() or path.stat().st_size == 0
        self.handle = open(path, "a", newline="")
        if fresh:
            self._write(",".join(COLUMNS) + "\n")

    def _write(self, text: str) -> None:
        self.handle.write(text)
        self.handle.flush()
        os.fsync(self.handle.fileno())

    def append(self, row: dict) -> None:
        self._write(row_line(row))

    def close(self) -> None:
        self.handle.close()

    def __enter__(self) -> "ResultsWriter":
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()
