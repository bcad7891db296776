"""Shared by the `gs` commands that talk to a board: the PORT arguments and a connected client.

`connected_client(args)` opens the link, waits for HELLO and yields a BoardClient; every
LinkError (no such port, permission denied, busy, no HELLO, stale firmware, a refused or
unanswered request) becomes a one-line UserError.
"""
from __future__ import annotations

from contextlib import contextmanager

from groundstation.cli import UserError
from groundstation.link import BoardClient, Link, LinkError

PORT_HELP = ("serial port or URL: /dev/ttyUSB0, COM3, /dev/pts/N (gs emulate --headless), "
             "emu://paper-4x4 (an emulator in this process), socket://HOST:PORT, rfc2217://...")


def add_port_arguments(parser) -> None:
    parser.add_argument("port", metavar="PORT", help=PORT_HELP)
    parser.add_argument("--baud", type=int, default=115200, help="baud rate (default 115200)")
    parser.add_argument("--hello-timeout", type=float, default=5.0, metavar="S",
                        help="seconds to wait for the board's HELLO (default 5)")


@contextmanager
def connected_client(args, *, reconnect: bool = False):
    if args.baud <= 0:
        raise UserError(f"--baud {args.baud}: must be positive")
    link = Link(args.port, args.baud, hello_timeout_s=args.hello_timeout, reconnect=reconnect)
    try:
        link.open()
    except LinkError as error:
        raise UserError(str(error)) from None
    client = BoardClient(link)
    try:
        yield client
    except LinkError as error:
        raise UserError(str(error)) from None
    finally:
        client.close()
        link.close()
