"""The board client: the API the CLI, the TUI, the HIL loop and the tests use to drive a board.

`BoardClient(link)` sends requests and waits for their ACK (matched by type and sequence
number), resends a request with the SAME sequence number when no ACK comes (the board
deduplicates by (type, seq), so a retried command runs exactly once), extends the wait while
IN_PROGRESS ACKs arrive (reporting their progress), and raises an error that says what
happened. On top: the commands, the parameters (`client.params`), calibration sampling, map
download, ping, subscriptions and statistics.
"""
from __future__ import annotations

import itertools
import random
import threading
import time
from typing import Callable

from protocol import (
    Ack, Calibration, Command, Diagnostics, MapChunk, MapRequest, Pong, Ping, enum_value,
)
from protocol.schema import ENUM_BY_NAME
from groundstation.link.errors import BoardRefused, LinkError, RequestTimeout
from groundstation.link.params import Params

REQUEST_TIMEOUT_S = 0.3      # per try, restarted by every IN_PROGRESS ACK or collected reply
REQUEST_RETRIES = 3          # resends after the first try
PING_TIMEOUT_S = 0.5

RESULT = ENUM_BY_NAME["Result"]
OK = RESULT.value("OK")
IN_PROGRESS = RESULT.value("IN_PROGRESS")
GOAL_TARGET = 255            # START_EXPLORE arg_b/arg_c: the maze's goal area


def result_text(ack) -> str:
    """'OUT_OF_RANGE (a value is outside its range ...)' for an ACK."""
    for name, value, doc in RESULT.members:
        if value == ack.result:
            return f"{name} ({doc})" if doc else name
    return RESULT.name_of(ack.result)


class _Pending:
    __slots__ = ("event", "answered", "ack", "first_ack", "last_activity", "on_progress",
                 "progress_pct", "on_done")

    def __init__(self, on_progress: Callable | None) -> None:
        self.event = threading.Event()          # the final ACK came
        self.answered = threading.Event()       # any ACK came (IN_PROGRESS included)
        self.ack = None
        self.first_ack = None
        self.last_activity = time.monotonic()
        self.on_progress = on_progress
        self.progress_pct = 0
        self.on_done: Callable | None = None


class Operation:
    """A long command the board accepted (IN_PROGRESS) and is still running: an exploration,
    a return, a speed run. `wait()` blocks until its final ACK."""

    def __init__(self, client: "BoardClient", message, key, pending: _Pending) -> None:
        self._client = client
        self.message = message
        self.key = key
        self._pending = pending

    @property
    def done(self) -> bool:
        return self._pending.event.is_set()

    @property
    def progress_pct(self) -> int:
        return self._pending.progress_pct

    @property
    def ack(self):
        """The final ACK once done, else the IN_PROGRESS one."""
        return self._pending.ack or self._pending.first_ack

    def wait(self, timeout_s: float | None = None, check: bool = True):
        """The final ACK; RequestTimeout after `timeout_s`; BoardRefused (with `check`) when the
        command ended with another Result than OK (FAILED after a STOP, for instance)."""
        if not self._pending.event.wait(timeout_s):
            raise RequestTimeout(f"{describe(self.message)} still running after {timeout_s} s "
                                 f"({self.progress_pct}%)")
        ack = self._pending.ack
        if check and ack.result != OK:
            raise BoardRefused(f"{describe(self.message)} ended with {result_text(ack)}", ack)
        return ack

    def cancel(self) -> None:
        """Stop following it (the board carries on; send stop() to stop the robot)."""
        self._client._forget(self.key)


class BoardClient:
    """Requests, commands, parameters and data from one board over a `Link`."""

    def __init__(self, link, *, timeout_s: float = REQUEST_TIMEOUT_S,
                 retries: int = REQUEST_RETRIES) -> None:
        self.link = link
        self.timeout_s = timeout_s
        self.retries = retries
        self.params = Params(self)
        self._pending: dict[tuple[int, int], _Pending] = {}
        self._pending_lock = threading.Lock()
        self._last_request_key: tuple[int, int] | None = None
        self._pings: dict[int, threading.Event] = {}
        self._nonces = itertools.count(random.randrange(1, 1 << 31))
        self._subscriptions = [link.subscribe(Ack, self._on_ack),
                               link.subscribe(Pong, self._on_pong)]

    # -- what the TUI reads --------------------------------------------------------------------

    @property
    def hello(self):
        return self.link.hello

    @property
    def state(self):
        return self.link.state

    def stats(self):
        """A StatsSnapshot (frames, lost, loss %, CRC errors, bad bytes, bytes/s, RTT...)."""
        return self.link.stats.snapshot()

    def subscribe(self, kind, callback: Callable):
        return self.link.subscribe(kind, callback)

    def subscribe_queue(self, kind, maxsize: int = 10000):
        return self.link.subscribe_queue(kind, maxsize)

    def close(self) -> None:
        """Stop listening (the link itself is closed by its owner)."""
        for subscription in self._subscriptions:
            subscription.cancel()

    # -- requests ------------------------------------------------------------------------------

    def request(self, message, timeout_s: float | None = None, retries: int | None = None, *,
                on_progress: Callable[[int], None] | None = None, check: bool = True):
        """Send an acked request and return its final ACK.

        Waits `timeout_s` per try (restarted by each IN_PROGRESS ACK, whose progress_pct goes to
        `on_progress`), resends with the same sequence number up to `retries` times, then raises
        RequestTimeout. With `check`, a final Result other than OK raises BoardRefused.
        """
        ack, _ = self.exchange(message, timeout_s, retries, on_progress=on_progress, check=check)
        return ack

    def start(self, message, timeout_s: float | None = None, retries: int | None = None, *,
              on_progress: Callable[[int], None] | None = None,
              on_done: Callable | None = None, check: bool = True) -> Operation:
        """Send a long command and return as soon as the board accepts it (its first ACK), with
        retries like request. Returns an Operation; `on_progress(pct)` follows IN_PROGRESS ACKs
        and `on_done(final_ack)` is called on the reader thread when it ends."""
        return self.exchange(message, timeout_s, retries, on_progress=on_progress, check=check,
                             accept_in_progress=True, on_done=on_done)

    def _forget(self, key) -> None:
        with self._pending_lock:
            self._pending.pop(key, None)

    def exchange(self, message, timeout_s: float | None = None, retries: int | None = None, *,
                 collect=None, on_progress: Callable[[int], None] | None = None,
                 check: bool = True, accept_in_progress: bool = False,
                 on_done: Callable | None = None):
        """Like request, also collecting the replies of class `collect` that arrive until the
        final ACK (each one restarts the timeout). Returns (ack, replies); with
        `accept_in_progress` returns an Operation as soon as any ACK came."""
        timeout_s = self.timeout_s if timeout_s is None else timeout_s
        retries = self.retries if retries is None else retries
        type_id = message.TYPE_ID
        seq = self._new_seq(type_id)
        key = (type_id, seq)
        pending = _Pending(on_progress)
        pending.on_done = on_done
        replies: list = []
        subscription = None
        if collect is not None:
            def keep(reply, pending=pending):
                replies.append(reply)
                pending.last_activity = time.monotonic()
            subscription = self.link.subscribe(collect, keep)
        with self._pending_lock:
            self._pending[key] = pending
        stats = self.link.stats
        try:
            for attempt in range(1 + retries):
                if attempt:
                    stats.retries += 1
                sent_at = time.monotonic()
                pending.last_activity = sent_at
                self.link.send(message, seq=seq)
                done = pending.answered if accept_in_progress else pending.event
                while True:
                    remaining = pending.last_activity + timeout_s - time.monotonic()
                    if remaining <= 0:
                        break
                    if done.wait(remaining):
                        break
                if done.is_set():
                    if attempt == 0 and not pending.progress_pct and collect is None:
                        stats.add_rtt(time.monotonic() - sent_at)
                    break
            else:
                stats.timeouts += 1
                raise RequestTimeout(
                    f"no ACK for {message.SCHEMA.name} (seq {seq}) after {1 + retries} tries of "
                    f"{timeout_s:.2f} s; the link is {self.link.state.value}"
                    + (f" ({self.link.last_problem})" if self.link.last_problem
                       and not self.link.connected else ""))
        except BaseException:
            self._forget(key)
            raise
        finally:
            if subscription is not None:
                subscription.cancel()
        if accept_in_progress and not pending.event.is_set():
            return Operation(self, message, key, pending)     # running; _on_ack finishes it
        self._forget(key)
        ack = pending.ack
        if check and ack.result != OK:
            raise BoardRefused(f"the board refused {describe(message)}: {result_text(ack)}"
                               + (f", detail {ack.detail}" if ack.detail >= 0 else ""), ack)
        if accept_in_progress:
            return Operation(self, message, key, pending)
        return ack, replies

    def _new_seq(self, type_id: int) -> int:
        # Never reuse the last request's (type, seq): the board would take it for a retry; nor
        # that of a request still waiting (a run): its final ACK would answer the new one.
        seq = self.link.allocate_seq()
        while (type_id, seq) == self._last_request_key or (type_id, seq) in self._pending:
            seq = self.link.allocate_seq()
        self._last_request_key = (type_id, seq)
        return seq

    def _on_ack(self, ack) -> None:
        key = (ack.acked_type, ack.acked_seq)
        pending = self._pending.get(key)
        if pending is None or pending.event.is_set():
            return                      # a late ACK of a request already answered
        pending.last_activity = time.monotonic()
        if pending.first_ack is None:
            pending.first_ack = ack
        pending.answered.set()
        if ack.result == IN_PROGRESS:
            pending.progress_pct = ack.progress_pct
            if pending.on_progress is not None:
                try:
                    pending.on_progress(ack.progress_pct)
                except Exception:
                    pass
            return
        pending.ack = ack
        pending.event.set()
        if pending.on_done is not None:
            self._forget(key)
            try:
                pending.on_done(ack)
            except Exception:
                pass

    # -- ping ----------------------------------------------------------------------------------

    def ping(self, timeout_s: float = PING_TIMEOUT_S) -> float:
        """One PING/PONG round trip; returns it in seconds (also kept in the stats)."""
        nonce = next(self._nonces) & 0xFFFFFFFF
        event = threading.Event()
        self._pings[nonce] = event
        try:
            start = time.perf_counter()
            self.link.send(Ping(nonce=nonce))
            if not event.wait(timeout_s):
                self.link.stats.timeouts += 1
                raise RequestTimeout(f"no PONG within {timeout_s:.2f} s; the link is "
                                     f"{self.link.state.value}")
            rtt_s = time.perf_counter() - start
        finally:
            self._pings.pop(nonce, None)
        self.link.stats.add_rtt(rtt_s)
        return rtt_s

    def _on_pong(self, pong) -> None:
        event = self._pings.get(pong.nonce)
        if event is not None:
            event.set()

    # -- commands ------------------------------------------------------------------------------

    def command(self, name: str, arg_a: int = 0, arg_b: int = 0, arg_c: int = 0,
                arg_value: int = 0, **request_options):
        """Send COMMAND `name` (a Command enum member) and return its final ACK."""
        message = Command(command=enum_value("Command", name), arg_a=arg_a, arg_b=arg_b,
                          arg_c=arg_c, arg_value=arg_value)
        return self.request(message, **request_options)

    def long_command(self, name: str, arg_a: int = 0, arg_b: int = 0, arg_c: int = 0,
                     arg_value: int = 0, **start_options) -> Operation:
        """Start a long COMMAND (a run); returns its Operation once the board accepted it."""
        message = Command(command=enum_value("Command", name), arg_a=arg_a, arg_b=arg_b,
                          arg_c=arg_c, arg_value=arg_value)
        return self.start(message, **start_options)

    def explore(self, algorithm: str = "floodfill", target: tuple[int, int] | None = None,
                **start_options) -> Operation:
        """Start an exploration with FLOODFILL or DFS towards `target` (None = the maze goal);
        returns its Operation (`.wait()` until the run ends, `.progress_pct`)."""
        try:
            code = enum_value("Algorithm", algorithm.upper())
        except KeyError:
            raise LinkError(f"unknown algorithm {algorithm!r}; choose floodfill or dfs") from None
        x, y = (GOAL_TARGET, GOAL_TARGET) if target is None else target
        for label, value in (("x", x), ("y", y)):
            if not 0 <= value <= 255:
                raise LinkError(f"target {label} = {value} is outside 0..255")
        return self.long_command("START_EXPLORE", code, x, y, **start_options)

    def stop(self):
        return self.command("STOP")

    def estop(self):
        """Emergency stop: one try with a short timeout first, then retries (it must get there)."""
        return self.command("ESTOP", timeout_s=min(self.timeout_s, 0.1), retries=5)

    def return_to_start(self, **start_options) -> Operation:
        return self.long_command("RETURN_TO_START", **start_options)

    def speed_run(self, **start_options) -> Operation:
        return self.long_command("SPEED_RUN", **start_options)

    def reset_maze(self):
        return self.command("RESET_MAZE")

    def set_telemetry_rate(self, rate_hz: int):
        if not 0 <= rate_hz <= 1000:
            raise LinkError(f"telemetry rate {rate_hz} Hz is outside 0..1000")
        return self.command("SET_TELEMETRY_RATE", arg_value=int(rate_hz))

    def set_mode(self, mode: str | int):
        """BoardMode NORMAL or HIL."""
        code = mode if isinstance(mode, int) else enum_value("BoardMode", mode.upper())
        return self.command("SET_MODE", code)

    def set_pose(self, x: int, y: int, heading: str | int):
        code = heading if isinstance(heading, int) else enum_value("Heading", heading.upper())
        return self.command("SET_POSE", x, y, code)

    def calibrate(self, samples: int = 10, *, bench_distance_mm: int = 0,
                  on_progress: Callable[[int], None] | None = None,
                  timeout_s: float = 1.0) -> list:
        """Stream `samples` CALIBRATION frames (every IR sensor) and return them in order.

        `bench_distance_mm` (emulator only) puts a target that far in front of every sensor."""
        if not 1 <= samples <= 255:
            raise LinkError(f"calibration samples {samples} is outside 1..255")
        message = Command(command=enum_value("Command", "CALIBRATE_SAMPLE"),
                          arg_b=bench_distance_mm, arg_value=samples)
        _, replies = self.exchange(message, timeout_s, collect=Calibration, on_progress=on_progress)
        by_index = {sample.sample_index: sample for sample in replies}
        return [by_index[i] for i in sorted(by_index)]

    def diagnostics(self, timeout_s: float = 1.0):
        """Ask for one DIAGNOSTICS frame and return it."""
        message = Command(command=enum_value("Command", "REQUEST_DIAGNOSTICS"))
        _, replies = self.exchange(message, timeout_s, collect=Diagnostics)
        if not replies:
            raise RequestTimeout("the board acknowledged REQUEST_DIAGNOSTICS but sent no "
                                 "DIAGNOSTICS frame")
        return replies[-1]

    # -- maps ----------------------------------------------------------------------------------

    def download_map(self, kind: str | int = "WALLS") -> bytes:
        """The whole map of `kind` (WALLS, FLOOD, VISITED): one byte per cell, y * width + x."""
        return self.download_map_sized(kind)[2]

    def download_map_sized(self, kind: str | int = "WALLS") -> tuple[int, int, bytes]:
        """(width, height, cells) of a map; missing chunks are asked for again."""
        code = kind if isinstance(kind, int) else enum_value("MapKind", kind.upper())
        _, chunks = self.exchange(MapRequest(kind=code, offset=0, count=0), 1.0, collect=MapChunk)
        chunks = [c for c in chunks if c.kind == code]
        if not chunks:
            raise RequestTimeout(f"the board acknowledged MAP_REQUEST {kind} but sent no MAP_CHUNK")
        width, height = chunks[0].width, chunks[0].height
        cells: list[int | None] = [None] * (width * height)
        for attempt in range(1 + self.retries):
            for chunk in chunks:
                end = min(len(cells), chunk.offset + chunk.count)
                cells[chunk.offset:end] = chunk.data[:end - chunk.offset]
            missing = [i for i, value in enumerate(cells) if value is None]
            if not missing:
                return width, height, bytes(cells)
            first, last = missing[0], missing[-1]
            _, chunks = self.exchange(MapRequest(kind=code, offset=first, count=last - first + 1),
                                      1.0, collect=MapChunk)
            chunks = [c for c in chunks if c.kind == code]
        raise RequestTimeout(f"map {kind}: cells {missing[0]}..{missing[-1]} never arrived")


def describe(message) -> str:
    """'COMMAND SPEED_RUN' or 'PARAM_SET' for error messages."""
    name = message.SCHEMA.name
    if name == "COMMAND":
        return f"COMMAND {ENUM_BY_NAME['Command'].name_of(message.command)}"
    return name
