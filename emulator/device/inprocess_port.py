"""An in-process serial port: two bounded byte pipes between a host object and the emulator loop.

The emulator side has the same methods as PtyPort (poll, write, take_opened, unplug, replug); the
host side (host_read, host_write, ...) is what the `emu://` pyserial handler calls. Like a pty,
the host-bound pipe holds a bounded number of bytes: a host that does not read makes the board skip
telemetry, as a full TX buffer does on the firmware.
"""
from __future__ import annotations

import threading
import time

HOST_BOUND_CAPACITY_BYTES = 64 * 1024


class PortGone(Exception):
    """The port was unplugged (or the emulator stopped) under the host."""


class InProcessPort:
    def __init__(self, capacity_bytes: int = HOST_BOUND_CAPACITY_BYTES) -> None:
        self.capacity_bytes = capacity_bytes
        self._cond = threading.Condition()
        self._to_board = bytearray()
        self._to_host = bytearray()
        self._opened = False
        self.unplugged = False
        self.closed = False
        self.generation = 0          # incremented at every replug: a host handle from before is dead
        self.opens = 0

    # -- emulator side --------------------------------------------------------------------------
    def poll(self, timeout_s: float) -> bytes:
        with self._cond:
            if not self._to_board and timeout_s > 0:
                self._cond.wait(timeout_s)
            data = bytes(self._to_board)
            self._to_board.clear()
            return data

    def write(self, data: bytes) -> int:
        with self._cond:
            if self.unplugged or self.closed:
                return 0
            room = self.capacity_bytes - len(self._to_host)
            taken = data[:max(room, 0)]
            self._to_host += taken
            if taken:
                self._cond.notify_all()
            return len(taken)

    def take_opened(self) -> bool:
        with self._cond:
            opened, self._opened = self._opened, False
            return opened

    def unplug(self) -> None:
        with self._cond:
            self.unplugged = True
            self._to_board.clear()
            self._to_host.clear()
            self._cond.notify_all()

    def replug(self) -> None:
        with self._cond:
            self.unplugged = False
            self.generation += 1
            self._cond.notify_all()

    def shut(self) -> None:
        with self._cond:
            self.closed = True
            self._cond.notify_all()

    # -- host side ------------------------------------------------------------------------------
    def host_open(self) -> int:
        """A host opens the port (the board sends HELLO); returns the generation it holds."""
        with self._cond:
            if self.unplugged or self.closed:
                raise PortGone("the emulated board is unplugged")
            self._to_host.clear()
            self._opened = True
            self.opens += 1
            self._cond.notify_all()
            return self.generation

    def _check(self, generation: int) -> None:
        if self.closed:
            raise PortGone("the emulator stopped")
        if self.unplugged or generation != self.generation:
            raise PortGone("the emulated board was unplugged")

    def host_write(self, data: bytes, generation: int) -> int:
        with self._cond:
            self._check(generation)
            self._to_board += data
            self._cond.notify_all()
            return len(data)

    def host_read(self, size: int, timeout_s: float | None, generation: int) -> bytes:
        """Up to `size` bytes: returns once `size` are there or the timeout passed (None: wait)."""
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        with self._cond:
            while True:
                self._check(generation)
                if len(self._to_host) >= size:
                    break
                remaining = None if deadline is None else deadline - time.monotonic()
                if remaining is not None and remaining <= 0:
                    break
                self._cond.wait(remaining)
            data = bytes(self._to_host[:size])
            del self._to_host[:size]
            return data

    def host_in_waiting(self, generation: int) -> int:
        with self._cond:
            self._check(generation)
            return len(self._to_host)

    def host_reset_input(self) -> None:
        with self._cond:
            self._to_host.clear()
