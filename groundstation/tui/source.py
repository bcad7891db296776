"""What the TUI needs from a board: messages in, commands out.

`BoardSource` is the interface; `ClientSource` adapts a live `BoardClient` (groundstation's link),
`ReplaySource` a recording being replayed (commands are refused: a recording cannot be steered).
Subclasses call `self.deliver(message)` for every decoded message, from any thread.
"""
from __future__ import annotations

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
    save_calibration = _refuse
