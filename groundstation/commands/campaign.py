"""`gs campaign FILE [--jobs N | --scheduler tcp://HOST:PORT] [--out DIR]`: run a campaign.

FILE (TOML, docs/CAMPAIGNS.md) names a matrix of mazes, noise seeds, parameter settings, modes
and algorithms on one board kind; every cell is a whole contest. The cells not yet in DIR's
results.csv run (so a killed campaign started again runs only the missing ones), locally in N
worker processes (default 1) or on an existing Dask cluster, with a progress bar and ETA on
stderr; then DIR gets report.html and its PNG plots, and the summary is printed. Exit code 0 when
every run succeeded, 1 when some failed, 2 for a bad campaign file.
"""
from __future__ import annotations

from groundstation.cli import UserError


def register(subparsers) -> None:
    parser = subparsers.add_parser("campaign", help="run a matrix of whole contests (mazes x "
                                                    "seeds x settings) locally or on Dask",
                                   description=__doc__.splitlines()[0])
    add_run_arguments(parser, "the campaign file (TOML)")
    parser.add_argument("--report-only", action="store_true",
                        help="run nothing: write the report of the rows already there")
    parser.set_defaults(func=run)


def add_run_arguments(parser, file_help: str) -> None:
    """FILE, where to run (--jobs or --scheduler), --out and --quiet (gs campaign, gs tune)."""
    parser.add_argument("file", help=file_help)
    add_executor_arguments(parser)
    parser.add_argument("--out", metavar="DIR", help="results folder (default: the file's "
                                                     "`output`, else FILE's stem + .results)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def add_executor_arguments(parser) -> None:
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--jobs", type=int, default=1, metavar="N",
                       help="local worker processes (default 1)")
    where.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                       help="submit the runs to this Dask distributed scheduler instead")


def make_executor(args):
    from groundstation.campaign.executors import DaskExecutor, LocalExecutor

    if args.scheduler:
        return DaskExecutor(args.scheduler)
    return LocalExecutor(args.jobs)


def run(args) -> int:
    from pathlib import Path

    from groundstation.campaign import CampaignError, load_campaign
    from groundstation.campaign.matrix import build_tasks
    from groundstation.campaign.report import summary_lines, write_report
    from groundstation.campaign.results import ResultsFileError
    from groundstation.campaign.runner import current_rows, run_campaign

    try:
        spec = load_campaign(args.file)
        output = Path(args.out) if args.out else spec.output
        if args.report_only:
            tasks = build_tasks(spec)
            rows = current_rows(tasks, output / "results.csv")
            total = len(tasks)
        else:
            executor = make_executor(args)
            try:
                print(f"campaign {spec.name}: {spec.board} board, on {executor.description}",
                      flush=True)
                done = run_campaign(spec, executor, output, progress=not args.quiet)
            finally:
                close = getattr(executor, "close", None)
                if close:
                    close()
            rows, total = done.rows, done.total
            print(f"{done.ran} runs now, {done.skipped} already in {done.results_path}",
                  flush=True)
    except (CampaignError, ResultsFileError) as error:
        raise UserError(str(error)) from None
    page = write_report(rows, output, f"campaign {spec.name}")
    for line in summary_lines(rows):
        print(line)
    print(f"results: {output / 'results.csv'} ({len(rows)} of {total} cells); report: {page}")
    return 0 if rows and len(rows) == total and all(r["success"] for r in rows) else 1
