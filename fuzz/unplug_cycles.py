"""Unplug and replug: the emulator's pty vanishes and comes back, again and again, mid-recording.

`unplug_run(cycles)` starts the emulator on a pty with a stable link path (the symlink udev would
give a USB board), connects the ground station's Link with a Recorder attached, and then, cycle
after cycle, waits for telemetry, unplugs the port (the pty is closed under the reader), waits
for the link to notice (LOST), keeps it away `down_s`, replugs (a new /dev/pts node) and waits
for the link to reconnect by itself and telemetry to flow again. Exceptions escaping any thread
are collected (threading.excepthook, sys.unraisablehook). At the end the recording is read back:
every record must check out (no damaged or truncated bytes), every RX frame must decode, and
each stretch between two unplugs must hold board frames (before and after every unplug).

    python -m fuzz unplug [--cycles 100] [--down-s 0.2] [--json FILE]
"""
from __future__ import annotations

import statistics
import sys
import tempfile
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from fuzz.pty_emulator import pty_emulator
from protocol import decode_frame


@dataclass
class UnplugResult:
    cycles: int
    down_s: float
    telemetry_rate_hz: int
    reconnects: int = 0
    loss_detect_s: list = field(default_factory=list)      # unplug -> LOST
    reconnect_s: list = field(default_factory=list)        # replug -> CONNECTED
    seconds: float = 0.0
    records: int = 0
    rx_frames_recorded: int = 0
    damaged_bytes: int = 0
    truncated_bytes: int = 0
    undecodable_frames: int = 0
    stretches: int = 0                 # runs of RX frames between two LOST events
    empty_stretches: int = 0
    min_frames_per_stretch: int = 0
    exceptions: list = field(default_factory=list)
    callback_errors: int = 0
    problems: list = field(default_factory=list)

    def lines(self) -> list[str]:
        def spread(values):
            if not values:
                return "-"
            return (f"median {statistics.median(values) * 1000:.0f} ms, max "
                    f"{max(values) * 1000:.0f} ms")
        return [
            f"unplug: {self.cycles} cycles ({self.down_s:g} s unplugged each) in "
            f"{self.seconds:.1f} s, telemetry {self.telemetry_rate_hz} Hz",
            f"  reconnected {self.reconnects} times; loss noticed {spread(self.loss_detect_s)}; "
            f"reconnected after replug {spread(self.reconnect_s)}",
            f"  recording: {self.records} records, {self.rx_frames_recorded} RX frames, damaged "
            f"{self.damaged_bytes} B, truncated {self.truncated_bytes} B, undecodable "
            f"{self.undecodable_frames}; {self.stretches} stretches between unplugs, "
            f"{self.empty_stretches} empty, the smallest with {self.min_frames_per_stretch} frames",
            f"  exceptions escaped: {len(self.exceptions)}; subscriber callback errors "
            f"{self.callback_errors}",
        ] + [f"  PROBLEM: {problem}" for problem in self.problems]


def _wait(condition, timeout_s: float) -> float | None:
    """Seconds until `condition()` held, or None after timeout_s."""
    start = time.monotonic()
    while not condition():
        if time.monotonic() - start > timeout_s:
            return None
        time.sleep(0.002)
    return time.monotonic() - start


def unplug_run(cycles: int = 100, down_s: float = 0.2, telemetry_rate_hz: int = 200,
               frames_between: int = 10, workdir=None) -> UnplugResult:
    from groundstation.link import Link, LinkState, Recorder

    result = UnplugResult(cycles, down_s, telemetry_rate_hz)
    exceptions = result.exceptions
    previous_hooks = threading.excepthook, sys.unraisablehook
    threading.excepthook = lambda args: exceptions.append(
        f"thread {args.thread.name if args.thread else '?'}: {args.exc_type.__name__}: "
        f"{args.exc_value}")
    sys.unraisablehook = lambda args: exceptions.append(f"unraisable: {args.exc_value!r}")
    started = time.monotonic()
    with tempfile.TemporaryDirectory(dir=workdir) as folder:
        emulator, path = pty_emulator(folder, telemetry_rate_hz=telemetry_rate_hz)
        recording = Path(folder) / "session.mrec"
        link = recorder = None
        try:
            emulator.start()
            link = Link(str(path), hello_timeout_s=5.0, reconnect_period_s=0.05)
            link.open()
            recorder = Recorder(recording, raw_bytes=True).attach(link)
            runner = emulator.runner
            for cycle in range(cycles):
                seen = link.stats.frames_rx
                if _wait(lambda: link.connected and link.stats.frames_rx >= seen + frames_between,
                         10.0) is None:
                    result.problems.append(f"cycle {cycle}: no telemetry before the unplug "
                                           f"(link {link.state.value})")
                    break
                unplugged_at = time.monotonic()
                runner.unplug()
                detect = _wait(lambda: link.state is LinkState.LOST, 5.0)
                if detect is None:
                    result.problems.append(f"cycle {cycle}: the unplug was not noticed")
                    break
                result.loss_detect_s.append(time.monotonic() - unplugged_at)
                time.sleep(down_s)
                runner.replug()
                back = _wait(lambda: link.connected, 10.0)
                if back is None:
                    result.problems.append(f"cycle {cycle}: no reconnection within 10 s "
                                           f"({link.last_problem})")
                    break
                result.reconnect_s.append(back)
            seen = link.stats.frames_rx
            _wait(lambda: link.stats.frames_rx >= seen + frames_between, 10.0)
            result.reconnects = link.stats.reconnects
            result.callback_errors = link.receiver.dispatcher.callback_error_count
        finally:
            if recorder is not None:
                recorder.close()
            if link is not None:
                link.close()
            emulator.stop()
            threading.excepthook, sys.unraisablehook = previous_hooks
        result.seconds = time.monotonic() - started
        if runner.error is not None:
            exceptions.append(f"emulator loop: {runner.error!r}")
        _check_recording(recording, result)
    return result


def _check_recording(path: Path, result: UnplugResult) -> None:
    from groundstation.link.recording import RecordingReader, RecordKind

    reader = RecordingReader(path)
    reader.check_format()
    stretch_counts = [0]
    for record in reader:
        result.records += 1
        if record.kind == RecordKind.RX_FRAME:
            result.rx_frames_recorded += 1
            stretch_counts[-1] += 1
            try:
                decode_frame(record.data)
            except ValueError:
                result.undecodable_frames += 1
        elif record.kind == RecordKind.EVENT:
            event = record.json()
            if event.get("event") == "state" and event.get("to") == "lost":
                stretch_counts.append(0)
    result.damaged_bytes = reader.damaged_bytes
    result.truncated_bytes = reader.truncated_bytes
    result.stretches = len(stretch_counts)
    result.empty_stretches = sum(1 for count in stretch_counts if count == 0)
    result.min_frames_per_stretch = min(stretch_counts)


def as_dict(result: UnplugResult) -> dict:
    return asdict(result)
