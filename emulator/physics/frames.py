"""The per-tick I/O of the robot (the HIL boundary of docs/CONVENTIONS.md).

`SensorFrame` is what the physics model (or the real robot, or simavr) hands the controller each
control tick; `ActuatorFrame` is what the controller hands back. The HIL messages carry exactly
these fields.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

IR_SENSOR_COUNT = 4
PWM_MAX = 255
ADC_MAX_COUNTS = 1023


class IrSensor(IntEnum):
    """IR sensor order on the robot and in `SensorFrame.ir_raw`."""

    LEFT = 0
    FRONT_LEFT = 1
    FRONT_RIGHT = 2
    RIGHT = 3


class MotorMode(IntEnum):
    """TB6612FNG channel mode (wire values)."""

    DRIVE = 0  # CW/CCW chosen by the sign of the PWM; the PWM off-phase is a short brake
    SHORT_BRAKE = 1  # motor terminals shorted: back-EMF braking
    STOP = 2  # outputs off (high impedance): the motor coasts


@dataclass(frozen=True, slots=True)
class SensorFrame:
    """One control tick's sensor readings.

    time_ms: u32 milliseconds since start. ir_raw: ADC counts 0..1023 per sensor in `IrSensor`
    order, emitter-on minus emitter-off, larger = nearer. encoder_left/right: i32 cumulative
    counts, forward positive. battery_mv: u16 battery voltage in millivolts.
    """

    time_ms: int
    ir_raw: tuple[int, int, int, int]
    encoder_left: int
    encoder_right: int
    battery_mv: int


@dataclass(frozen=True, slots=True)
class ActuatorFrame:
    """One control tick's motor commands.

    pwm_left/right: i16 in -255..255, the sign is the direction (positive drives the wheel
    forward). mode_left/right: `MotorMode` wire values.
    """

    pwm_left: int
    pwm_right: int
    mode_left: int = MotorMode.DRIVE
    mode_right: int = MotorMode.DRIVE

    def __post_init__(self) -> None:
        if not (-PWM_MAX <= self.pwm_left <= PWM_MAX and -PWM_MAX <= self.pwm_right <= PWM_MAX):
            name, value = ("pwm_left", self.pwm_left) if not -PWM_MAX <= self.pwm_left <= PWM_MAX else (
                "pwm_right", self.pwm_right)
            raise ValueError(f"ActuatorFrame.{name} = {value} is outside -{PWM_MAX}..{PWM_MAX}")
        if self.mode_left not in _MODES or self.mode_right not in _MODES:
            name, value = ("mode_left", self.mode_left) if self.mode_left not in _MODES else (
                "mode_right", self.mode_right)
            raise ValueError(f"ActuatorFrame.{name} = {value} is not a MotorMode (0, 1 or 2)")


_MODES = frozenset((0, 1, 2))
