"""The PD controller of the paper's section F: correction = kp * error + kd * (error - previous),
in integers: the error in Q4 counts (held to +-ERROR_LIMIT_Q4), the gains in Q10, the correction
in Q10 PWM.

The derivative is taken per control tick (not per second), as the paper's firmware does; the
gains are passed in on every update so they can be tuned live. C++ mirror: `pd.h`.
"""
from __future__ import annotations

from emulator.controller.fixed_point import ERROR_LIMIT_Q4, GAIN_FRAC_BITS, clamp

# kp (Q10) * error (Q4) is Q14; the correction is Q10 PWM
CORRECTION_SHIFT = GAIN_FRAC_BITS + 4 - 10


class PdController:
    """`error_q4` (the last input) is kept for telemetry (TELEMETRY.pd_error)."""

    def __init__(self) -> None:
        self.error_q4 = 0
        self.primed = False  # the first update after reset() has no derivative term

    def reset(self) -> None:
        self.error_q4 = 0
        self.primed = False

    def update(self, error_q4: int, kp_q10: int, kd_q10: int) -> int:
        error_q4 = clamp(error_q4, -ERROR_LIMIT_Q4, ERROR_LIMIT_Q4)
        derivative_q4 = error_q4 - self.error_q4 if self.primed else 0
        self.error_q4 = error_q4
        self.primed = True
        return (kp_q10 * error_q4 + kd_q10 * derivative_q4) >> CORRECTION_SHIFT
