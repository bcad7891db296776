"""`gs experiment ...`: the paper's experiments re-run in the emulator with full physics.

`gs experiment paper [--seed N] [--json]`: Tables 2 and 3 of the paper on paper-4x4 (flood fill
and DFS from (0,0) to five targets and back), our simulated times beside the paper's.
`gs experiment control ...`: the abstract's control claims (groundstation/commands/experiment_control.py).
Each experiment is a sub-command registered here.
"""
from __future__ import annotations

import json


def register(subparsers) -> None:
    parser = subparsers.add_parser("experiment", help="the paper's experiments in the emulator",
                                   description=__doc__.splitlines()[0])
    experiments = parser.add_subparsers(dest="experiment", metavar="EXPERIMENT", required=True)
    paper = experiments.add_parser(
        "paper", help="Tables 2 and 3: flood fill and DFS to five targets on paper-4x4")
    paper.add_argument("--seed", type=int, default=0, help="random seed of the physics")
    paper.add_argument("--json", action="store_true", help="one JSON object per run per line")
    paper.set_defaults(func=run_paper)
    from groundstation.commands.experiment_control import register_control
    register_control(experiments)


def run_paper(args) -> int:
    from emulator.device.paper_experiment import format_tables, run_paper_experiment

    rows = run_paper_experiment(seed=args.seed)
    if args.json:
        for row in rows:
            print(json.dumps(row))
    else:
        print(format_tables(rows), end="")
    return 0 if all(row["success"] for row in rows) else 1
