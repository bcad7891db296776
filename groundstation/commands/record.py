"""`gs record PORT -o FILE [--raw] [--duration S] [--rate HZ]`: record a session to a file.

Every frame received and sent is written with its time (format: docs/GROUNDSTATION.md); `--raw`
also keeps the raw byte stream, garbage included. Crash-safe: stop it any way you like.
"""
from __future__ import annotations

import threading
import time

from groundstation.cli import UserError
from groundstation.commands.board_session import add_port_arguments, connected_client
from groundstation.link import Recorder, RecordingError


def register(subparsers) -> None:
    parser = subparsers.add_parser("record", help="record a session (frames, optionally raw bytes)",
                                   description=__doc__.splitlines()[0])
    add_port_arguments(parser)
    parser.add_argument("-o", "--output", required=True, metavar="FILE", help="recording file")
    parser.add_argument("--raw", action="store_true", help="also record the raw byte stream")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="stop after S seconds (default: until Ctrl-C)")
    parser.add_argument("--rate", type=int, default=None, metavar="HZ",
                        help="set the board's telemetry rate first (0..1000)")
    parser.set_defaults(func=run)


def run(args) -> int:
    with connected_client(args, reconnect=True) as client:
        try:
            recorder = Recorder(args.output, raw_bytes=args.raw,
                                meta={"port": args.port, "baud": args.baud})
        except RecordingError as error:
            raise UserError(str(error)) from None
        recorder.attach(client.link)
        started = time.monotonic()
        stop = threading.Event()
        try:
            if args.rate is not None:
                client.set_telemetry_rate(args.rate)
            print(f"recording {args.port} to {args.output} (Ctrl-C to stop)", flush=True)
            try:
                stop.wait(args.duration)
            except KeyboardInterrupt:
                pass
        finally:
            recorder.close()
        seconds = time.monotonic() - started
        print(f"recorded {recorder.records_written} records, {recorder.bytes_written} bytes in "
              f"{seconds:.1f} s to {args.output}")
        if recorder.error is not None:
            raise UserError(f"writing {args.output} failed: {recorder.error}")
    return 0
