"""`gs replay FILE [--speed X] [--pause]`: play a recording through the live link's decoder.

Opens the TUI (the same screens as a live board) with a timeline: `p` plays and pauses, `,` `.`
step back and forward by event, `<` `>` by cell, `{` `}` seek 5 s, `[` `]` change the speed, a
click on the bar seeks (groundstation/tui/replay_app.py). `--speed 2` plays twice as fast, `--speed 0` as fast as possible; `--pause`
starts paused; `--maze NAME|FILE` draws the true maze beneath. With `--print` (or a stdout that
is not a terminal) it prints the session like `gs connect --print` instead, and with `--pause`
steps one frame per Enter (`c` Enter continues).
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
    parser.add_argument("--pause", action="store_true", help="start paused")
    parser.add_argument("--print", action="store_true", help="print instead of opening the TUI")
    parser.add_argument("--maze", default=None, metavar="NAME|FILE",
                        help="the true maze, drawn faintly beneath the learned walls")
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
    from groundstation.commands.connect import load_true_maze, wants_tui

    true_maze = load_true_maze(args.maze)
    replay = open_replay(args)
    if replay.damaged_bytes or replay.truncated_bytes:
        print(f"note: {replay.damaged_bytes} damaged and {replay.truncated_bytes} cut-off bytes "
              f"skipped in {args.file}", file=sys.stderr)
    if wants_tui(args):
        from groundstation.tui.replay_app import build_replay_app
        replay.close()
        build_replay_app(args.file, true_maze, speed=args.speed, paused=args.pause).run()
        return 0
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
