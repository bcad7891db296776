"""The live serial link to a board: one port, one reader thread, the handshake and the link state.

`Link(port).open()` opens the port (any pyserial path or URL), waits for the board's HELLO
(the Nano resets when the port opens, so never a fixed sleep), checks the protocol version and
schema hash, and returns the HELLO. Then:

- a reader thread does blocking reads with a timeout and feeds the shared `Receiver`
  (decoder, stats, taps such as the recorder, subscribers);
- a heartbeat thread sends HEARTBEAT at 2 Hz and declares the link LOST after 1.5 s without a
  valid frame;
- when the port fails (unplugged, the emulator's pty went away) the reader thread reopens it by
  itself: a USB board is found again by VID:PID and serial number, a pty or URL by its path;
- a new HELLO with another boot_count, or a heartbeat uptime going backwards, is a reboot.

`send(message)` may be called from any thread; frames are written whole under a lock.
"""
from __future__ import annotations

import enum
import os
import random
import threading
import time
from typing import Callable

import serial

from protocol import PROTOCOL_VERSION, SCHEMA_HASH, Heartbeat, Hello, encode
from groundstation.link import ports
from groundstation.link.errors import LinkDown, LinkError, NoHello, VersionMismatch
from groundstation.link.receiver import Receiver
from groundstation.link.transport import is_url, open_port

HEARTBEAT_PERIOD_S = 0.5
LOSS_TIMEOUT_S = 1.5
HELLO_TIMEOUT_S = 5.0
RECONNECT_PERIOD_S = 0.5
# A board that did not reset on open (pty, URL, DTR-less wiring) answers our first heartbeat with
# HELLO; a Nano's bootloader needs about 2 s before the sketch listens, so we wait before nudging.
NUDGE_DELAY_FAST_S = 0.05
NUDGE_DELAY_USB_S = 2.5
UPTIME_BACKWARDS_MS = 1000
# Still no HELLO this long after the first nudge: ask for it with a HELLO of ours (the board
# answers a host HELLO with its own).
HELLO_REQUEST_AFTER_S = 0.5


class LinkState(str, enum.Enum):
    DISCONNECTED = "disconnected"
    OPENING = "opening"
    WAITING_HELLO = "waiting for HELLO"
    CONNECTED = "connected"
    LOST = "lost"


def version_problem(hello) -> str | None:
    """A plain sentence when the board's build does not match this ground station, else None."""
    if hello.protocol_version == PROTOCOL_VERSION and hello.schema_hash == SCHEMA_HASH:
        return None
    return (f"firmware protocol {hello.protocol_version} schema {hello.schema_hash:#010x}, this gs "
            f"expects protocol {PROTOCOL_VERSION} schema {SCHEMA_HASH:#010x}: rebuild and flash "
            f"the sketch (gs firmware build && gs firmware flash PORT)")


class Link:
    """A connection to one board over one serial port or URL."""

    def __init__(self, port: str, baud: int = 115200, *, hello_timeout_s: float = HELLO_TIMEOUT_S,
                 heartbeat_period_s: float = HEARTBEAT_PERIOD_S,
                 loss_timeout_s: float = LOSS_TIMEOUT_S, reconnect: bool = True,
                 reconnect_period_s: float = RECONNECT_PERIOD_S, check_version: bool = True,
                 dtr: bool = True) -> None:
        self.port = port
        self.baud = baud
        self.hello_timeout_s = hello_timeout_s
        self.heartbeat_period_s = heartbeat_period_s
        self.loss_timeout_s = loss_timeout_s
        self.reconnect = reconnect
        self.reconnect_period_s = reconnect_period_s
        self.check_version = check_version
        self.dtr = dtr

        self.receiver = Receiver(on_hello=self._on_hello, on_heartbeat=self._on_heartbeat,
                                 on_frames=self._on_frames)
        self.stats = self.receiver.stats
        self.hello = None                 # the last HELLO
        self.hello_frame = b""            # ... and its frame as received (for a recorder)
        self.last_heartbeat = None        # the board's last HEARTBEAT
        self.identity: ports.PortIdentity | None = None
        self.last_problem = ""            # why the link is not connected, in words

        self._state = LinkState.DISCONNECTED
        self._state_lock = threading.RLock()
        self._state_listeners: tuple[Callable, ...] = ()
        self._reboot_listeners: tuple[Callable, ...] = ()
        self._conn: serial.SerialBase | None = None
        self._write_lock = threading.Lock()
        # A random start: a board still finishing a request of an earlier session (a run's final
        # ACK) is then unlikely to answer a new request that happens to have the same number.
        self._tx_seq = random.randrange(256)
        self._stop = threading.Event()
        self._hello_event = threading.Event()
        self._version_error: VersionMismatch | None = None
        self._threads: list[threading.Thread] = []
        self._last_rx = 0.0
        self._opened_at = 0.0
        self._nudge_delay_s = NUDGE_DELAY_FAST_S
        self._started_at = time.monotonic()

    # -- subscribers and listeners -------------------------------------------------------------

    def subscribe(self, kind, callback: Callable):
        """Call `callback(message)` on the reader thread for each received message of `kind`
        (a message class such as protocol.Telemetry, a name, or 'all'). Returns a Subscription."""
        return self.receiver.dispatcher.subscribe(kind, callback)

    def subscribe_queue(self, kind, maxsize: int = 10000):
        """Like subscribe, into `subscription.queue` (newest kept when full)."""
        return self.receiver.dispatcher.subscribe_queue(kind, maxsize)

    def add_state_listener(self, callback: Callable) -> Callable:
        """`callback(old_state, new_state, reason)` on every state change; returns a remover."""
        self._state_listeners += (callback,)
        return lambda: self._remove_listener("_state_listeners", callback)

    def add_reboot_listener(self, callback: Callable) -> Callable:
        """`callback(old_hello, new_hello, reason)` when the board rebooted; returns a remover."""
        self._reboot_listeners += (callback,)
        return lambda: self._remove_listener("_reboot_listeners", callback)

    def _remove_listener(self, attribute: str, callback: Callable) -> None:
        setattr(self, attribute, tuple(c for c in getattr(self, attribute) if c is not callback))

    def add_tap(self, tap) -> None:
        """A recorder: gets on_rx_bytes / on_rx_frame / on_tx_frame(t_ns, bytes)."""
        self.receiver.add_tap(tap)

    def remove_tap(self, tap) -> None:
        self.receiver.remove_tap(tap)

    @property
    def state(self) -> LinkState:
        return self._state

    @property
    def connected(self) -> bool:
        return self._state is LinkState.CONNECTED

    @property
    def in_process_emulator(self):
        """The emulator behind an `emu://` port (emulator.device.protocol_emu runs it in this
        process), None for any other port: what lets the TUI switch its maze."""
        return getattr(self._conn, "emulator", None)

    def _set_state(self, new: LinkState, reason: str = "") -> None:
        with self._state_lock:
            old = self._state
            if old is new:
                return
            self._state = new
            if new is not LinkState.CONNECTED and reason:
                self.last_problem = reason
        for listener in self._state_listeners:
            try:
                listener(old, new, reason)
            except Exception:  # a listener's bug must not stop the link
                pass

    # -- opening and closing -------------------------------------------------------------------

    def open(self, wait: bool = True):
        """Open the port and (with `wait`) wait for HELLO; returns the HELLO (or None).

        Raises PortNotFound / PortPermissionDenied / PortBusy / PortOpenFailed, NoHello after
        hello_timeout_s, VersionMismatch for stale firmware. On an error nothing is left running.
        """
        if self._threads:
            raise LinkError("link already open")
        self._stop.clear()
        self._set_state(LinkState.OPENING, f"opening {self.port}")
        try:
            self._open_connection(self.port)
        except LinkError as error:
            self._set_state(LinkState.DISCONNECTED, str(error))
            raise
        if not is_url(self.port):
            self.identity = ports.identify(self.port)
        self._threads = [threading.Thread(target=self._read_loop, name=f"link-reader {self.port}",
                                          daemon=True),
                         threading.Thread(target=self._heartbeat_loop,
                                          name=f"link-heartbeat {self.port}", daemon=True)]
        for thread in self._threads:
            thread.start()
        if not wait:
            return None
        return self.wait_connected(self.hello_timeout_s, close_on_failure=True)

    def wait_connected(self, timeout_s: float, close_on_failure: bool = False):
        """Wait until a HELLO has been accepted; returns it. Raises NoHello / VersionMismatch."""
        deadline = time.monotonic() + timeout_s
        while not self._hello_event.wait(0.05):
            if self._version_error or time.monotonic() >= deadline:
                break
        error = self._version_error
        if error is None and not self._hello_event.is_set():
            received = self.stats.bytes_rx
            heard = (f"received {received} bytes but no valid frame (a wrong baud rate looks like "
                     f"this)" if received else "received nothing")
            error = NoHello(f"no HELLO from {self.port} within {timeout_s:.1f} s ({heard}): is the "
                            f"micromouse sketch flashed (gs firmware flash PORT), is the baud right "
                            f"(gs uses {self.baud}), is another program holding the port?")
        if error is not None:
            if close_on_failure:
                self.close()
            raise error
        return self.hello

    def _open_connection(self, path: str) -> None:
        connection = open_port(path, self.baud, dtr=self.dtr)
        real = os.path.realpath(path) if not is_url(path) else path
        fast = is_url(path) or real.startswith("/dev/pts/") or real.startswith("/dev/pty")
        self._nudge_delay_s = NUDGE_DELAY_FAST_S if fast else NUDGE_DELAY_USB_S
        self.receiver.end_partial_frame()
        self.stats.restart_sequence()
        self._hello_event.clear()
        self._opened_at = time.monotonic()
        with self._write_lock:
            self._conn = connection
        self._set_state(LinkState.WAITING_HELLO, f"waiting for HELLO on {path}")

    def close(self) -> None:
        """Stop the threads and close the port; the state becomes DISCONNECTED."""
        self._stop.set()
        connection = self._conn
        if connection is not None and hasattr(connection, "cancel_read"):
            try:
                connection.cancel_read()
            except Exception:
                pass
        for thread in self._threads:
            if thread is not threading.current_thread():
                thread.join(timeout=2.0)
        self._threads = []
        self._drop_connection()
        self._set_state(LinkState.DISCONNECTED, "closed")

    def _drop_connection(self) -> None:
        with self._write_lock:
            connection, self._conn = self._conn, None
        if connection is not None:
            try:
                connection.close()
            except Exception:
                pass

    def __enter__(self) -> "Link":
        if not self._threads:
            self.open()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- sending -------------------------------------------------------------------------------

    def allocate_seq(self) -> int:
        """Take the next host sequence number (for a request that may be resent with it)."""
        with self._write_lock:
            seq = self._tx_seq
            self._tx_seq = (seq + 1) & 0xFF
        return seq

    def send(self, message, seq: int | None = None) -> int:
        """Encode and write one frame; returns its sequence number. `seq` resends with a given
        number (retries). Raises LinkDown when the port is not open or the write fails."""
        with self._write_lock:
            connection = self._conn
            if connection is None:
                raise LinkDown(f"cannot send {type(message).__name__}: the link to {self.port} "
                               f"is {self._state.value} ({self.last_problem})")
            if seq is None:
                seq = self._tx_seq
                self._tx_seq = (seq + 1) & 0xFF
            frame = encode(message, seq)
            try:
                connection.write(frame)
            except (serial.SerialException, OSError) as error:
                raise LinkDown(f"writing to {self.port} failed: {error}") from None
        self.stats.count_tx(len(frame))
        taps = self.receiver.taps
        if taps:
            now_ns = time.time_ns()
            for tap in taps:
                tap.on_tx_frame(now_ns, frame[1:-1])
        return seq

    # -- receiving -----------------------------------------------------------------------------

    def _read_loop(self) -> None:
        while not self._stop.is_set():
            connection = self._conn
            if connection is None:
                if not self.reconnect or self._version_error:
                    return
                if self._stop.wait(self.reconnect_period_s):
                    return
                self._try_reopen()
                continue
            try:
                data = connection.read(1)
                if data:
                    waiting = connection.in_waiting
                    if waiting:
                        data += connection.read(waiting)
            except (serial.SerialException, OSError, TypeError, AttributeError) as error:
                # TypeError/AttributeError: pyserial's posix read after close() from another thread
                if self._stop.is_set():
                    return
                self._port_failed(error)
                continue
            if data:
                self.receiver.feed(data, time.time_ns() if self.receiver.taps else 0)

    def _port_failed(self, error: Exception) -> None:
        self._drop_connection()
        self._hello_event.clear()
        self._set_state(LinkState.LOST, f"{self.port} failed: {error}; "
                                        + ("reconnecting" if self.reconnect else "not reconnecting"))

    def _try_reopen(self) -> None:
        path = self.port
        if self.identity is not None:
            found = ports.find_again(self.identity)
            if found is None:
                self.last_problem = f"waiting for {self.identity.describe()} to come back"
                return
            path = found
        try:
            self._open_connection(path)
        except LinkError as error:
            self.last_problem = str(error)
            return
        self.port = path
        self.stats.reconnects += 1

    def _on_frames(self, count: int) -> None:
        self._last_rx = time.monotonic()
        if self._state is LinkState.LOST and self.hello is not None and self._hello_event.is_set():
            self._set_state(LinkState.CONNECTED, "frames again")

    def _on_hello(self, hello, frame: bytes = b"") -> None:
        problem = version_problem(hello)
        if problem and self.check_version:
            self._version_error = VersionMismatch(problem)
            self._stop.set()
            self._drop_connection()
            self._set_state(LinkState.DISCONNECTED, problem)
            return
        previous = self.hello
        self.hello, self.hello_frame = hello, frame
        self.last_heartbeat = None
        self._last_rx = time.monotonic()
        self._hello_event.set()
        if previous is not None and hello.boot_count != previous.boot_count:
            self._rebooted(previous, hello, f"boot_count {previous.boot_count} -> "
                                            f"{hello.boot_count}")
        self._set_state(LinkState.CONNECTED, "HELLO")

    def _on_heartbeat(self, heartbeat) -> None:
        previous = self.last_heartbeat
        self.last_heartbeat = heartbeat
        if previous is not None and heartbeat.uptime_ms + UPTIME_BACKWARDS_MS < previous.uptime_ms:
            self._rebooted(self.hello, self.hello, f"uptime went back from {previous.uptime_ms} ms "
                                                   f"to {heartbeat.uptime_ms} ms")

    def _rebooted(self, old_hello, new_hello, reason: str) -> None:
        self.stats.reboots += 1
        for listener in self._reboot_listeners:
            try:
                listener(old_hello, new_hello, reason)
            except Exception:
                pass

    # -- heartbeats and loss -------------------------------------------------------------------

    def _heartbeat_loop(self) -> None:
        tick_s = min(0.05, self.heartbeat_period_s / 4)
        next_beat = 0.0
        while not self._stop.wait(tick_s):
            now = time.monotonic()
            state = self._state
            if self._conn is None:
                continue
            if state is LinkState.WAITING_HELLO and now - self._opened_at < self._nudge_delay_s:
                continue
            if now >= next_beat:
                next_beat = now + self.heartbeat_period_s
                uptime_ms = int((now - self._started_at) * 1000) & 0xFFFFFFFF
                asking = state is LinkState.WAITING_HELLO and \
                    now - self._opened_at >= self._nudge_delay_s + HELLO_REQUEST_AFTER_S
                try:
                    self.send(Heartbeat(uptime_ms=uptime_ms))
                    if asking:
                        self.send(Hello(protocol_version=PROTOCOL_VERSION,
                                        schema_hash=SCHEMA_HASH))
                except LinkDown:
                    pass
            if state is LinkState.CONNECTED and now - self._last_rx > self.loss_timeout_s:
                self._hello_event.set()  # a HELLO was seen; frames may resume without a new one
                self._set_state(LinkState.LOST, f"no frame from {self.port} for "
                                                f"{now - self._last_rx:.1f} s")
