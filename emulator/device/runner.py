"""The emulator's event loop: serves a Board over a transport on a simulation clock, with faults.

One thread (`BoardRunner.serve`) owns the Board. Each turn it waits for host bytes (never longer
than the next due tick, telemetry frame, heartbeat or paced byte), feeds them to the board, runs
the control ticks that are due, applies the link faults, and writes what the board sent, paced
like a UART when a baud rate is given (10 bits per byte). The clock:

- `speed` X: board time runs X times wall time. When the robot cannot keep up, simulated time
  slows down (the lag is dropped and counted in DIAGNOSTICS ticks_overrun) instead of skipping
  physics.
- `fast`: while the robot is busy (a run, a calibration) ticks run back to back, the link served
  every few milliseconds; while it is idle time runs at speed 1 (no CPU is burnt waiting).
  Telemetry then follows the wall clock (at most telemetry_rate_hz frames per wall second).

Heartbeats go out twice per wall-clock second whatever the speed (the link's liveness is a
wall-clock matter). Other threads control the runner through `call()` (unplug, replug, reboot).
"""
from __future__ import annotations

import queue
import threading
import time
from collections import deque

from emulator.device.board import DROPPABLE_TYPES, Board
from emulator.device.faults import FaultInjector, FaultSpec

HEARTBEAT_PERIOD_S = 0.5
SLICE_S = 0.004                 # the most simulation work between two looks at the link
MAX_WAIT_S = 0.05
TX_SOFT_LIMIT_BYTES = 2048      # beyond this backlog, telemetry and heartbeats are skipped
TX_HARD_LIMIT_BYTES = 256 * 1024  # beyond this (nobody reads), the backlog is thrown away
FAST_BACKPRESSURE_BYTES = 8192  # --fast pauses the robot while this much waits to be sent
MAX_LAG_MS = 200.0              # behind real time by more than this: slow simulated time down
UART_FIFO_BYTES = 64            # the most bytes a paced UART sends in one burst


class BoardRunner:
    def __init__(self, board: Board, transport, speed: float = 1.0, fast: bool = False,
                 baud: int | None = None, faults: FaultSpec | None = None, seed: int = 0,
                 on_replug=None) -> None:
        if not fast and not speed > 0:
            raise ValueError(f"speed must be positive, got {speed!r}")
        self.board = board
        self.transport = transport
        self.speed = 1.0 if fast else float(speed)
        self.fast = fast
        self.baud = baud
        self.faults = faults or FaultSpec()
        self.injector = FaultInjector(self.faults, seed)
        board.skip_first_ack = board.skip_first_ack or self.faults.skip_first_ack
        board.telemetry_on_board_clock = not fast
        self.on_replug = on_replug
        self._tx = bytearray()
        self._delayed: deque[tuple[float, bytes]] = deque()
        self._calls: queue.SimpleQueue = queue.SimpleQueue()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._tokens = float(UART_FIFO_BYTES)
        self._last_pace = time.monotonic()
        self.started_s = time.monotonic()
        self.frames_silenced = 0
        self.unplugged = False
        self.reboots = 0
        self.error: BaseException | None = None

    # -- control from other threads -------------------------------------------------------------
    def start(self) -> "BoardRunner":
        self._thread = threading.Thread(target=self.serve, name="emulator-board", daemon=True)
        self._thread.start()
        return self

    def stop(self, timeout_s: float = 5.0) -> None:
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout_s)

    def call(self, function, wait_s: float | None = 5.0):
        """Run `function(runner)` in the loop thread; wait for and return its result."""
        if self._thread is None or not self._thread.is_alive():
            return function(self)
        done = threading.Event()
        box = {}

        def job():
            try:
                box["value"] = function(self)
            except BaseException as error:   # handed back to the caller
                box["error"] = error
            done.set()
        self._calls.put(job)
        if wait_s is not None and not done.wait(wait_s):
            raise TimeoutError("the emulator loop did not answer")
        if "error" in box:
            raise box["error"]
        return box.get("value")

    def swap_robot(self, robot, maze_name: str) -> None:
        """Put another robot (in another maze) on the board and reboot it, in one step of the
        loop thread, so that no tick runs the new robot with the old maze's parameters."""
        def swap(runner) -> None:
            runner.board.robot = robot
            runner.board.maze_name = maze_name
            runner._reboot()
        self.call(swap)

    def unplug(self) -> None:
        """The port vanishes (the USB cable is pulled); the robot keeps running on its battery."""
        self.call(lambda runner: runner._unplug())

    def replug(self) -> None:
        """The port comes back (a new pty node; the --link symlink is re-pointed)."""
        self.call(lambda runner: runner._replug())

    def reboot(self) -> None:
        self.call(lambda runner: runner._reboot())

    # -- the loop -----------------------------------------------------------------------------
    def serve(self) -> None:
        try:
            self._serve()
        except BaseException as error:
            self.error = error
            raise

    def _serve(self) -> None:
        board = self.board
        now = time.monotonic()
        self.started_s = now
        self._rebase(now)
        next_heartbeat_s = now
        next_telemetry_s = now
        next_reboot_s = self._first_reboot_s(now)
        next_unplug_s = now + self.faults.unplug_every_s if self.faults.unplug_every_s else None
        replug_at_s = None
        while not self._stop.is_set():
            now = time.monotonic()
            elapsed_s = now - self.started_s
            while not self._calls.empty():
                self._calls.get_nowait()()
            if next_reboot_s is not None and now >= next_reboot_s:
                self._reboot()
                next_reboot_s = now + self.faults.reboot_every_s if self.faults.reboot_every_s \
                    else None
            if next_unplug_s is not None and now >= next_unplug_s and not self.unplugged:
                self._unplug()
                replug_at_s = now + self.faults.unplug_down_s
                next_unplug_s = now + self.faults.unplug_every_s
            if replug_at_s is not None and now >= replug_at_s:
                self._replug()
                replug_at_s = None
            if self.transport.take_opened():
                self._tx.clear()
                self._delayed.clear()
                board.port_opened()
            if now >= next_heartbeat_s:
                board.heartbeat()
                next_heartbeat_s = max(next_heartbeat_s + HEARTBEAT_PERIOD_S, now)
            if self.fast:
                rate_hz = board.params["telemetry_rate_hz"]
                if rate_hz > 0 and now >= next_telemetry_s:
                    board.send_telemetry()
                    next_telemetry_s = max(next_telemetry_s + 1.0 / rate_hz, now)
            self._simulate(now)
            self._collect(time.monotonic(), elapsed_s)
            self._flush(time.monotonic())
            timeout_s = self._wait_s(time.monotonic(), next_heartbeat_s,
                                     next_telemetry_s if self.fast else None)
            data = self.transport.poll(timeout_s)
            if data:
                board.receive(self.injector.incoming(data, time.monotonic() - self.started_s))

    def _first_reboot_s(self, now: float) -> float | None:
        if self.faults.reboot_at_s is not None:
            return now + self.faults.reboot_at_s
        if self.faults.reboot_every_s is not None:
            return now + self.faults.reboot_every_s
        return None

    # -- clock --------------------------------------------------------------------------------
    def _rebase(self, now: float) -> None:
        self._base_wall_s = now
        self._base_board_ms = self.board.uptime_ms

    def board_ms_at(self, now: float) -> float:
        return self._base_board_ms + (now - self._base_wall_s) * 1000.0 * self.speed

    def _simulate(self, now: float) -> None:
        board = self.board
        deadline = now + SLICE_S
        if self.fast and board.busy:
            while board.busy and time.monotonic() < deadline and \
                    len(self._tx) <= FAST_BACKPRESSURE_BYTES:
                board.run_until(board.next_due_ms())
            self._rebase(time.monotonic())
            return
        target_ms = self.board_ms_at(now)
        while board.next_due_ms() <= target_ms and time.monotonic() < deadline:
            board.run_until(board.next_due_ms())
        lag_ms = target_ms - board.next_due_ms()
        if lag_ms > MAX_LAG_MS * self.speed:        # cannot keep up: simulated time slows down
            board.ticks_overrun += int(lag_ms // max(board.robot.period_ms, 1))
            self._base_board_ms -= lag_ms
        elif board.next_due_ms() > target_ms:
            board.run_until(target_ms)

    # -- output -------------------------------------------------------------------------------
    def _collect(self, now: float, elapsed_s: float) -> None:
        board = self.board
        if not board.output_pending:
            return
        frames = board.take_output(allow_droppable=len(self._tx) < TX_SOFT_LIMIT_BYTES)
        silent = self.faults.silent_at(elapsed_s) or self.unplugged
        delay_s = self.faults.delay_ms / 1000.0 if self.faults.active("delay", elapsed_s) else 0.0
        for type_id, frame in frames:
            if silent:
                self.frames_silenced += 1
                continue
            frame = self.injector.outgoing(frame, elapsed_s)
            if frame is None:
                continue
            if delay_s:
                self._delayed.append((now + delay_s, frame))
            else:
                self._tx += frame
        if len(self._tx) > TX_HARD_LIMIT_BYTES:
            board.tx_frames_dropped += self._tx.count(0) // 2
            self._tx.clear()

    def _flush(self, now: float) -> None:
        while self._delayed and self._delayed[0][0] <= now:
            self._tx += self._delayed.popleft()[1]
        if not self._tx or self.unplugged:
            return
        limit = len(self._tx)
        if self.baud:
            self._tokens = min(UART_FIFO_BYTES, self._tokens + (now - self._last_pace) *
                               self.baud / 10.0)
            self._last_pace = now
            limit = min(limit, int(self._tokens))
            if limit <= 0:
                return
        written = self.transport.write(bytes(self._tx[:limit]))
        if written:
            del self._tx[:written]
            if self.baud:
                self._tokens -= written

    def _wait_s(self, now: float, next_heartbeat_s: float, next_telemetry_s: float | None) -> float:
        board = self.board
        if board.output_pending or (self.fast and board.busy and
                                    len(self._tx) <= FAST_BACKPRESSURE_BYTES):
            return 0.0
        wake_s = min(next_heartbeat_s, now + MAX_WAIT_S)
        if next_telemetry_s is not None and board.params["telemetry_rate_hz"] > 0:
            wake_s = min(wake_s, next_telemetry_s)
        due_ms = board.next_due_ms()
        if due_ms != float("inf"):
            wake_s = min(wake_s, self._base_wall_s + (due_ms - self._base_board_ms) /
                         (1000.0 * self.speed))
        if self._delayed:
            wake_s = min(wake_s, self._delayed[0][0])
        if self._tx and not self.unplugged:
            if self.baud:
                need = min(len(self._tx), UART_FIFO_BYTES) - self._tokens
                wake_s = min(wake_s, now + max(need, 1) * 10.0 / self.baud)
            else:
                wake_s = min(wake_s, now + 0.001)   # the reader is slow: try again soon
        return max(0.0, wake_s - now)

    # -- faults -------------------------------------------------------------------------------
    def _reboot(self) -> None:
        self.reboots += 1
        self._tx.clear()
        self._delayed.clear()
        self.board.reboot()
        self._rebase(time.monotonic())

    def _unplug(self) -> None:
        if self.unplugged:
            return
        self.unplugged = True
        self._tx.clear()
        self._delayed.clear()
        self.transport.unplug()

    def _replug(self) -> None:
        if not self.unplugged:
            return
        self.transport.replug()
        self.unplugged = False
        if self.on_replug is not None:
            self.on_replug(self.transport)
