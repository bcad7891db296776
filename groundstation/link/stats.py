"""Link statistics as MAVProxy shows them: frames, lost, loss %, CRC errors, bad bytes, bytes/s, RTT.

Lost frames are counted from gaps in the board's sequence numbers (one u8 counter per direction,
every frame the board sends takes the next number). The decoder's counters give the CRC errors,
bad frames and bad bytes. Rates are over the last RATE_WINDOW_S seconds.
"""
from __future__ import annotations

import statistics
import threading
import time
from collections import deque
from dataclasses import dataclass

from protocol import StreamDecoder

RATE_WINDOW_S = 2.0
RTT_SAMPLES = 200


@dataclass(frozen=True)
class StatsSnapshot:
    frames_rx: int
    frames_tx: int
    lost: int
    duplicates: int
    loss_pct: float
    crc_errors: int
    bad_frames: int
    bad_bytes: int
    bytes_rx: int
    bytes_tx: int
    rx_bytes_per_s: float
    tx_bytes_per_s: float
    rx_frames_per_s: float
    rtt_last_s: float | None
    rtt_median_s: float | None
    retries: int
    timeouts: int
    reconnects: int
    reboots: int

    def format(self) -> str:
        rtt = f"{self.rtt_median_s * 1000:.2f} ms" if self.rtt_median_s is not None else "-"
        return (f"frames {self.frames_rx} rx / {self.frames_tx} tx, lost {self.lost} "
                f"({self.loss_pct:.1f}%), crc errors {self.crc_errors}, bad bytes {self.bad_bytes}, "
                f"{self.rx_bytes_per_s:.0f} B/s in, {self.tx_bytes_per_s:.0f} B/s out, rtt {rtt}, "
                f"retries {self.retries}, reconnects {self.reconnects}, reboots {self.reboots}")


class LinkStats:
    """Counters updated by the receiving thread and by senders; `snapshot()` is thread-safe."""

    def __init__(self, decoder: StreamDecoder) -> None:
        self.decoder = decoder
        self._lock = threading.Lock()
        self.frames_rx = 0
        self.frames_tx = 0
        self.bytes_rx = 0           # bytes read from the port (the receiver counts them)
        self.bytes_tx = 0
        self.lost = 0
        self.duplicates = 0
        self.retries = 0
        self.timeouts = 0
        self.reconnects = 0
        self.reboots = 0
        self._expected_seq: int | None = None
        self._rtts: deque[float] = deque(maxlen=RTT_SAMPLES)
        self._rate_marks: deque[tuple[float, int, int, int]] = deque([(time.monotonic(), 0, 0, 0)])

    def count_rx(self, seq: int) -> None:
        self.frames_rx += 1
        expected = self._expected_seq
        if expected is not None and seq != expected:
            gap = (seq - expected) & 0xFF
            if gap == 0xFF:
                self.duplicates += 1          # the same number again: a repeat, not a loss
                return
            self.lost += gap
        self._expected_seq = (seq + 1) & 0xFF

    def restart_sequence(self) -> None:
        """The board rebooted or the link reopened: the next number starts a new run."""
        self._expected_seq = None

    def count_tx(self, byte_count: int) -> None:
        with self._lock:
            self.frames_tx += 1
            self.bytes_tx += byte_count

    def add_rtt(self, rtt_s: float) -> None:
        with self._lock:
            self._rtts.append(rtt_s)

    def snapshot(self, now: float | None = None) -> StatsSnapshot:
        now = time.monotonic() if now is None else now
        decoder = self.decoder
        with self._lock:
            marks = self._rate_marks
            marks.append((now, self.bytes_rx, self.bytes_tx, self.frames_rx))
            while len(marks) > 2 and now - marks[1][0] >= RATE_WINDOW_S:
                marks.popleft()
            first = marks[0]
            span = now - first[0]
            rx_rate = (self.bytes_rx - first[1]) / span if span > 0.05 else 0.0
            tx_rate = (self.bytes_tx - first[2]) / span if span > 0.05 else 0.0
            frame_rate = (self.frames_rx - first[3]) / span if span > 0.05 else 0.0
            rtts = list(self._rtts)
        total = self.frames_rx + self.lost
        return StatsSnapshot(
            frames_rx=self.frames_rx, frames_tx=self.frames_tx, lost=self.lost,
            duplicates=self.duplicates, loss_pct=100.0 * self.lost / total if total else 0.0,
            crc_errors=decoder.dropped["crc"], bad_frames=decoder.frames_dropped,
            bad_bytes=decoder.bytes_dropped, bytes_rx=self.bytes_rx, bytes_tx=self.bytes_tx,
            rx_bytes_per_s=rx_rate, tx_bytes_per_s=tx_rate, rx_frames_per_s=frame_rate,
            rtt_last_s=rtts[-1] if rtts else None,
            rtt_median_s=statistics.median(rtts) if rtts else None,
            retries=self.retries, timeouts=self.timeouts, reconnects=self.reconnects,
            reboots=self.reboots)
