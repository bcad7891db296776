"""`gs report RECORDING -o DIR [--maze NAME|FILE] [--json]`: PNG plots and a summary of a run.

From any recording (emulator, HIL, real board): `maze.png` (the maze as learned with the
trajectory; with `--maze`, the true walls too), `speed.png` (wheel speeds against the profile's
target), `pd_error.png`, `ir.png`, `pwm.png`, and `summary.txt` (duration, cells, events, goal
reached, loss), which is also printed. Needs matplotlib (`pip install 'micromouse-gs[plot]'`).
"""
from __future__ import annotations

import json
from pathlib import Path

from groundstation.cli import UserError
from groundstation.commands.connect import load_true_maze
from groundstation.link import RecordingError


def register(subparsers) -> None:
    parser = subparsers.add_parser("report", help="PNG plots and a text summary of a recording",
                                   description=__doc__.splitlines()[0])
    parser.add_argument("recording", metavar="RECORDING", help="a file written by gs record")
    parser.add_argument("-o", "--output", required=True, metavar="DIR",
                        help="directory for the PNG files and summary.txt")
    parser.add_argument("--maze", default=None, metavar="NAME|FILE",
                        help="the maze the run was in, to draw its true walls (optional)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.set_defaults(func=run)


def run(args) -> int:
    from groundstation.report.figures import PlotUnavailable, load_pyplot, write_run_figures
    from groundstation.report.from_recording import trace_from_recording
    from groundstation.report.summary import format_summary, summarize_trace

    try:
        load_pyplot()
    except PlotUnavailable as error:
        raise UserError(str(error)) from None
    try:
        trace = trace_from_recording(args.recording)
    except RecordingError as error:
        raise UserError(str(error)) from None
    if args.maze is not None:
        trace.true_maze = load_true_maze(args.maze)
        if trace.maze_size_source != "MAP_CHUNK":
            trace.maze_width, trace.maze_height = trace.true_maze.width, trace.true_maze.height
            trace.maze_size_source = f"--maze {args.maze}"
    out_dir = Path(args.output)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        written = write_run_figures(trace, out_dir, title=Path(args.recording).name)
        summary = summarize_trace(trace)
        text = format_summary(summary)
        (out_dir / "summary.txt").write_text(text)
    except OSError as error:
        raise UserError(f"cannot write the report to {out_dir}: {error.strerror or error}") from None
    if args.json:
        summary["figures"] = [str(path) for path in written]
        print(json.dumps(summary))
    else:
        print(text, end="")
        if not trace.has_telemetry():
            print("no TELEMETRY frames in the recording: only the maze figure (if any) was drawn")
        print(f"wrote {len(written)} figures and summary.txt to {out_dir}")
    return 0

