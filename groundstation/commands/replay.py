"""`gs replay FILE [--speed X] [--pause]`: play a recording through the live link's decoder.

`--speed 2` plays twice as fast, `--speed 0` as fast as possible; `--pause` starts paused and
steps one frame per Enter (`c` Enter continues). Until the TUI takes over, this prints the
session like `gs connect`.
"""
from __future__ import annotations

import sys
import threading

from groundstation.cli import UserError
from groundstation.commands.live_print import print_live
from groundstation.link import RecordingError, ReplaySource


def register(subparsers) -> None:
    parser = subparsers.add_parser("replay", help="replay a recording (pause, speed)",
                                   description=__doc__.splitlines()[0])
    parser.add_argument("file", metavar="FILE")
    parser.add_argument("--speed", type=float, default=1.0, metavar="X",
                        help="playback speed (1 = as recorded, 0 = as fast as possible)")
    parser.add_argument("--pause", action="store_true", help="start paused; Enter steps a frame")
    parser.set_defaults(func=run)


def open_replay(args) -> ReplaySource:
    if args.speed < 0:
        raise UserError(f"--speed {args.speed}: must be 0 (fastest) or positive")
    try:
        return ReplaySource(args.file, speed=args.speed, paused=args.pause)
    except RecordingError as error:
        raise UserError(str(error)) from None


def _step_on_enter(replay: ReplaySource, stop: threading.Event) -> None:
    for line in sys.stdin:
        if stop.is_set():
            return
        if line.strip().lower() == "c":
            replay.resume()
            return
        replay.step()


def run(args) -> int:
    replay = open_replay(args)
    if replay.damaged_bytes or replay.truncated_bytes:
        print(f"note: {replay.damaged_bytes} damaged and {replay.truncated_bytes} cut-off bytes "
              f"skipped in {args.file}", file=sys.stderr)
    stop = threading.Event()
    if args.pause:
        threading.Thread(target=_step_on_enter, args=(replay, stop), daemon=True).start()
    try:
        print_live(replay, stop, lines_per_s=20.0, stats_every_s=0, start=replay.start)
    finally:
        stop.set()
        replay.close()
    print(f"replayed {replay.stats.frames_rx} frames ({replay.duration_s:.1f} s recorded): "
          f"{replay.stats.snapshot().format()}")
    return 0
