"""The PD controller of the paper's section F: correction = kp * error + kd * (error - previous).

The derivative is taken per control tick (not per second), as the paper's firmware does; the
gains are passed in on every update so they can be tuned live. C++ mirror: `pd.h`.
"""
from __future__ import annotations


class PdController:
    """`error` (the last input) is kept for telemetry (TELEMETRY.pd_error)."""

    def __init__(self) -> None:
        self.error = 0.0
        self.previous_error = 0.0
        self.primed = False  # the first update after reset() has no derivative term

    def reset(self) -> None:
        self.error = 0.0
        self.previous_error = 0.0
        self.primed = False

    def update(self, error: float, kp: float, kd: float) -> float:
        derivative = error - self.error if self.primed else 0.0
        self.previous_error = self.error if self.primed else error
        self.error = error
        self.primed = True
        return kp * error + kd * derivative
