"""`gs bench tui`: does the TUI keep up with 1,000 telemetry frames per second, and how fast does
it answer a key press?

Starts `gs emulate --headless` in its own process with telemetry at the given rate, connects the
real link and client over its pty, and runs the real app headless (Textual's test driver) for a
while: it samples the inbox backlog (messages received but not yet folded into the view), counts
the messages applied per second, and presses a key (toggling the flood display) every half second,
timing from the press to the action having run. Prints the figures; `--json` one JSON line.
"""
from __future__ import annotations

import asyncio
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time


def register_bench(targets) -> None:
    parser = targets.add_parser("tui", help="the TUI at 1,000 telemetry frames/s: backlog and "
                                            "key press latency")
    parser.add_argument("--rate", type=int, default=1000, help="telemetry frames per second")
    parser.add_argument("--seconds", type=float, default=10.0, help="how long to measure")
    parser.add_argument("--json", action="store_true", help="print one JSON line")
    parser.set_defaults(func=run_bench)


def _start_emulator(rate: int, eeprom: str) -> tuple[subprocess.Popen, str]:
    process = subprocess.Popen(
        [sys.executable, "-m", "groundstation.cli", "emulate", "--headless", "--maze", "paper-4x4",
         "--telemetry-rate", str(rate), "--eeprom", eeprom],
        stdout=subprocess.PIPE, text=True, start_new_session=True)
    line = process.stdout.readline().strip()
    if not line.startswith("PTY "):
        process.kill()
        raise RuntimeError(f"gs emulate did not announce its pty (got {line!r})")
    return process, line.split(" ", 1)[1]


async def _measure(app, seconds: float) -> dict:
    backlog, latencies_ms = [], []
    async with app.run_test(size=(100, 40)) as pilot:
        while app.view.telemetry is None:
            await pilot.pause(0.05)
        await pilot.pause(1.0)                   # let the rate settle
        applied_before = app.messages_applied
        started = time.monotonic()
        next_key = started
        while time.monotonic() - started < seconds:
            backlog.append(app.backlog)
            if time.monotonic() >= next_key:
                app.flood_toggled_at = None
                pressed = time.monotonic()
                await pilot.press("w")
                while app.flood_toggled_at is None:
                    await asyncio.sleep(0.001)
                latencies_ms.append((app.flood_toggled_at - pressed) * 1000.0)
                next_key += 0.5
            await pilot.pause(0.05)
        elapsed = time.monotonic() - started
        applied = app.messages_applied - applied_before
    return {"elapsed_s": elapsed, "applied_per_s": applied / elapsed,
            "backlog_start": backlog[0], "backlog_end": backlog[-1],
            "backlog_max": max(backlog), "key_latency_median_ms": statistics.median(latencies_ms),
            "key_latency_max_ms": max(latencies_ms), "key_presses": len(latencies_ms)}


def run_bench(args) -> int:
    from groundstation.link import BoardClient, Link
    from groundstation.tui import view_for_maze
    from groundstation.tui.app import GroundStationApp
    from groundstation.tui.source import ClientSource
    from emulator.maze import load_maze

    with tempfile.TemporaryDirectory() as scratch:
        process, pty_path = _start_emulator(args.rate, os.path.join(scratch, "eeprom.json"))
        link = Link(pty_path)
        try:
            link.open(wait=True)
            client = BoardClient(link)
            maze = load_maze("paper-4x4")
            app = GroundStationApp(ClientSource(client, true_maze=maze), view_for_maze(maze))
            figures = asyncio.run(_measure(app, args.seconds))
        finally:
            link.close()
            os.killpg(process.pid, signal.SIGTERM)
            process.wait(timeout=10)
    figures["telemetry_rate_hz"] = args.rate
    figures["keeps_up"] = figures["backlog_end"] <= max(2 * args.rate // 20, 100)
    if args.json:
        print(json.dumps(figures))
    else:
        print(f"telemetry {args.rate} frames/s for {figures['elapsed_s']:.1f} s: applied "
              f"{figures['applied_per_s']:.0f} messages/s; inbox backlog start "
              f"{figures['backlog_start']}, end {figures['backlog_end']}, max "
              f"{figures['backlog_max']} ({'keeps up' if figures['keeps_up'] else 'FALLS BEHIND'})")
        print(f"key press to action: median {figures['key_latency_median_ms']:.1f} ms, max "
              f"{figures['key_latency_max_ms']:.1f} ms over {figures['key_presses']} presses")
    return 0
