"""Replaying a recording through the same receive path as a live link, with pause, step and speed.

`ReplaySource(path)` offers what the TUI uses of a `Link` (subscribe, subscribe_queue,
add_state_listener, add_reboot_listener, state, hello, stats) and feeds the recorded bytes
through the same `Receiver` (decoder, statistics, dispatch) at the recorded pace times `speed`.
When the recording holds the raw byte stream it is replayed byte for byte, garbage included, so
even the CRC error counts come out as they were live; otherwise the recorded frames are fed.
"""
from __future__ import annotations

import math
import threading
import time
from typing import Callable

from groundstation.link.errors import LinkDown
from groundstation.link.link import LinkState
from groundstation.link.receiver import Receiver
from groundstation.link.recording import RecordingReader, RecordKind


class ReplaySource:
    def __init__(self, path, *, speed: float = 1.0, paused: bool = False) -> None:
        reader = RecordingReader(path)
        self.meta = reader.check_format()
        records = list(reader)
        self.damaged_bytes = reader.damaged_bytes
        self.truncated_bytes = reader.truncated_bytes
        use_raw = any(r.kind == RecordKind.RX_BYTES for r in records)
        wanted = RecordKind.RX_BYTES if use_raw else RecordKind.RX_FRAME
        self._items = [(r.t_ns, r.data if use_raw else b"\x00" + r.data + b"\x00")
                       for r in records if r.kind == wanted]
        self.events = [r.json() for r in records if r.kind == RecordKind.EVENT]
        self.port = str(self.meta.get("port", path))
        self.receiver = Receiver(on_hello=self._on_hello)
        self.stats = self.receiver.stats
        self.hello = None
        self.last_problem = ""
        self._state = LinkState.DISCONNECTED
        self._state_listeners: tuple[Callable, ...] = ()
        self._reboot_listeners: tuple[Callable, ...] = ()
        self._speed = speed
        self._paused = paused
        self._index = 0
        self._steps = 0
        self._cond = threading.Condition()
        self._closed = False
        self.finished = threading.Event()
        self._thread: threading.Thread | None = None
        self._anchor_wall = 0.0
        self._anchor_t_ns = self._items[0][0] if self._items else 0

    # -- what a Link offers ----------------------------------------------------------------

    def subscribe(self, kind, callback: Callable):
        return self.receiver.dispatcher.subscribe(kind, callback)

    def subscribe_queue(self, kind, maxsize: int = 10000):
        return self.receiver.dispatcher.subscribe_queue(kind, maxsize)

    def add_state_listener(self, callback: Callable) -> Callable:
        self._state_listeners += (callback,)
        return lambda: setattr(self, "_state_listeners",
                               tuple(c for c in self._state_listeners if c is not callback))

    def add_reboot_listener(self, callback: Callable) -> Callable:
        self._reboot_listeners += (callback,)
        return lambda: setattr(self, "_reboot_listeners",
                               tuple(c for c in self._reboot_listeners if c is not callback))

    @property
    def state(self) -> LinkState:
        return self._state

    @property
    def connected(self) -> bool:
        return self._state is LinkState.CONNECTED

    def send(self, message, seq: int | None = None) -> int:
        raise LinkDown(f"cannot send {type(message).__name__}: this is a replay of {self.port}")

    # -- playback control ------------------------------------------------------------------

    @property
    def duration_s(self) -> float:
        return (self._items[-1][0] - self._items[0][0]) / 1e9 if self._items else 0.0

    @property
    def position_s(self) -> float:
        if not self._items:
            return 0.0
        index = min(self._index, len(self._items) - 1)
        return (self._items[index][0] - self._items[0][0]) / 1e9

    @property
    def paused(self) -> bool:
        return self._paused

    @property
    def speed(self) -> float:
        return self._speed

    @speed.setter
    def speed(self, value: float) -> None:
        """1.0 = as recorded; 0 or inf = as fast as possible."""
        if value < 0 or math.isnan(value):
            raise ValueError(f"replay speed {value!r} must be 0 (fastest) or positive")
        with self._cond:
            self._reanchor()
            self._speed = value
            self._cond.notify_all()

    def start(self) -> "ReplaySource":
        self._set_state(LinkState.CONNECTED, f"replaying {self.port}")
        self._thread = threading.Thread(target=self._play, name="replay", daemon=True)
        self._thread.start()
        return self

    def pause(self) -> None:
        with self._cond:
            self._paused = True
            self._cond.notify_all()

    def resume(self) -> None:
        with self._cond:
            self._paused = False
            self._reanchor()
            self._cond.notify_all()

    def step(self, frames: int = 1) -> None:
        """While paused: deliver the next `frames` frames (or what is left), then pause again."""
        with self._cond:
            self._steps += frames
            self._cond.notify_all()

    def wait_finished(self, timeout_s: float | None = None) -> bool:
        return self.finished.wait(timeout_s)

    def close(self) -> None:
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2)
        self._set_state(LinkState.DISCONNECTED, "replay closed")

    def __enter__(self) -> "ReplaySource":
        return self.start() if self._thread is None else self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- the playing thread ----------------------------------------------------------------

    def _reanchor(self) -> None:
        index = min(self._index, len(self._items) - 1)
        self._anchor_t_ns = self._items[index][0] if self._items else 0
        self._anchor_wall = time.monotonic()

    def _play(self) -> None:
        with self._cond:
            self._reanchor()
        items = self._items
        while True:
            with self._cond:
                while not self._closed:
                    if self._index >= len(items):
                        break
                    if self._paused:
                        if self._steps > 0:
                            break
                        self._cond.wait()
                        continue
                    speed = self._speed
                    if speed == 0 or math.isinf(speed):
                        break
                    due = self._anchor_wall + (items[self._index][0] - self._anchor_t_ns) / 1e9 / speed
                    wait_s = due - time.monotonic()
                    if wait_s <= 0:
                        break
                    self._cond.wait(wait_s)
                if self._closed or self._index >= len(items):
                    break
                t_ns, data = items[self._index]
                self._index += 1
                stepping = self._paused
            delivered = self.receiver.feed(data, t_ns)
            if stepping and delivered:
                with self._cond:
                    self._steps = max(0, self._steps - delivered)
        self.finished.set()
        if not self._closed:
            self._set_state(LinkState.DISCONNECTED, f"end of the recording {self.port}")

    # -- link-like events ------------------------------------------------------------------

    def _on_hello(self, hello, frame: bytes = b"") -> None:
        previous, self.hello = self.hello, hello
        if previous is not None and previous.boot_count != hello.boot_count:
            self.stats.reboots += 1
            for listener in self._reboot_listeners:
                listener(previous, hello, f"boot_count {previous.boot_count} -> {hello.boot_count}")

    def _set_state(self, new: LinkState, reason: str) -> None:
        old, self._state = self._state, new
        if old is new:
            return
        for listener in self._state_listeners:
            try:
                listener(old, new, reason)
            except Exception:
                pass
