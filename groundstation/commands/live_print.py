"""A plain live view for the terminal: telemetry lines (coalesced), events, logs and link changes.

Used by `gs connect` (until the TUI takes over) and `gs replay`. Works with anything that has
the Link subscription API: a live `Link` or a `ReplaySource`.
"""
from __future__ import annotations

import queue
import sys
import threading
import time

from protocol import Event, Log, Telemetry
from protocol.schema import ENUM_BY_NAME

STATE = ENUM_BY_NAME["RobotState"]
PHASE = ENUM_BY_NAME["RunPhase"]
HEADING = ENUM_BY_NAME["Heading"]
EVENT_KIND = ENUM_BY_NAME["EventKind"]
SEVERITY = ENUM_BY_NAME["Severity"]


def telemetry_line(t) -> str:
    return (f"t={t.time_ms / 1000:8.3f}s {STATE.name_of(t.state):<15} {PHASE.name_of(t.phase):<9} "
            f"cell ({t.cell_x},{t.cell_y}) {HEADING.name_of(t.heading)} "
            f"pose ({t.pose_x_mm:6.0f},{t.pose_y_mm:6.0f}) mm "
            f"enc {t.encoder_left}/{t.encoder_right} pwm {t.pwm_left}/{t.pwm_right} "
            f"ir {'/'.join(str(v) for v in t.ir_raw)} bat {t.battery_mv} mV")


def event_line(e) -> str:
    return (f"EVENT {EVENT_KIND.name_of(e.kind)} at ({e.cell_x},{e.cell_y}) "
            f"{HEADING.name_of(e.heading)} phase {PHASE.name_of(e.phase)} count {e.count}")


def print_live(source, stop: threading.Event, *, lines_per_s: float = 5.0,
               stats_every_s: float = 5.0, out=None, start=None) -> None:
    """Print until `stop` is set (or the source ends, for a replay). `start()`, if given, is
    called once listening (a replay starts then, so nothing is missed)."""
    out = out or sys.stdout
    inbox = source.subscribe_queue("all", maxsize=20000)
    remove = source.add_state_listener(
        lambda old, new, reason: inbox.queue.put(("state", new, reason)))
    latest = None
    next_line = next_stats = time.monotonic()
    if start is not None:
        start()
    try:
        while not stop.is_set():
            try:
                item = inbox.get(timeout=0.05)
            except queue.Empty:
                item = None
            if type(item) is tuple and item[0] == "state":
                print(f"link {item[1].value}: {item[2]}", file=out, flush=True)
            elif isinstance(item, Telemetry):
                latest = item
            elif isinstance(item, Event):
                print(event_line(item), file=out, flush=True)
            elif isinstance(item, Log):
                print(f"LOG {SEVERITY.name_of(item.severity)} {item.text}", file=out, flush=True)
            now = time.monotonic()
            if latest is not None and now >= next_line:
                print(telemetry_line(latest), file=out, flush=True)
                latest = None
                next_line = now + 1.0 / lines_per_s
            if stats_every_s and now >= next_stats:
                next_stats = now + stats_every_s
                print(f"link: {source.stats.snapshot().format()}", file=out, flush=True)
            finished = getattr(source, "finished", None)
            if finished is not None and finished.is_set() and inbox.queue.empty():
                break
    finally:
        inbox.cancel()
        remove()
