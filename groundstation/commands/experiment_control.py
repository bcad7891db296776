"""`gs experiment control`: the paper's control claims measured in the emulator (docs/EXPERIMENTS.md).

    gs experiment control [--maze NAME|FILE] [--runs N] [--seed S] [--plot DIR] [--json]
                          [--set NAME=VALUE ...] [--mismatch PCT] [--baseline full|cruise]
                          [--no-solve]

Runs one-cell moves, multi-cell moves and 90-degree turns with full physics, with the paper's
trapezoidal profile and with a step baseline (`--baseline full`, the default: the PWM steps from
0 to 255 at once; `cruise`: to the profile's own cruise PWM); measures position and heading errors against the
true pose, the PD step response, wheel slip and energy per cell, and the time to solve
paper-4x4 for the paper's five targets; prints them beside the paper's claims. The logic is in
emulator/experiments/control.py; `--plot` writes figures (groundstation/report/).
"""
from __future__ import annotations

import json
from pathlib import Path

from groundstation.cli import UserError
from groundstation.commands.connect import load_true_maze


def register_control(experiments) -> None:
    """Add `control` to the `gs experiment` sub-commands."""
    parser = experiments.add_parser(
        "control", help="the abstract's control claims: accuracy, PD response, slip, energy",
        description=__doc__.splitlines()[0])
    parser.add_argument("--maze", default="paper-4x4", metavar="NAME|FILE",
                        help="maze of the move suite (default paper-4x4; the solve is always "
                             "paper-4x4)")
    parser.add_argument("--runs", type=int, default=3, metavar="N",
                        help="repetitions, each on a fresh robot seeded S+i (default 3)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="first seed (default 0)")
    parser.add_argument("--plot", default=None, metavar="DIR", help="write PNG figures to DIR")
    parser.add_argument("--json", action="store_true", help="print the report as one JSON object")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        dest="overrides", help="override a board parameter (repeatable), e.g. "
                                               "--set kp_straight=2.0")
    parser.add_argument("--mismatch", type=float, default=0.0, metavar="PCT",
                        help="make the left motor PCT %% weaker than the right in the move suite "
                             "(default 0: the emulator's default robot)")
    parser.add_argument("--baseline", choices=("full", "cruise"), default="full",
                        help="the step the profile is compared with: straight to full PWM 255 "
                             "(default) or to the profile's own cruise PWM (profile_max_pwm, "
                             "turn_max_pwm)")
    parser.add_argument("--no-solve", action="store_true",
                        help="skip the paper-4x4 solve (the move suite only)")
    parser.set_defaults(func=run_control)


def run_control(args) -> int:
    from emulator.experiments.control import format_report, run_control_experiment
    from emulator.experiments.param_overrides import parse_overrides

    if args.runs < 1:
        raise UserError(f"--runs {args.runs}: at least 1")
    if not 0.0 <= args.mismatch < 100.0:
        raise UserError(f"--mismatch {args.mismatch:g}: a percentage in 0..100 (exclusive)")
    try:
        overrides = parse_overrides(args.overrides)
    except ValueError as error:
        raise UserError(str(error)) from None
    maze = load_true_maze(args.maze)
    if args.plot is not None:
        from groundstation.report.figures import PlotUnavailable, load_pyplot
        try:
            load_pyplot()
        except PlotUnavailable as error:
            raise UserError(str(error)) from None
    try:
        report = run_control_experiment(maze, overrides, runs=args.runs, seed=args.seed,
                                        record=args.plot is not None, solve=not args.no_solve,
                                        mismatch_pct=args.mismatch, baseline=args.baseline)
    except ValueError as error:
        raise UserError(f"maze {args.maze}: {error}") from None
    written = []
    if args.plot is not None:
        from groundstation.report.from_experiment import write_experiment_figures
        try:
            written = write_experiment_figures(report, maze, Path(args.plot))
        except OSError as error:
            raise UserError(f"cannot write figures to {args.plot}: "
                            f"{error.strerror or error}") from None
    report.pop("traces", None)
    if args.json:
        report["figures"] = [str(path) for path in written]
        print(json.dumps(report))
    else:
        print(format_report(report), end="")
        if written:
            print(f"\nwrote {len(written)} figures to {args.plot}")
    return 0

