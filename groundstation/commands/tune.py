"""`gs tune FILE [--jobs N | --scheduler tcp://HOST:PORT] [--out DIR]`: tune parameters.

Optuna proposes settings inside the search space of FILE (names and ranges checked against the
schema); each trial is a campaign over the training mazes and seeds on the chosen executor; the
objective is the mean whole-contest time, subject to every run succeeding. The best feasible
setting then runs beside the defaults on the validation mazes. DIR gets tuned-params.json (for
`gs params PORT load FILE`), the tuning history plots, every run's row and the validation
report. docs/CAMPAIGNS.md describes the file.
"""
from __future__ import annotations

from groundstation.cli import UserError


def register(subparsers) -> None:
    from groundstation.commands.campaign import add_run_arguments

    parser = subparsers.add_parser("tune", help="search parameter settings with Optuna, each "
                                                "trial a campaign; validate the best",
                                   description=__doc__.splitlines()[0])
    add_run_arguments(parser, "the tune file (TOML)")
    parser.add_argument("--trials", type=int, help="override the file's number of trials")
    parser.set_defaults(func=run)


def run(args) -> int:
    from pathlib import Path

    from groundstation.campaign import CampaignError
    from groundstation.campaign.report import by_setting, write_report
    from groundstation.campaign.results import ResultsFileError
    from groundstation.campaign.tune import (best_trial, load_tune, run_trials,
                                             tuned_file_values, validate, write_history_plots)
    from groundstation.commands.campaign import make_executor
    from groundstation.params_file import write_params_file

    try:
        import optuna  # noqa: F401
    except ImportError:
        raise UserError("gs tune needs Optuna: pip install -e '.[campaign]'") from None
    try:
        spec = load_tune(args.file)
        if args.out:
            spec.output = Path(args.out)
        if args.trials is not None:
            if args.trials < 1:
                raise UserError(f"--trials {args.trials}: at least 1")
            spec.trials = args.trials
        executor = make_executor(args)
        try:
            print(f"tuning {', '.join(spec.search)} over {len(spec.training.mazes)} training "
                  f"mazes x {len(spec.training.seeds)} seeds, {spec.trials} trials, on "
                  f"{executor.description}", flush=True)
            results = run_trials(spec, executor, progress=not args.quiet)
            best = best_trial(results)
            plots = write_history_plots(results, spec.output, spec.search)
            if best is None:
                print(f"no trial had every run succeed; history: {plots[0]}")
                return 1
            params_path = write_params_file(spec.output / "tuned-params.json",
                                            tuned_file_values(spec, best))
            done = validate(spec, best, executor, progress=not args.quiet)
        finally:
            close = getattr(executor, "close", None)
            if close:
                close()
    except (CampaignError, ResultsFileError) as error:
        raise UserError(str(error)) from None
    page = write_report(done.rows, done.output, f"tune {spec.training.name}: validation")
    print(f"best: trial {best.number}, mean contest {best.mean_contest_s:.1f} s on the training "
          f"set ({best.runs} runs, all succeeded)")
    print(f"validation on {len(spec.validation.mazes)} mazes x {len(spec.validation.seeds)} "
          "seeds:")
    for summary in by_setting(done.rows):
        median = "-" if summary.median_contest_s is None else f"{summary.median_contest_s:.1f} s"
        print(f"  {summary.setting:<9} success {summary.success_rate:.0%} "
              f"({summary.successes}/{summary.runs}), median contest {median}")
    print(f"parameter file: {params_path} (gs params PORT load {params_path}); history: "
          f"{', '.join(str(p) for p in plots)}; validation report: {page}")
    return 0 if all(r["success"] for r in done.rows) else 1
