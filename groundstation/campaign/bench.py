"""`gs bench campaign`: campaign throughput in runs per minute, the same cells run by 1 and 2
local worker processes and by a local Dask cluster of two workers (started here: a `dask
scheduler` and two `dask worker` processes on 127.0.0.1), with the ratio of each to one local
worker. Each executor runs the whole set of cells into its own empty results folder; the time
is from the first submission to the last row, with the workers already started (the local
worker processes are started and have imported the emulator first; the Dask cluster is up, as
an existing cluster would be). Every worker, local or Dask, is its own session (setsid): with
the kernel's autogroup scheduling a busy machine shares the CPU between sessions, so workers
in one session would share one session's share. The rows must agree across executors, or the
bench fails."""
from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

DEFAULT_MAZE = "corpus-01"
DEFAULT_RUNS = 16


def register_bench(targets) -> None:
    parser = targets.add_parser("campaign", help="campaign throughput (runs/min): 1 and 2 local "
                                                 "workers, a local 2-worker Dask cluster")
    parser.add_argument("--maze", default=DEFAULT_MAZE,
                        help=f"the maze of every run (default {DEFAULT_MAZE})")
    parser.add_argument("--runs", type=int, default=DEFAULT_RUNS,
                        help=f"runs (noise seeds) per executor (default {DEFAULT_RUNS})")
    parser.add_argument("--board", default="emulator", choices=("emulator", "cells"))
    parser.add_argument("--json", action="store_true", help="print one JSON line")
    parser.set_defaults(func=run_bench)


def _spec(folder: Path, maze: str, runs: int, board: str):
    from groundstation.campaign.spec import load_campaign

    path = folder / "bench.toml"
    path.write_text(f'board = "{board}"\nmazes = ["{maze}"]\nseeds = {{from = 0, count = '
                    f'{runs}}}\n')
    return load_campaign(path)


def _measure(spec, executor, output: Path) -> tuple[float, list[dict]]:
    from groundstation.campaign.matrix import build_tasks
    from groundstation.campaign.runner import run_campaign

    tasks = build_tasks(spec)
    started = time.perf_counter()
    done = run_campaign(spec, executor, output, progress=False, tasks=tasks)
    return time.perf_counter() - started, done.rows


def measure(maze: str, runs: int, board: str) -> dict:
    from groundstation.campaign.executors import DaskExecutor, LocalExecutor
    from groundstation.campaign.local_cluster import LocalDaskCluster
    from groundstation.campaign.results import EXECUTOR_COLUMNS

    with tempfile.TemporaryDirectory(prefix="gs-bench-campaign-") as folder:
        folder = Path(folder)
        spec = _spec(folder, maze, runs, board)
        results = {}
        rows_of = {}
        for label, jobs in (("local_1", 1), ("local_2", 2)):
            executor = LocalExecutor(jobs, own_sessions=True)   # like the Dask workers
            executor.start_workers()
            try:
                results[label], rows_of[label] = _measure(spec, executor, folder / label)
            finally:
                executor.close()
        with LocalDaskCluster(2, log_dir=folder) as cluster:
            executor = DaskExecutor(cluster.address)
            try:
                results["dask_2"], rows_of["dask_2"] = _measure(spec, executor, folder / "dask")
            finally:
                executor.close()

    def comparable(rows):
        return sorted(({k: v for k, v in r.items() if k not in EXECUTOR_COLUMNS} for r in rows),
                      key=lambda r: r["cell_id"])
    reference = comparable(rows_of["local_1"])
    agree = all(comparable(rows) == reference for rows in rows_of.values())
    base = runs / results["local_1"] * 60
    out = {"maze": maze, "board": board, "runs": runs, "rows_agree": agree,
           "sim_s_per_run": round(sum(r["sim_s"] or 0 for r in rows_of["local_1"]) / runs, 1)}
    for label, seconds in results.items():
        per_min = runs / seconds * 60
        out[label] = {"wall_s": round(seconds, 2), "runs_per_min": round(per_min, 1),
                      "ratio_to_local_1": round(per_min / base, 2)}
    return out


def run_bench(args) -> int:
    from groundstation.cli import UserError

    if args.runs < 2:
        raise UserError("--runs: at least 2")
    result = measure(args.maze, args.runs, args.board)
    if args.json:
        print(json.dumps(result))
    else:
        print(f"{result['runs']} runs of {result['maze']} ({result['board']} board, "
              f"{result['sim_s_per_run']} simulated s each):")
        for label, name in (("local_1", "1 local worker"), ("local_2", "2 local workers"),
                            ("dask_2", "Dask, 2 workers")):
            r = result[label]
            print(f"  {name:<16} {r['wall_s']:>7.2f} s  {r['runs_per_min']:>7.1f} runs/min  "
                  f"x{r['ratio_to_local_1']:.2f}")
        print(f"  rows identical across the three: {'yes' if result['rows_agree'] else 'NO'}")
    return 0 if result["rows_agree"] else 1
