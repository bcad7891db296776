"""The trapezoidal speed profile of the paper's section G, in PWM units per control tick.

The paper: start at `start_pwm` (30), add `accel_pwm` (0.5) per tick up to `max_pwm`, and from
`decel_counts` (100) encoder counts before the target subtract `decel_pwm` (0.7) per tick.

Beyond the paper, so the motion really stops at the target count (docs/CONTROLLER.md):
- the deceleration starts at the earlier of the paper's point and the point from which the
  decel rate brings the current speed down to the floor before the target (`stopping_counts`,
  estimated from the measured counts per tick), so a long cruise is not still fast at the end;
- the deceleration ends at a floor speed (`start_pwm`, the paper's start speed, which is known
  to move the robot) instead of going on towards zero and stalling short of the target;
- `PROFILE_DONE` is reached `brake_lead_counts` before the target: the caller then short-brakes
  (the motion's final brake), and the lead is the distance that brake takes.
C++ mirror: `profile.h`.
"""
from __future__ import annotations

PROFILE_ACCEL = 0
PROFILE_CRUISE = 1
PROFILE_DECEL = 2
PROFILE_DONE = 3

# Motor lag margin: the wheels keep the old speed for about this many ticks after the PWM drops
# (the N20's mechanical time constant is a few tens of ms, one or two 16 ms ticks).
PROFILE_LAG_TICKS = 2.0


def stopping_counts(pwm: float, floor_pwm: float, decel_pwm: float,
                    speed_counts_per_tick: float) -> float:
    """Counts travelled while the speed falls from `pwm` to `floor_pwm` at `decel_pwm` per tick,
    assuming the speed is proportional to the PWM (an over-estimate with a motor dead band,
    which errs on the early side), plus the motor lag."""
    if pwm <= floor_pwm or speed_counts_per_tick <= 0.0:
        return speed_counts_per_tick * PROFILE_LAG_TICKS if speed_counts_per_tick > 0.0 else 0.0
    ticks = (pwm - floor_pwm) / decel_pwm
    mean_speed = speed_counts_per_tick * (pwm + floor_pwm) / (2.0 * pwm)
    return ticks * mean_speed + speed_counts_per_tick * PROFILE_LAG_TICKS


class TrapezoidProfile:
    """One trapezoid over `total_counts`; `update()` once per tick returns the PWM to drive."""

    def __init__(self) -> None:
        self.total_counts = 0.0
        self.start_pwm = 0.0
        self.max_pwm = 0.0
        self.accel_pwm = 0.0
        self.decel_pwm = 0.0
        self.decel_counts = 0.0
        self.brake_lead_counts = 0.0
        self.pwm = 0.0
        self.phase = PROFILE_DONE

    def init(self, total_counts: float, start_pwm: float, max_pwm: float, accel_pwm: float,
             decel_pwm: float, decel_counts: float) -> None:
        self.total_counts = total_counts
        self.start_pwm = start_pwm if start_pwm < max_pwm else max_pwm
        self.max_pwm = max_pwm
        self.accel_pwm = accel_pwm
        self.decel_pwm = decel_pwm
        self.decel_counts = decel_counts
        self.brake_lead_counts = 0.0
        self.pwm = self.start_pwm
        self.phase = PROFILE_ACCEL if total_counts > 0.0 else PROFILE_DONE
        if self.phase == PROFILE_DONE:
            self.pwm = 0.0

    def update(self, travelled_counts: float, speed_counts_per_tick: float,
               brake_lead_counts: float = 0.0) -> float:
        """The PWM for this tick, given the counts travelled since init and the current speed
        (counts per tick, >= 0). Returns 0 once the target (minus the brake lead) is reached."""
        if self.phase == PROFILE_DONE:
            return 0.0
        remaining = self.total_counts - travelled_counts
        self.brake_lead_counts = brake_lead_counts
        if remaining <= brake_lead_counts:
            self.phase = PROFILE_DONE
            self.pwm = 0.0
            return 0.0
        if self.phase != PROFILE_DECEL:
            needed = stopping_counts(self.pwm, self.start_pwm, self.decel_pwm,
                                     speed_counts_per_tick)
            if remaining <= self.decel_counts or remaining <= needed + brake_lead_counts:
                self.phase = PROFILE_DECEL
        if self.phase == PROFILE_ACCEL:
            self.pwm += self.accel_pwm
            if self.pwm >= self.max_pwm:
                self.pwm = self.max_pwm
                self.phase = PROFILE_CRUISE
        elif self.phase == PROFILE_DECEL:
            self.pwm -= self.decel_pwm
            if self.pwm < self.start_pwm:
                self.pwm = self.start_pwm
        return self.pwm
