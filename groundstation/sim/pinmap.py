"""The Arduino Nano pin map the firmware and the simulator agree on (docs/SIM.md's table).

Pins are named as the harness names them: port letter and bit ("D2" = PD2 = Arduino D2,
"B1" = PB1 = Arduino D9, "C4" = PC4 = Arduino A4). Change docs/SIM.md, the firmware's config.h
and this module together.
"""
from __future__ import annotations

from dataclasses import dataclass

FREQUENCY_HZ = 16_000_000


@dataclass(frozen=True)
class EncoderPins:
    channel_a: str  # interrupt pin: one count per edge of A
    channel_b: str  # read in the ISR to tell the direction


ENCODER_PINS = {
    "left": EncoderPins(channel_a="D2", channel_b="D4"),   # INT0, D4
    "right": EncoderPins(channel_a="D3", channel_b="D5"),  # INT1, D5
}

# TB6612FNG: motor A = left wheel, motor B = right wheel
MOTOR_LEFT_IN1 = "D6"    # AIN1, Arduino D6
MOTOR_LEFT_IN2 = "D7"    # AIN2, Arduino D7
MOTOR_RIGHT_IN1 = "B0"   # BIN1, Arduino D8
MOTOR_RIGHT_IN2 = "B3"   # BIN2, Arduino D11
MOTOR_STANDBY = "B4"     # STBY, Arduino D12 (high = enabled)
MOTOR_LEFT_PWM = "B1"    # PWMA, Arduino D9, OC1A
MOTOR_RIGHT_PWM = "B2"   # PWMB, Arduino D10, OC1B

DEBUG_PIN = "B5"         # Arduino D13 (the LED): marks measured regions
EMITTER_SIDE = "C4"      # Arduino A4: emitters of sensors LEFT and RIGHT
EMITTER_FRONT = "C5"     # Arduino A5: emitters of sensors FRONT_LEFT and FRONT_RIGHT

# ADC channel of each IR sensor, in the order of docs/CONVENTIONS.md, and its emitter pin
IR_ADC_CHANNELS = (0, 1, 2, 3)  # LEFT, FRONT_LEFT, FRONT_RIGHT, RIGHT
IR_EMITTER_OF_CHANNEL = {0: EMITTER_SIDE, 1: EMITTER_FRONT, 2: EMITTER_FRONT, 3: EMITTER_SIDE}
SPARE_ADC_CHANNEL = 6    # A6
BATTERY_ADC_CHANNEL = 7  # A7, through a 1:2 divider
BATTERY_DIVIDER = 2      # battery_mv = BATTERY_DIVIDER * pin_mv

# measured-region ids (the value of GPIOR0 when the debug pin rises)
REGION_CONTROL_TICK = 1
REGION_FLOOD_FILL = 2


def split_pin(pin: str) -> tuple[str, int]:
    """'D2' -> ('D', 2), with a clear error for anything else."""
    if len(pin) != 2 or pin[0] not in "BCD" or not pin[1].isdigit() or int(pin[1]) > 7:
        raise ValueError(f"pin {pin!r}: expected a port letter B, C or D and a bit 0..7, e.g. 'D2'")
    return pin[0], int(pin[1])
