"""A progress bar with the rate and the ETA, on stderr: redrawn in place on a terminal, a line
every PLAIN_EVERY_S seconds (and at the end) otherwise."""
from __future__ import annotations

import sys
import time

BAR_WIDTH = 30
PLAIN_EVERY_S = 10.0


def _duration(seconds: float) -> str:
    seconds = int(round(seconds))
    if seconds >= 3600:
        return f"{seconds // 3600}h{seconds % 3600 // 60:02d}m"
    if seconds >= 60:
        return f"{seconds // 60}m{seconds % 60:02d}s"
    return f"{seconds}s"


class Progress:
    def __init__(self, total: int, already_done: int, stream=None, enabled: bool = True) -> None:
        self.total = total
        self.done = already_done
        self.started_with = already_done
        self.failed = 0
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.start = time.monotonic()
        self.last_plain = 0.0

    def line(self) -> str:
        ran = self.done - self.started_with
        elapsed = time.monotonic() - self.start
        rate_per_min = ran / elapsed * 60 if elapsed > 0 and ran else 0.0
        remaining = self.total - self.done
        eta = _duration(remaining / rate_per_min * 60) if rate_per_min else "?"
        filled = int(BAR_WIDTH * self.done / self.total) if self.total else BAR_WIDTH
        return (f"[{'#' * filled}{'.' * (BAR_WIDTH - filled)}] {self.done}/{self.total} runs, "
                f"{self.failed} failed, {rate_per_min:.1f} runs/min, ETA {eta}")

    def update(self, row: dict) -> None:
        self.done += 1
        self.failed += not row["success"]
        if not self.enabled:
            return
        now = time.monotonic()
        if self.tty:
            print("\r" + self.line(), end="", file=self.stream, flush=True)
        elif now - self.last_plain >= PLAIN_EVERY_S or self.done == self.total:
            self.last_plain = now
            print(self.line(), file=self.stream, flush=True)

    def close(self) -> None:
        if self.enabled and self.tty:
            print(file=self.stream, flush=True)
