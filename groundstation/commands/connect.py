"""`gs connect PORT`: connect to a board and show it live in the TUI.

Keeps the link up (it reconnects by itself after an unplug and says so). `--rate HZ` sets the
board's telemetry rate first; `--maze NAME|FILE` draws that maze faintly beneath the learned one
(for a robot in a known maze); `--print` (or a stdout that is not a terminal) prints telemetry
lines instead of the TUI, and `--duration S` stops that after S seconds (else Ctrl-C).
`--web` serves the same TUI to a browser instead (groundstation/commands/web_serve.py; `--host`, `--port`).
An `emu://MAZE` port draws MAZE's true walls without `--maze`.
"""
from __future__ import annotations

import argparse
import sys
import threading

from groundstation.commands.board_session import add_port_arguments, connected_client
from groundstation.commands.live_print import print_live
from groundstation.commands.web_serve import add_web_arguments, running_under_web_driver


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
    add_web_arguments(parser)
    parser.add_argument("--title", default=None, help=argparse.SUPPRESS)  # gs emulate --web's
    parser.set_defaults(func=run)


def show(client, stop: threading.Event) -> None:
    """The plain live view of a connected client (--print)."""
    print_live(client.link, stop)


def load_true_maze(name, port: str | None = None):
    """The maze named by --maze; else, for an emu:// port, the maze that emulator runs in."""
    if name is None and port is not None and port.startswith("emu://"):
        from emulator.device.protocol_emu import parse_url
        from serial import SerialException
        try:
            name = parse_url(port)[0].maze
        except SerialException:
            return None            # the link says what is wrong with the URL when it opens it
    if name is None:
        return None
    from groundstation.cli import UserError
    from emulator.maze import MazeError, load_maze
    try:
        return load_maze(name)
    except MazeError as error:
        raise UserError(str(error)) from None


def wants_tui(args) -> bool:
    """The TUI in this terminal, or in the browser tab textual-serve started us for."""
    if args.print:
        return False
    return running_under_web_driver() or (sys.stdout.isatty() and sys.stdin.isatty())


def web_child_arguments(args) -> list[str]:
    """`gs connect ...` as each browser tab runs it: these arguments without --web."""
    arguments = ["connect", args.port, "--baud", str(args.baud),
                 "--hello-timeout", str(args.hello_timeout)]
    for option, value in (("--rate", args.rate), ("--maze", args.maze),
                          ("--record", args.record), ("--title", args.title)):
        if value is not None:
            arguments += [option, str(value)]
    return arguments


def serve_web(args) -> int:
    from groundstation.commands.web_serve import gs_command, serve

    notes = ["each browser tab opens its own connection to " + args.port
             + (" (its own emulator)" if args.port.startswith("emu://") else
                ": one tab at a time, a second one finds the port busy")]
    return serve(gs_command(*web_child_arguments(args)), args.host, args.http_port,
                 f"gs connect {args.port}", tuple(notes))


def run(args) -> int:
    if args.web:
        if args.print:
            from groundstation.cli import UserError
            raise UserError("--web and --print: choose one (the browser shows the TUI)")
        return serve_web(args)
    true_maze = load_true_maze(args.maze, args.port)
    tui = wants_tui(args)
    if tui and not running_under_web_driver():
        # the TUI takes the screen only once the board answered: say what the wait is
        print(f"connecting to {args.port}... (waiting up to {args.hello_timeout:g} s for the "
              f"board's HELLO)", file=sys.stderr, flush=True)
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
            return _show(args, client, hello, true_maze, tui)
        finally:
            if recorder is not None:
                recorder.close()


def _show(args, client, hello, true_maze, tui: bool) -> int:
    """The TUI, or with --print (or no terminal) telemetry lines."""
    if tui:
        from groundstation.tui import run_tui
        from groundstation.tui.source import ClientSource
        if args.rate is not None:
            client.set_telemetry_rate(args.rate)
        return run_tui(ClientSource(client, true_maze=true_maze), true_maze,
                       hello.maze_width or 16, hello.maze_height or 16,
                       title=args.title or args.port, recording=args.record)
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
