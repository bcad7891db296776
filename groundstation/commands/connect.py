"""`gs connect PORT`: connect to a board and show it live (a plain telemetry print until the TUI).

Keeps the link up (it reconnects by itself after an unplug and says so). `--rate HZ` sets the
board's telemetry rate first; `--duration S` stops after S seconds (else Ctrl-C).
"""
from __future__ import annotations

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
                        help="stop after S seconds (default: until Ctrl-C)")
    parser.set_defaults(func=run)


def show(client, stop: threading.Event) -> None:
    """The live view of a connected client; the TUI replaces this."""
    print_live(client.link, stop)


def run(args) -> int:
    with connected_client(args, reconnect=True) as client:
        hello = client.hello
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
