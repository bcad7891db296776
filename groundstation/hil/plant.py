"""The plant side of hardware in the loop: the emulator's robot physics, closed through a board.

A plant owns a `RobotPhysics` (the robot in the true maze) and advances it in lock-step with the
board. `ProtocolPlant` closes the loop through the HIL messages: per control tick it sends the
physics' sensor frame as HIL_SENSOR, waits for the HIL_ACTUATOR with the same tick number and
holds those actuators for one control period. A slow link or a slow board slows simulated time;
a lost frame is sent again (with the same tick number) and, when the board stays silent, the run
stops with an error saying so. `PlantThread` runs any plant (this one, or the pin-level
co-simulation of groundstation/hil/pins.py) in a background thread while the caller talks to the
board.
"""
from __future__ import annotations

import queue
import threading
import time
from typing import Callable

from protocol import Ack, HilActuator, HilSensor, enum_value
from emulator.physics.frames import ActuatorFrame, MotorMode

REPLY_TIMEOUT_S = 0.5      # per try: a board that runs one tick per frame answers in milliseconds
RESENDS = 3                # tries after the first, with the same tick number
NOT_IN_HIL = enum_value("Result", "NOT_IN_HIL")
BRAKED = ActuatorFrame(0, 0, MotorMode.SHORT_BRAKE, MotorMode.SHORT_BRAKE)


class HilError(RuntimeError):
    """The loop with the board broke: no answer, the board left HIL mode, a bad frame."""


def clamp_pwm(value: int) -> int:
    return -255 if value < -255 else 255 if value > 255 else int(value)


def actuator_frame(pwm_left: int, pwm_right: int, mode_left: int, mode_right: int) -> ActuatorFrame:
    """An ActuatorFrame from a board's outputs; a mode outside 0..2 is a HilError."""
    for side, mode in (("left", mode_left), ("right", mode_right)):
        if mode not in (0, 1, 2):
            raise HilError(f"the board sent mode_{side} = {mode}, not a MotorMode (0, 1 or 2)")
    return ActuatorFrame(clamp_pwm(pwm_left), clamp_pwm(pwm_right), mode_left, mode_right)


class ProtocolPlant:
    """The physics closed through HIL_SENSOR / HIL_ACTUATOR, one control tick per exchange."""

    mode_name = "protocol"
    board_runs_with_plant = False   # the board runs by itself

    def __init__(self, client, physics, period_ms: int, *, reply_timeout_s: float = REPLY_TIMEOUT_S,
                 resends: int = RESENDS) -> None:
        if period_ms <= 0:
            raise ValueError(f"control period {period_ms} ms: must be positive")
        self.client = client
        self.physics = physics
        self.period_ms = period_ms
        self.reply_timeout_s = reply_timeout_s
        self.resends = resends
        self.tick = 0
        self.resent_frames = 0
        self.stale_replies = 0
        self.actuators = BRAKED
        self.last_reply = None
        self.on_tick: Callable | None = None     # on_tick(tick, sensors, actuators, reply)
        self._replies: queue.SimpleQueue = queue.SimpleQueue()
        self._refusals: queue.SimpleQueue = queue.SimpleQueue()
        hil_sensor_type = HilSensor.TYPE_ID
        self._subscriptions = [
            client.subscribe(HilActuator, self._replies.put),
            client.subscribe(Ack, lambda ack: self._refusals.put(ack)
                             if ack.acked_type == hil_sensor_type else None),
        ]

    @property
    def sim_s(self) -> float:
        """Simulated seconds the physics has run in this loop."""
        return self.tick * self.period_ms / 1000.0

    def close(self) -> None:
        for subscription in self._subscriptions:
            subscription.cancel()

    def advance(self) -> None:
        """One control tick: sensors out, actuators back, physics stepped one period."""
        sensors = self.physics.sensor_frame()
        message = HilSensor(tick=self.tick & 0xFFFFFFFF, time_ms=sensors.time_ms & 0xFFFFFFFF,
                            ir_raw=tuple(sensors.ir_raw), encoder_left=sensors.encoder_left,
                            encoder_right=sensors.encoder_right,
                            battery_mv=min(max(sensors.battery_mv, 0), 0xFFFF))
        reply = self._exchange(message)
        self.last_reply = reply
        self.actuators = actuator_frame(reply.pwm_left, reply.pwm_right, reply.mode_left,
                                        reply.mode_right)
        self.physics.step(self.actuators, self.period_ms / 1000.0)
        if self.on_tick is not None:
            self.on_tick(self.tick, sensors, self.actuators, reply)
        self.tick += 1

    def _exchange(self, message):
        tick = message.tick
        for attempt in range(1 + self.resends):
            if attempt:
                self.resent_frames += 1
            self.client.link.send(message)
            deadline = time.monotonic() + self.reply_timeout_s
            while True:
                self._check_refusals()
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    break
                try:
                    reply = self._replies.get(timeout=min(remaining, 0.05))
                except queue.Empty:
                    continue
                if reply.tick == tick:
                    return reply
                self.stale_replies += 1     # the answer to a frame we already sent again
        raise HilError(
            f"no HIL_ACTUATOR for tick {tick} after {1 + self.resends} tries of "
            f"{self.reply_timeout_s:.2f} s (the link is {self.client.link.state.value}); "
            f"is the board in HIL mode and running the HIL firmware?")

    def _check_refusals(self) -> None:
        try:
            ack = self._refusals.get_nowait()
        except queue.Empty:
            return
        if ack.result == NOT_IN_HIL:
            raise HilError("the board answered HIL_SENSOR with NOT_IN_HIL: it left HIL mode "
                           "(did it reboot?)")


class PlantThread:
    """Advances a plant in a background thread until stopped; an error stops it and is kept.

    `pause()` holds the plant between two steps (for a command that needs the plant quiet);
    `resume()` lets it go on. The caller checks `error` (or calls `check()`) while it waits.
    """

    def __init__(self, plant, name: str = "hil-plant") -> None:
        self.plant = plant
        self.error: BaseException | None = None
        self._stop = threading.Event()
        self._run = threading.Event()
        self._idle = threading.Event()
        self._idle.set()
        self._thread = threading.Thread(target=self._loop, name=name, daemon=True)
        self._thread.start()

    def _loop(self) -> None:
        while not self._stop.is_set():
            if not self._run.wait(0.05):
                continue
            self._idle.clear()
            try:
                if self._run.is_set() and not self._stop.is_set():
                    self.plant.advance()
            except BaseException as error:   # kept for the caller; the thread ends
                self.error = error
                self._run.clear()
                return
            finally:
                self._idle.set()

    def resume(self) -> None:
        self.check()
        self._run.set()

    def pause(self, timeout_s: float = 30.0) -> None:
        self._run.clear()
        if not self._idle.wait(timeout_s):
            raise HilError(f"the plant did not finish its step within {timeout_s} s")

    @property
    def running(self) -> bool:
        return self._run.is_set() and self._thread.is_alive()

    def check(self) -> None:
        if self.error is not None:
            raise self.error

    def stop(self, timeout_s: float = 30.0) -> None:
        self._stop.set()
        self._run.clear()
        if self._thread is not threading.current_thread():
            self._thread.join(timeout_s)
