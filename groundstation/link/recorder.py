"""Recording a session: timestamped raw frames (and optionally the raw byte stream) to a file.

`Recorder(path).attach(link)` taps the link: every frame received or sent, link events and, with
`raw_bytes=True`, every chunk read from the port (garbage included) become records
(groundstation/link/recording.py). A background thread appends them with os.write on an
O_APPEND file at least every FLUSH_PERIOD_S, so a crash loses at most that much, and a cut file
still replays every complete record. Nothing is ever rewritten in place.
"""
from __future__ import annotations

import os
import queue
import threading
import time
from pathlib import Path

from protocol import PROTOCOL_VERSION, SCHEMA_HASH
from groundstation.link.errors import RecordingError
from groundstation.link.recording import (
    FORMAT_NAME, FORMAT_VERSION, MAX_DATA_BYTES, RecordKind, encode_json_record, encode_record,
)

FLUSH_PERIOD_S = 0.05
FSYNC_PERIOD_S = 1.0
_STOP = object()


class Recorder:
    def __init__(self, path: str | os.PathLike, *, raw_bytes: bool = False,
                 meta: dict | None = None) -> None:
        self.path = Path(path)
        self.raw_bytes = raw_bytes
        self.records_written = 0
        self.bytes_written = 0
        self.error: OSError | None = None
        try:
            self._fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
        except OSError as error:
            raise RecordingError(f"cannot write recording {path}: {error.strerror}") from None
        self._queue: queue.SimpleQueue = queue.SimpleQueue()
        self._links: list = []
        header = {"format": FORMAT_NAME, "version": FORMAT_VERSION,
                  "protocol_version": PROTOCOL_VERSION, "schema_hash": SCHEMA_HASH,
                  "raw_bytes": raw_bytes, "started_unix_s": time.time()}
        header.update(meta or {})
        self._queue.put(encode_json_record(RecordKind.META, time.time_ns(), header))
        self._thread = threading.Thread(target=self._write_loop, name=f"recorder {self.path.name}",
                                        daemon=True)
        self._thread.start()

    # -- taps (called by the link's threads) ---------------------------------------------------

    def on_rx_bytes(self, t_ns: int, data: bytes) -> None:
        if self.raw_bytes:
            for start in range(0, len(data), MAX_DATA_BYTES):
                self._queue.put(encode_record(RecordKind.RX_BYTES, t_ns,
                                              data[start:start + MAX_DATA_BYTES]))

    def on_rx_frame(self, t_ns: int, frame: bytes) -> None:
        self._queue.put(encode_record(RecordKind.RX_FRAME, t_ns, frame))

    def on_tx_frame(self, t_ns: int, frame: bytes) -> None:
        self._queue.put(encode_record(RecordKind.TX_FRAME, t_ns, frame))

    def note(self, event: dict) -> None:
        """Record a link event (JSON object)."""
        self._queue.put(encode_json_record(RecordKind.EVENT, time.time_ns(), event))

    # -- attaching -----------------------------------------------------------------------------

    def attach(self, link) -> "Recorder":
        """Record everything `link` receives and sends, and its state changes and reboots."""
        hello_frame = getattr(link, "hello_frame", b"")
        if hello_frame:           # joined mid-session: the board's HELLO first, so a replay knows it
            self.note({"event": "attached", "hello_from_before": True})
            now_ns = time.time_ns()
            self.on_rx_bytes(now_ns, b"\x00" + hello_frame + b"\x00")
            self.on_rx_frame(now_ns, hello_frame)
        link.add_tap(self)
        removers = [
            link.add_state_listener(lambda old, new, reason: self.note(
                {"event": "state", "from": old.value, "to": new.value, "reason": reason})),
            link.add_reboot_listener(lambda old, new, reason: self.note(
                {"event": "reboot", "reason": reason})),
        ]
        self._links.append((link, removers))
        return self

    def close(self) -> None:
        """Detach, write what is queued and close the file."""
        for link, removers in self._links:
            link.remove_tap(self)
            for remove in removers:
                remove()
        self._links = []
        if self._thread.is_alive():
            self._queue.put(_STOP)
            self._thread.join(timeout=5)
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1

    def __enter__(self) -> "Recorder":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- the writer thread ---------------------------------------------------------------------

    def _write_loop(self) -> None:
        last_sync = time.monotonic()
        stopping = False
        while not stopping:
            batch = []
            try:
                item = self._queue.get(timeout=FLUSH_PERIOD_S)
                deadline = time.monotonic() + FLUSH_PERIOD_S
                while True:
                    if item is _STOP:
                        stopping = True
                        break
                    batch.append(item)
                    if len(batch) >= 4096 or time.monotonic() >= deadline:
                        break
                    item = self._queue.get_nowait()
            except queue.Empty:
                pass
            if batch:
                self._write(b"".join(batch), len(batch))
            now = time.monotonic()
            if stopping or now - last_sync >= FSYNC_PERIOD_S:
                last_sync = now
                try:
                    os.fsync(self._fd)
                except OSError:
                    pass

    def _write(self, data: bytes, count: int) -> None:
        try:
            view = memoryview(data)
            while view:
                written = os.write(self._fd, view)
                view = view[written:]
            self.records_written += count
            self.bytes_written += len(data)
        except OSError as error:     # a full disk: keep the link running, say so in `error`
            self.error = error
