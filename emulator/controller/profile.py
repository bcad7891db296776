"""The trapezoidal speed profile of the paper's section G, in integers: PWM in Q10 per control
tick, counts in Q4 (emulator/controller/fixed_point.py).

The paper: start at `start_pwm` (30), add `accel_pwm` (0.5) per tick up to `max_pwm`, and from
`decel_counts` (100) encoder counts before the target subtract `decel_pwm` (0.7) per tick.

Beyond the paper, so the motion really stops at the target count (docs/CONTROLLER.md):
- the deceleration starts at the earlier of the paper's point and the point from which the
  decel rate brings the current speed down to the floor before the target (`stopping_counts`,
  estimated from the measured counts per tick), so a long cruise is not still fast at the end;
- the deceleration ends at a floor speed (`start_pwm`, the paper's start speed, which is known
  to move the robot) instead of going on towards zero and stalling short of the target;
- `PROFILE_DONE` is reached `brake_lead` counts before the target: the caller then short-brakes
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
PROFILE_LAG_TICKS = 2
# The deceleration's length in ticks is held to this (Q4: 4,096 ticks, over a minute), so the
# product with the speed stays inside 32 bits.
STOPPING_TICKS_LIMIT_Q4 = 0xFFFF


def stopping_counts_q4(pwm_q10: int, floor_pwm_q10: int, decel_pwm_q10: int,
                       speed_q4: int) -> int:
    """Counts (Q4) travelled while the speed falls from `pwm` to `floor_pwm` at `decel_pwm` per
    tick, assuming the speed is proportional to the PWM (an over-estimate with a motor dead band,
    which errs on the early side), plus the motor lag. `speed_q4` >= 0, decel_pwm > 0."""
    if speed_q4 <= 0:
        return 0
    lag_q4 = speed_q4 * PROFILE_LAG_TICKS
    if pwm_q10 <= floor_pwm_q10:
        return lag_q4
    ticks_q4 = min(((pwm_q10 - floor_pwm_q10) << 4) // decel_pwm_q10, STOPPING_TICKS_LIMIT_Q4)
    ratio_q8 = ((pwm_q10 + floor_pwm_q10) << 7) // pwm_q10  # (pwm + floor) / (2 pwm)
    mean_speed_q4 = (speed_q4 * ratio_q8) >> 8
    return ((ticks_q4 * mean_speed_q4) >> 4) + lag_q4


class TrapezoidProfile:
    """One trapezoid over `total_q4` counts; `update()` once per tick returns the PWM (Q10)."""

    def __init__(self) -> None:
        self.total_q4 = 0
        self.start_pwm_q10 = 0
        self.max_pwm_q10 = 0
        self.accel_pwm_q10 = 0
        self.decel_pwm_q10 = 0
        self.decel_counts_q4 = 0
        self.pwm_q10 = 0
        self.phase = PROFILE_DONE

    def init(self, total_q4: int, start_pwm_q10: int, max_pwm_q10: int, accel_pwm_q10: int,
             decel_pwm_q10: int, decel_counts_q4: int) -> None:
        self.total_q4 = total_q4
        self.start_pwm_q10 = start_pwm_q10 if start_pwm_q10 < max_pwm_q10 else max_pwm_q10
        self.max_pwm_q10 = max_pwm_q10
        self.accel_pwm_q10 = accel_pwm_q10
        self.decel_pwm_q10 = decel_pwm_q10
        self.decel_counts_q4 = decel_counts_q4
        self.pwm_q10 = self.start_pwm_q10
        self.phase = PROFILE_ACCEL if total_q4 > 0 else PROFILE_DONE
        if self.phase == PROFILE_DONE:
            self.pwm_q10 = 0

    def update(self, travelled_q4: int, speed_q4: int, brake_lead_q4: int = 0) -> int:
        """The PWM (Q10) for this tick, given the counts travelled since init and the current
        speed (Q4 counts per tick, >= 0). Returns 0 once the target minus the lead is reached."""
        if self.phase == PROFILE_DONE:
            return 0
        remaining_q4 = self.total_q4 - travelled_q4
        if remaining_q4 <= brake_lead_q4:
            self.phase = PROFILE_DONE
            self.pwm_q10 = 0
            return 0
        if self.phase != PROFILE_DECEL and (
                remaining_q4 <= self.decel_counts_q4
                or remaining_q4 <= stopping_counts_q4(self.pwm_q10, self.start_pwm_q10,
                                                      self.decel_pwm_q10, speed_q4) + brake_lead_q4):
            self.phase = PROFILE_DECEL
        if self.phase == PROFILE_ACCEL:
            self.pwm_q10 += self.accel_pwm_q10
            if self.pwm_q10 >= self.max_pwm_q10:
                self.pwm_q10 = self.max_pwm_q10
                self.phase = PROFILE_CRUISE
        elif self.phase == PROFILE_DECEL:
            self.pwm_q10 -= self.decel_pwm_q10
            if self.pwm_q10 < self.start_pwm_q10:
                self.pwm_q10 = self.start_pwm_q10
        return self.pwm_q10
