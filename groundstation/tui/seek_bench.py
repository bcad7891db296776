"""How fast the replay's timeline loads and seeks: `python -m groundstation.tui.seek_bench FILE`.

Decodes the recording as `gs replay` does, then seeks to the end (the first seek builds the
checkpoints), to four places back and forth, and prints the times (docs/TUI.md quotes them).
"""
from __future__ import annotations

import sys
import time


def measure(path) -> str:
    from groundstation.tui.replay_app import replay_view_factory
    from groundstation.tui.timeline import RecordingTimeline, decode_recording

    started = time.perf_counter()
    messages, _, _ = decode_recording(path)
    decoded = time.perf_counter()
    timeline = RecordingTimeline(messages, replay_view_factory(messages))
    indexed = time.perf_counter()
    count = len(timeline)
    seeks_s = []
    for position in (count, count // 2, count // 4, 3 * count // 4, 10, count - 1):
        before = time.perf_counter()
        timeline.view_at(position)
        seeks_s.append(time.perf_counter() - before)
    return (f"{count} messages over {timeline.duration_s:.1f} s: decoded in "
            f"{decoded - started:.2f} s, indexed in {(indexed - decoded) * 1000:.0f} ms; the first "
            f"seek to the end {seeks_s[0] * 1000:.0f} ms, later seeks at most "
            f"{max(seeks_s[1:]) * 1000:.0f} ms")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python -m groundstation.tui.seek_bench RECORDING")
    print(measure(sys.argv[1]))
