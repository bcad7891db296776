"""What the TUI needs from a board: messages in, commands out.

`BoardSource` is the interface; `ClientSource` adapts a live `BoardClient` (groundstation's link),
`ReplaySource` a recording being replayed (commands are refused: a recording cannot be steered).
Subclasses call `self.deliver(message)` for every decoded message, from any thread.
"""
from __future__ import annotations

import threading
from typing import Callable


class CommandRefused(Exception):
    """A command that this source cannot carry out (e.g. during a replay)."""


class BoardSource:
    telemetry_rate_hz: float = 20.0
    true_maze = None   # emulator.maze.Maze when the true maze is known (emulator, HIL)

    def __init__(self) -> None:
        self._on_message: Callable | None = None

    def start(self, on_message: Callable) -> None:
        self._on_message = on_message

    def deliver(self, message) -> None:
        if self._on_message is not None:
            self._on_message(message)

    def close(self) -> None:
        pass

    def link_status(self) -> tuple[str, dict]:
        return "OFFLINE", {}

    def ir_thresholds_adc(self) -> tuple:
        return (None, None, None, None)

    # -- commands (refused unless a subclass carries them out) -------------------------------

    def _refuse(self, *_args, **_kwargs):
        raise CommandRefused(f"{type(self).__name__}: not connected to a board")

    explore = stop = estop = return_to_start = speed_run = reset_maze = _refuse
    set_telemetry_rate = download_map = calibrate = _refuse
    list_params = set_param = save_params = reset_params = _refuse

    def replay_control(self, action: str) -> str:
        """pause / step / faster / slower: only a replay can; others say why not."""
        raise CommandRefused("not a replay: pause, step and speed apply to `gs replay`")


def _link_status(link) -> tuple[str, dict]:
    state = getattr(link.state, "value", str(link.state))
    snapshot = link.stats.snapshot()
    rtt = snapshot.rtt_median_s
    return str(state).upper(), {
        "frames": snapshot.frames_rx, "loss_pct": snapshot.loss_pct,
        "crc_errors": snapshot.crc_errors, "bytes_per_s": snapshot.rx_bytes_per_s,
        "rtt_ms": None if rtt is None else rtt * 1000.0,
    }


def _thresholds_adc(param_values: dict) -> tuple:
    """The raw ADC readings at which the side and front wall thresholds trip, per sensor."""
    from emulator.physics.ir_model import raw_to_distance_mm

    thresholds = []
    for sensor in range(4):
        name = "wall_side_threshold_mm" if sensor in (0, 3) else "wall_front_threshold_mm"
        try:
            a, b, c = (param_values[f"ir{sensor}_cal_{k}"] for k in "abc")
            limit_mm = param_values[name]
        except KeyError:
            thresholds.append(None)
            continue
        # the distance falls as raw rises: find the smallest raw nearer than the threshold
        low, high = 1, 1023
        if raw_to_distance_mm(high, a, b, c) > limit_mm:
            thresholds.append(None)
            continue
        while low < high:
            middle = (low + high) // 2
            if raw_to_distance_mm(middle, a, b, c) <= limit_mm:
                high = middle
            else:
                low = middle + 1
        thresholds.append(low)
    return tuple(thresholds)


class ClientSource(BoardSource):
    """A live board: a groundstation.link `BoardClient` over a `Link`."""

    def __init__(self, client, true_maze=None, emulator=None) -> None:
        super().__init__()
        self.client = client
        self.true_maze = true_maze
        self._emulator = emulator
        self._subscription = None
        self._param_values: dict[str, float] = {}
        self._thresholds: tuple = (None,) * 4

    def start(self, on_message) -> None:
        super().start(on_message)
        self._subscription = self.client.subscribe("all", self.deliver)
        if self.client.hello is not None:
            self.deliver(self.client.hello)
        # the parameters give the maze size, the goal and the wall thresholds
        threading.Thread(target=self._read_params_quietly, name="tui-params", daemon=True).start()

    def _read_params_quietly(self) -> None:
        try:
            self.list_params()
        except Exception:   # shown as "?" in the editor; the user can press Read all
            pass

    def close(self) -> None:
        if self._subscription is not None:
            self._subscription.cancel()
            self._subscription = None

    @property
    def emulator(self):
        """The emulator this board is, when the TUI can reach it (the maze editor's `E` switches
        its maze): `gs emulate`'s own (given), else the one behind an `emu://` link; None for
        a real board or a pty of another process."""
        return self._emulator or getattr(self.client.link, "in_process_emulator", None)

    @emulator.setter
    def emulator(self, emulator) -> None:
        self._emulator = emulator

    def link_status(self) -> tuple[str, dict]:
        return _link_status(self.client.link)

    def ir_thresholds_adc(self) -> tuple:
        return self._thresholds

    def _remember(self, infos) -> None:
        self._param_values.update({info.name: info.value for info in infos})
        self._thresholds = _thresholds_adc(self._param_values)
        rate = self._param_values.get("telemetry_rate_hz")
        if rate:
            self.telemetry_rate_hz = rate

    @staticmethod
    def _result(reply) -> str:
        """An ACK, or a long command's Operation (runs: accepted now, finished later)."""
        from groundstation.link.client import result_text
        if hasattr(reply, "done"):
            return "started" if not reply.done else result_text(reply.ack)
        return result_text(reply)

    def explore(self, algorithm: int, target):
        name = "floodfill" if algorithm == 0 else "dfs"
        return self._result(self.client.explore(name, target))

    def stop(self):
        return self._result(self.client.stop())

    def estop(self):
        return self._result(self.client.estop())

    def return_to_start(self):
        return self._result(self.client.return_to_start())

    def speed_run(self):
        return self._result(self.client.speed_run())

    def reset_maze(self):
        return self._result(self.client.reset_maze())

    def set_telemetry_rate(self, rate_hz: int):
        result = self._result(self.client.set_telemetry_rate(int(rate_hz)))
        self.telemetry_rate_hz = rate_hz
        return result

    def download_map(self):
        for kind in ("WALLS", "FLOOD", "VISITED"):
            self.client.download_map(kind)     # the MAP_CHUNKs reach the view as messages
        return "walls, flood and visited maps downloaded"

    def calibrate(self, samples: int, ruler_mm: int = 0):
        return self.client.calibrate(samples, bench_distance_mm=ruler_mm)

    def list_params(self):
        infos = self.client.params.list()
        self._remember(infos)
        return infos

    def set_param(self, name: str, value: float) -> float:
        now = self.client.params.set(name, value)
        self._param_values[name] = now
        self._thresholds = _thresholds_adc(self._param_values)
        return now

    def save_params(self):
        self.client.params.save()
        return "saved"

    def reset_params(self):
        infos = self.client.params.reset()
        self._remember(infos)
        return "defaults restored"


class ReplayBoardSource(BoardSource):
    """A recording replayed through the live receive path (groundstation.link.ReplaySource)."""

    def __init__(self, replay, true_maze=None) -> None:
        super().__init__()
        self.replay = replay
        self.true_maze = true_maze
        self._subscription = None

    def start(self, on_message) -> None:
        super().start(on_message)
        self._subscription = self.replay.subscribe("all", self.deliver)
        self.replay.start()

    def close(self) -> None:
        if self._subscription is not None:
            self._subscription.cancel()
        self.replay.close()

    def replay_control(self, action: str) -> str:
        replay = self.replay
        if action == "pause":
            (replay.resume if replay.paused else replay.pause)()
            return "paused" if replay.paused else "playing"
        if action == "step":
            if not replay.paused:
                replay.pause()
            replay.step(1)
            return "one frame"
        if action in ("faster", "slower"):
            speed = replay.speed or 1.0
            replay.speed = min(64.0, speed * 2) if action == "faster" else max(1 / 64, speed / 2)
            return f"speed x{replay.speed:g}"
        raise CommandRefused(f"unknown replay action {action!r}")

    def link_status(self) -> tuple[str, dict]:
        state, stats = _link_status(self.replay)
        # rates and round trips are wall-clock figures of the live session, not of the replay
        stats["bytes_per_s"] = stats["rtt_ms"] = None
        paused = " (paused)" if self.replay.paused else ""
        return (f"REPLAY {self.replay.position_s:.1f}/{self.replay.duration_s:.1f} s "
                f"x{self.replay.speed:g}{paused}", stats)
