"""`gs connect PORT`: connect to a board and show it live in the TUI.

Keeps the link up (it reconnects by itself after an unplug and says so). `--rate HZ` sets the
board's telemetry rate first; `--maze NAME|FILE` draws that maze faintly beneath the learned one
(for a robot in a known maze); `--print` (or a stdout that is not a terminal) prints telemetry
lines instead of the TUI, and `--duration S` stops that after S seconds (else Ctrl-C).
"""
from __future__ import annotations

import sys
import threading

from groundstation.commands.board_session import add_port_arguments, connected_client
from groundstation.commands.live_print import print_live


def register(subparsers) -> None:
    parser = subparsers.add_parser("connect", help="connect to a board and show it live",
                                   description=__doc__.splitlines()[0])
    add_port_arguments(parser)
    parser.add_argument("--rate", type=int, default=None, metavar="HZ",
                        help="set the board's telemetry rate first (0..1000)")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="with --print: stop after S seconds (default: until Ctrl-C)")
    parser.add_argument("--print", action="store_true",
                        help="print telemetry lines instead of opening the TUI")
    parser.add_argument("--maze", default=None, metavar="NAME|FILE",
                        help="the true maze, drawn faintly beneath the learned walls")
    parser.add_argument("--record", default=None, metavar="FILE",
                        help="record the session (crash-safe) while it is shown")
    parser.set_defaults(func=run)


def show(client, stop: threading.Event) -> None:
    """The plain live view of a connected client (--print)."""
    print_live(client.link, stop)


def load_true_maze(name):
    if name is None:
        return None
    from groundstation.cli import UserError
    from emulator.maze import MazeError, load_maze
    try:
        return load_maze(name)
    except MazeError as error:
        raise UserError(str(error)) from None


def wants_tui(args) -> bool:
    return not args.print and sys.stdout.isatty() and sys.stdin.isatty()


def run(args) -> int:
    true_maze = load_true_maze(args.maze)
    with connected_client(args, reconnect=True) as client:
        hello = client.hello
        recorder = None
        if args.record:
            from groundstation.link import Recorder, RecordingError
            try:
                recorder = Recorder(args.record).attach(client.link)
            except RecordingError as error:
                from groundstation.cli import UserError
                raise UserError(str(error)) from None
        try:
            return _show(args, client, hello, true_maze)
        finally:
            if recorder is not None:
                recorder.close()


def _show(args, client, hello, true_maze) -> int:
    """The TUI, or with --print (or no terminal) telemetry lines."""
    if wants_tui(args):
        from groundstation.tui import run_tui
        from groundstation.tui.source import ClientSource
        if args.rate is not None:
            client.set_telemetry_rate(args.rate)
        return run_tui(ClientSource(client, true_maze=true_maze), true_maze,
                       hello.maze_width or 16, hello.maze_height or 16)
    print(f"connected to {args.port}: firmware {hello.firmware_major}.{hello.firmware_minor}."
          f"{hello.firmware_patch}, boot {hello.boot_count}, maze up to "
          f"{hello.maze_width}x{hello.maze_height}", flush=True)
    if args.rate is not None:
        client.set_telemetry_rate(args.rate)
    stop = threading.Event()
    timer = threading.Timer(args.duration, stop.set) if args.duration else None
    if timer:
        timer.start()
    try:
        show(client, stop)
    finally:
        if timer:
            timer.cancel()
    return 0
