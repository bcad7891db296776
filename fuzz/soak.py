"""The soak: the emulator running for minutes at 1,000 telemetry frames per second, recorded.

`soak_run(seconds)` starts the emulator on a pty (telemetry at `telemetry_rate_hz`), the
ground station's Link with a Recorder and a telemetry subscriber, and keeps the robot busy
(explorations of the paper's maze, one after the other, from the start cell). Every
`sample_s` it samples the process's resident memory (RSS, /proc) and the Python heap
(tracemalloc). At the end it reads the recording back and looks at every board sequence number:
the board numbers only what it sends (a frame it skips for a full TX buffer, counted in
DIAGNOSTICS.tx_frames_dropped, costs no number), a HELLO restarts the count, and a recorder
attached to a connected link starts with the HELLO from before (the frames between were never
recorded); any other gap is unexplained. Memory is flat when the samples after warm-up grow by
less than a bound and their fitted slope is near zero.

    python -m fuzz soak [--minutes 10] [--rate 1000] [--json FILE]
"""
from __future__ import annotations

import resource
import statistics
import tempfile
import threading
import time
import tracemalloc
from dataclasses import asdict, dataclass, field
from pathlib import Path

from fuzz.pty_emulator import pty_emulator
from protocol import cobs

PAGE_BYTES = resource.getpagesize()


def rss_bytes() -> int:
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * PAGE_BYTES


def slope_per_minute(samples: list[tuple[float, float]]) -> float:
    """Least-squares slope of (t_s, value) in value per minute."""
    if len(samples) < 3:
        return 0.0
    times = [t for t, _ in samples]
    values = [v for _, v in samples]
    mean_t, mean_v = statistics.fmean(times), statistics.fmean(values)
    denominator = sum((t - mean_t) ** 2 for t in times)
    if denominator == 0:
        return 0.0
    return 60.0 * sum((t - mean_t) * (v - mean_v) for t, v in samples) / denominator


@dataclass
class SoakResult:
    seconds: float
    telemetry_rate_hz: int
    telemetry_received: int = 0
    frames_received: int = 0
    explorations: int = 0
    link_lost: int = 0                      # the link's sequence-gap count
    recorded_rx_frames: int = 0
    recorded_gaps: int = 0                  # gaps in the recording's board sequence numbers
    recorded_gap_frames: int = 0
    board_tx_skipped: int = 0               # skipped before numbering (explained, no gap)
    board_frames_numbered: int = 0          # numbered by the board since the host opened the port
    board_frames_unsent: int = 0            # numbered, still in the board's TX queue at the end
    host_frames_received: int = 0           # what the link received from the board's HELLO on
    reconnects: int = 0
    recording_bytes: int = 0
    damaged_bytes: int = 0
    truncated_bytes: int = 0
    rss_samples: list = field(default_factory=list)         # (t_s, bytes)
    heap_samples: list = field(default_factory=list)        # (t_s, bytes) tracemalloc current
    warmup_s: float = 0.0
    exceptions: list = field(default_factory=list)

    def _after_warmup(self, samples):
        return [(t, v) for t, v in samples if t >= self.warmup_s] or samples

    @property
    def rss_growth_bytes(self) -> int:
        kept = self._after_warmup(self.rss_samples)
        return int(kept[-1][1] - kept[0][1]) if kept else 0

    @property
    def heap_growth_bytes(self) -> int:
        kept = self._after_warmup(self.heap_samples)
        return int(kept[-1][1] - kept[0][1]) if kept else 0

    @property
    def rss_slope_bytes_per_min(self) -> float:
        return slope_per_minute(self._after_warmup(self.rss_samples))

    @property
    def heap_slope_bytes_per_min(self) -> float:
        return slope_per_minute(self._after_warmup(self.heap_samples))

    def lines(self) -> list[str]:
        mib = 1024 * 1024
        rss = [v for _, v in self.rss_samples]
        return [
            f"soak: {self.seconds:.0f} s at {self.telemetry_rate_hz} Hz telemetry, "
            f"{self.explorations} explorations",
            f"  received {self.telemetry_received} TELEMETRY ({self.telemetry_received / max(self.seconds, 1):.0f}/s), "
            f"{self.frames_received} frames in all; recorded {self.recorded_rx_frames} RX frames "
            f"({self.recording_bytes / mib:.1f} MiB, damaged {self.damaged_bytes} B, truncated "
            f"{self.truncated_bytes} B)",
            f"  sequence gaps: link {self.link_lost} frames, recording {self.recorded_gaps} gaps "
            f"({self.recorded_gap_frames} frames); board skipped {self.board_tx_skipped} frames "
            f"before numbering them (explained); reconnects {self.reconnects}",
            f"  RSS {min(rss) / mib:.1f}..{max(rss) / mib:.1f} MiB; after {self.warmup_s:.0f} s "
            f"warm-up: growth {self.rss_growth_bytes / 1024:.0f} KiB, slope "
            f"{self.rss_slope_bytes_per_min / 1024:.1f} KiB/min" if rss else "  RSS -",
            f"  Python heap (tracemalloc) growth {self.heap_growth_bytes / 1024:.0f} KiB, slope "
            f"{self.heap_slope_bytes_per_min / 1024:.1f} KiB/min",
            f"  accounted: board numbered {self.board_frames_numbered} frames since the port opened, "
            f"{self.board_frames_unsent} still queued at the end, host received "
            f"{self.host_frames_received}",
            f"  exceptions escaped: {len(self.exceptions)}",
        ]


def soak_run(seconds: float = 600.0, telemetry_rate_hz: int = 1000, sample_s: float = 5.0,
             warmup_s: float | None = None, workdir=None, trace_heap: bool = True) -> SoakResult:
    from groundstation.link import BoardClient, Link, LinkError, Recorder
    from protocol import Hello, Telemetry

    result = SoakResult(seconds, telemetry_rate_hz)
    result.warmup_s = min(60.0, seconds / 5) if warmup_s is None else warmup_s
    previous_hook = threading.excepthook
    threading.excepthook = lambda args: result.exceptions.append(
        f"{args.exc_type.__name__}: {args.exc_value}")
    if trace_heap:
        tracemalloc.start(1)
    with tempfile.TemporaryDirectory(dir=workdir) as folder:
        emulator, path = pty_emulator(folder, telemetry_rate_hz=telemetry_rate_hz)
        recording = Path(folder) / "soak.mrec"
        link = recorder = None
        counts = {"telemetry": 0, "rx_before_hello": 0}
        try:
            emulator.start()
            link = Link(str(path), hello_timeout_s=10.0)
            # frames_rx after the last HELLO: the count of the board's numbering since it saw the
            # port open (frames it sent before it noticed the open may arrive too: not counted)
            link.subscribe(Hello, lambda message: counts.__setitem__(
                "rx_before_hello", link.stats.frames_rx - 1))
            link.open()
            recorder = Recorder(recording).attach(link)
            link.subscribe(Telemetry, lambda message: counts.__setitem__(
                "telemetry", counts["telemetry"] + 1))
            client = BoardClient(link, timeout_s=0.3, retries=5)
            started = time.monotonic()
            frames_before = link.stats.frames_rx
            next_sample = started
            operation = None
            while True:
                now = time.monotonic()
                elapsed = now - started
                if now >= next_sample:
                    result.rss_samples.append((elapsed, rss_bytes()))
                    if trace_heap:
                        result.heap_samples.append((elapsed, tracemalloc.get_traced_memory()[0]))
                    next_sample += sample_s
                if elapsed >= seconds:
                    break
                try:
                    if operation is None or operation.done:
                        if operation is not None:
                            client.reset_maze()
                            client.set_pose(0, 0, "N")
                        operation = client.explore("floodfill")
                        result.explorations += 1
                except LinkError as error:
                    result.exceptions.append(f"workload: {error}")
                    operation = None
                time.sleep(min(0.2, max(0.0, next_sample - time.monotonic())))
            try:
                client.stop()
            except LinkError:
                pass
            _account_for_every_frame(emulator, link, result)
            result.host_frames_received -= counts["rx_before_hello"]
            result.telemetry_received = counts["telemetry"]
            result.frames_received = link.stats.frames_rx - frames_before
            result.link_lost = link.stats.lost
            result.reconnects = link.stats.reconnects
            result.board_tx_skipped = emulator.board.tx_frames_dropped
        finally:
            if recorder is not None:
                recorder.close()
            if link is not None:
                link.close()
            emulator.stop()
            threading.excepthook = previous_hook
            if trace_heap:
                tracemalloc.stop()
        if emulator.runner.error is not None:
            result.exceptions.append(f"emulator loop: {emulator.runner.error!r}")
        result.recording_bytes = recording.stat().st_size
        _check_sequence(recording, result)
    return result


def _account_for_every_frame(emulator, link, result: SoakResult, drain_s: float = 5.0) -> None:
    """Stop the board's loop, let the host read what is still on its way, and count both ends:
    every frame the board numbered since the port opened was received, or is still in its queue."""
    runner = emulator.runner
    runner.stop()
    result.board_frames_unsent = runner._tx.count(0) + len(runner._delayed)
    deadline = time.monotonic() + drain_s
    received, quiet_since = link.stats.frames_rx, time.monotonic()
    while time.monotonic() < deadline and time.monotonic() - quiet_since < 0.5:
        time.sleep(0.05)
        if link.stats.frames_rx != received:
            received, quiet_since = link.stats.frames_rx, time.monotonic()
    board = emulator.board
    result.board_frames_numbered = board.tx_frames - board.tx_frames_at_open
    result.host_frames_received = link.stats.frames_rx


def _check_sequence(path: Path, result: SoakResult) -> None:
    from groundstation.link.recording import RecordingReader, RecordKind

    reader = RecordingReader(path)
    reader.check_format()
    expected = None
    joined = False        # the recorder joined a connected link: its HELLO is from before
    for record in reader:
        if record.kind == RecordKind.EVENT and record.json().get("event") == "attached":
            joined = True
        if record.kind != RecordKind.RX_FRAME:
            continue
        result.recorded_rx_frames += 1
        raw = cobs.decode(record.data)
        type_id, seq = raw[0], raw[1]
        if type_id == 0x01:                       # HELLO: a new count (the board says so)
            expected = None
        if expected is not None and seq != expected:
            result.recorded_gaps += 1
            result.recorded_gap_frames += (seq - expected) & 0xFF
        # the frames between that HELLO and the attach were not recorded: no number to expect
        expected = None if type_id == 0x01 and joined else (seq + 1) & 0xFF
        joined = joined and type_id != 0x01
    result.damaged_bytes = reader.damaged_bytes
    result.truncated_bytes = reader.truncated_bytes


def as_dict(result: SoakResult) -> dict:
    data = asdict(result)
    data.update(rss_growth_bytes=result.rss_growth_bytes, heap_growth_bytes=result.heap_growth_bytes,
                rss_slope_bytes_per_min=result.rss_slope_bytes_per_min,
                heap_slope_bytes_per_min=result.heap_slope_bytes_per_min)
    return data

