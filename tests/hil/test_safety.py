"""Safety in HIL mode, the same against every board: an emergency stop brakes both motors within
one control tick (measured in ticks and milliseconds of the HIL loop), and when the host stops
sending HIL_SENSOR frames the board stops the motors within hil_timeout_ms (the failsafe)."""
from __future__ import annotations

import queue
import time

import pytest

from protocol import Event, Telemetry, enum_value
from emulator.maze import load_maze
from emulator.physics import MotorMode, RobotPhysics
from groundstation.hil import HilOptions, PlantThread, ProtocolPlant, prepare_board

pytestmark = pytest.mark.timeout(180)

FAILSAFE = enum_value("EventKind", "FAILSAFE")
MOTION_ACTIVE_FLAG = 32
MOVING_TICKS = 25          # ticks of the robot driving before the test intervenes


class HilLoop:
    """A HIL loop on paper-4x4 with every tick's actuators logged: (tick, ActuatorFrame)."""

    def __init__(self, client, hil_timeout_ms: int = 2000) -> None:
        self.client = client
        self.maze = load_maze("paper-4x4")
        self.period_ms = int(client.params.get("control_period_ms"))
        self.plant = ProtocolPlant(client, RobotPhysics(self.maze), self.period_ms)
        self.log: list = []
        self.plant.on_tick = lambda tick, sensors, actuators, reply: self.log.append(
            (tick, actuators))
        self.thread = PlantThread(self.plant)
        prepare_board(client, self.maze, self.plant, HilOptions(hil_timeout_ms=hil_timeout_ms))
        self.thread.resume()

    def wait_for_ticks(self, count: int, timeout_s: float = 30.0) -> None:
        target = self.plant.tick + count
        deadline = time.monotonic() + timeout_s
        while self.plant.tick < target:
            self.thread.check()
            assert time.monotonic() < deadline, f"the HIL loop did not reach tick {target}"
            time.sleep(0.005)

    def wait_until_driving(self, timeout_s: float = 30.0) -> None:
        deadline = time.monotonic() + timeout_s
        driving = 0
        while driving < MOVING_TICKS:
            self.thread.check()
            assert time.monotonic() < deadline, "the robot never drove forward in the HIL loop"
            driving = sum(1 for _, a in self.log if a.pwm_left > 0 and a.pwm_right > 0)
            time.sleep(0.005)

    def close(self) -> None:
        try:
            self.thread.pause()
            self.client.stop()
            self.client.set_mode("NORMAL")
            self.client.params.set("hil_timeout_ms", 250)
        finally:
            self.thread.stop()
            self.plant.close()


def _braked(actuators) -> bool:
    return (actuators.mode_left == MotorMode.SHORT_BRAKE and
            actuators.mode_right == MotorMode.SHORT_BRAKE)


def test_emergency_stop_brakes_both_motors_within_one_control_tick(client, record_property):
    loop = HilLoop(client)
    try:
        run = client.explore("floodfill")
        loop.wait_until_driving()
        tick_at_send = loop.plant.tick
        sent = time.monotonic()
        client.estop()
        ack_ms = (time.monotonic() - sent) * 1000
        loop.wait_for_ticks(10)
        after = [(tick, a) for tick, a in loop.log if tick >= tick_at_send]
        brake_tick = next(tick for tick, a in after if _braked(a))
        latency_ticks = brake_tick - tick_at_send
        record_property("estop_latency_ticks", latency_ticks)
        record_property("estop_latency_ms", latency_ticks * loop.period_ms)
        record_property("estop_ack_ms", round(ack_ms, 1))
        print(f"ESTOP: braked {latency_ticks} ticks ({latency_ticks * loop.period_ms} ms of "
              f"control time) after it was sent; ACK in {ack_ms:.1f} ms wall")
        # the tick in flight when ESTOP was written may still drive; the next one brakes
        assert latency_ticks <= 2
        assert all(_braked(a) for tick, a in after if tick >= brake_tick), \
            "the emergency stop did not stay latched"
        final = run.wait(10.0, check=False)
        assert final.result != enum_value("Result", "OK")
    finally:
        loop.close()


def test_motors_stop_within_hil_timeout_when_the_host_goes_silent(client, record_property):
    timeout_ms = 300
    loop = HilLoop(client, hil_timeout_ms=timeout_ms)
    events = client.subscribe_queue(Event)
    telemetry = client.subscribe_queue(Telemetry)
    try:
        run = client.explore("floodfill")
        loop.wait_until_driving()
        loop.thread.pause()                    # the host stops sending HIL_SENSOR
        paused = time.monotonic()
        last_telemetry = telemetry.drain()
        failsafe = None
        while failsafe is None:
            remaining = paused + timeout_ms / 1000 + 3.0 - time.monotonic()
            assert remaining > 0, f"no FAILSAFE event within {timeout_ms} ms + 3 s"
            try:
                event = events.get(timeout=remaining)
            except queue.Empty:
                continue
            if event.kind == FAILSAFE:
                failsafe = event
        wall_ms = (time.monotonic() - paused) * 1000
        record_property("failsafe_wall_ms", round(wall_ms))
        print(f"failsafe after {wall_ms:.0f} ms wall (hil_timeout_ms {timeout_ms})")
        assert wall_ms <= timeout_ms + 500
        if last_telemetry:                     # on the board's clock: not before the timeout
            board_ms = failsafe.time_ms - last_telemetry[-1].time_ms
            assert board_ms >= timeout_ms - 200, f"failsafe {board_ms} ms after the last frame"
        stopped = telemetry.get(timeout=3.0)
        while stopped.time_ms <= failsafe.time_ms:
            stopped = telemetry.get(timeout=3.0)
        assert stopped.pwm_left == 0 and stopped.pwm_right == 0
        assert not stopped.flags & MOTION_ACTIVE_FLAG
        final = run.wait(10.0, check=False)
        assert final.result != enum_value("Result", "OK")
        # frames again: the board answers, and the motors stay stopped
        first_again = loop.plant.tick
        loop.thread.resume()
        loop.wait_for_ticks(5)
        assert all(a.pwm_left == 0 and a.pwm_right == 0 for tick, a in loop.log
                   if tick >= first_again)
    finally:
        events.cancel()
        telemetry.cancel()
        loop.close()
