"""`gs run PORT explore|stop|estop|return|speedrun|reset-maze`: drive a run.

`explore [--algorithm floodfill|dfs] [--target X,Y]` starts an exploration (default target: the
maze's goal area). Runs return once the board accepted them; `--wait` follows the run to its end,
printing its progress, and ends with its outcome (result, where it got to, cells, turns, time).
`--record FILE` records the session while the command runs (no `gs record` needed, which would
hold the port).
"""
from __future__ import annotations

import sys
import time

from groundstation.cli import UserError
from groundstation.commands.board_session import add_port_arguments, connected_client
from groundstation.commands.emu_lifetime import run_without_wait

ACTIONS = ("explore", "stop", "estop", "return", "speedrun", "reset-maze")
LONG_ACTIONS = ("explore", "return", "speedrun")


def register(subparsers) -> None:
    parser = subparsers.add_parser("run", help="start or stop a run (explore, return, speed run)",
                                   description=__doc__.splitlines()[0])
    add_port_arguments(parser)
    parser.add_argument("action", choices=ACTIONS)
    parser.add_argument("--algorithm", choices=("floodfill", "dfs"), default="floodfill",
                        help="exploration algorithm (default floodfill)")
    parser.add_argument("--target", default=None, metavar="X,Y",
                        help="target cell (default: the maze's goal area)")
    parser.add_argument("--wait", action="store_true",
                        help="follow the run until it ends (explore, return, speedrun)")
    parser.add_argument("--timeout", type=float, default=600.0, metavar="S",
                        help="with --wait: give up after S seconds (default 600)")
    parser.add_argument("--record", default=None, metavar="FILE",
                        help="record the session (every frame, crash-safe) while this runs")
    parser.set_defaults(func=run)


def parse_target(text: str | None) -> tuple[int, int] | None:
    from emulator.maze.cells import parse_cell

    if text is None:
        return None
    try:       # the board checks it against its maze; 255 means "the goal" on the wire
        return parse_cell(text, 255, 255)
    except ValueError as error:
        raise UserError(f"--target: {error}") from None


def run(args) -> int:
    target = parse_target(args.target)
    if args.wait and args.action not in LONG_ACTIONS:
        raise UserError(f"--wait is for explore, return and speedrun, not {args.action}")
    with connected_client(args) as client:
        recorder = start_recording(client, args)
        try:
            return _drive(client, args, target)
        finally:
            if recorder is not None:
                recorder.close()
                print(f"recorded {recorder.records_written} records to {args.record}",
                      file=sys.stderr)


def start_recording(client, args):
    if args.record is None:
        return None
    from groundstation.link import Recorder, RecordingError
    try:
        return Recorder(args.record, meta={"port": args.port, "baud": args.baud}).attach(
            client.link)
    except RecordingError as error:
        raise UserError(str(error)) from None


def _drive(client, args, target) -> int:
    from groundstation.commands.run_outcome import RunOutcome
    from groundstation.link import BoardRefused
    from groundstation.link.client import result_text

    if args.action not in LONG_ACTIONS:
        {"stop": client.stop, "estop": client.estop, "reset-maze": client.reset_maze}[
            args.action]()
        print(f"{args.action}: done")
        return 0
    outcome = RunOutcome().follow(client) if args.wait else None
    if args.action == "explore":
        operation = client.explore(args.algorithm, target)
    elif args.action == "return":
        operation = client.return_to_start()
    else:
        operation = client.speed_run()
    print(f"{args.action}: started")
    if not args.wait:
        note = run_without_wait(args.port, args.action)
        if note:
            print(note, file=sys.stderr)
        return 0
    last = -1
    deadline = time.monotonic() + args.timeout
    while not operation.done and time.monotonic() < deadline:
        if operation.progress_pct != last:
            last = operation.progress_pct
            print(f"{args.action}: {last}%", file=sys.stderr, flush=True)
        time.sleep(0.1)
    if not operation.done:
        raise UserError(f"{args.action} still running after {args.timeout:g} s "
                        f"({operation.progress_pct}%); it goes on (gs run PORT stop)")
    time.sleep(0.2)         # the run's last EVENTs travel just behind its final ACK
    try:
        operation.wait(0)
    except BoardRefused as error:
        raise UserError(f"{args.action} ended: {outcome.text(result_text(error.ack))}") from None
    finally:
        outcome.cancel()
    print(f"{args.action}: finished {outcome.text(result_text(operation.ack))}")
    return 0
