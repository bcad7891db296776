"""Dead reckoning from the wheel encoders, in integers: the pose estimate and the wheel speeds.

World frame of docs/CONVENTIONS.md (mm from the outer south-west corner, theta 0 = East,
counter-clockwise positive): x and y in Q16 mm (int32), the heading `theta_q32` in 2**-32 turns
(a uint32 that wraps at a full turn). The midpoint rule: the distance of a tick is applied along
the mean heading of that tick, with sine and cosine from a quarter-wave table (SINE_Q14,
interpolated). C++ mirror: `odometry.h` (update_counts inside the control tick, update_pose
after it).
"""
from __future__ import annotations

import math

from emulator.controller.fixed_point import clamp, round_shift, wrap_i32, wrap_u32
from emulator.controller.fixed_tables import SINE_Q14

QUARTER_TURN_Q32 = 1 << 30
# The pose's inputs are held to what a robot can do, so every product fits 32 bits on the board:
# counts per tick (a wheel, the sum and the difference) to +-511, mm per count to 2 mm, a heading
# change per count to 2**-10 of a turn.
DELTA_LIMIT_COUNTS = 511
MM_PER_COUNT_LIMIT_Q16 = 1 << 17
TURN_PER_COUNT_LIMIT_Q32 = (1 << 22) - 1
HEADING_THETA_Q32 = (QUARTER_TURN_Q32, 0, 3 * QUARTER_TURN_Q32, 2 * QUARTER_TURN_Q32)  # N E S W


def sine_q14(angle_q32: int) -> int:
    """sin(angle) * 2**14 for an angle in 2**-32 turns: the quarter table, mirrored, linear
    interpolation on the angle's next 8 bits."""
    a16 = (angle_q32 >> 16) & 0xFFFF
    quadrant = a16 >> 14
    r = a16 & 0x3FFF
    if quadrant & 1:
        r = 0x4000 - r
    i = r >> 8
    frac = r & 0xFF
    value = SINE_Q14[i]
    if frac:
        value += ((SINE_Q14[i + 1] - value) * frac) >> 8
    return -value if quadrant & 2 else value


def cosine_q14(angle_q32: int) -> int:
    return sine_q14(wrap_u32(angle_q32 + QUARTER_TURN_Q32))


def wheel_speed_mm_s(delta_counts: int, mm_per_count_q16: int, dt_ms: int) -> int:
    """A wheel's speed in whole mm/s from its counts in dt_ms (rounded, halves away from 0)."""
    magnitude = min(abs(delta_counts), DELTA_LIMIT_COUNTS)
    mm_q6 = (magnitude * min(mm_per_count_q16, MM_PER_COUNT_LIMIT_Q16)) >> 10
    speed = ((mm_q6 * 1000) // dt_ms + 32) >> 6
    return -speed if delta_counts < 0 else speed


def turn_q32_to_rad(theta_q32: int) -> float:
    """The heading in -pi..pi (for display: the host's pose view)."""
    return wrap_i32(theta_q32) * math.pi / 2 ** 31


def wrap_angle_rad(angle_rad: float) -> float:
    """The same angle in -pi..pi (host-side float helper)."""
    while angle_rad > math.pi:
        angle_rad -= 2.0 * math.pi
    while angle_rad < -math.pi:
        angle_rad += 2.0 * math.pi
    return angle_rad


class Odometry:
    def __init__(self) -> None:
        self.x_q16 = 0
        self.y_q16 = 0
        self.theta_q32 = 0
        self.encoder_left = 0
        self.encoder_right = 0
        self.delta_left_counts = 0  # counts of the last update
        self.delta_right_counts = 0
        self.speed_left_mm_s = 0
        self.speed_right_mm_s = 0
        self.primed = False  # the first update only records the encoders

    # float views for the host (TELEMETRY, the TUI, experiments)
    @property
    def x_mm(self) -> float:
        return self.x_q16 / 65536

    @property
    def y_mm(self) -> float:
        return self.y_q16 / 65536

    @property
    def theta_rad(self) -> float:
        return turn_q32_to_rad(self.theta_q32)

    def reset(self, x_q16: int, y_q16: int, theta_q32: int) -> None:
        """Put the estimate at a pose; the encoders are re-read at the next update."""
        self.x_q16 = x_q16
        self.y_q16 = y_q16
        self.theta_q32 = theta_q32

    def update_counts(self, encoder_left: int, encoder_right: int) -> None:
        if not self.primed:
            self.encoder_left = encoder_left
            self.encoder_right = encoder_right
            self.primed = True
        self.delta_left_counts = wrap_i32(encoder_left - self.encoder_left)
        self.delta_right_counts = wrap_i32(encoder_right - self.encoder_right)
        self.encoder_left = encoder_left
        self.encoder_right = encoder_right

    def update_pose(self, dt_ms: int, geometry) -> None:
        left, right = self.delta_left_counts, self.delta_right_counts
        mm_per_count_q16 = geometry.mm_per_count_q16
        if dt_ms > 0:
            self.speed_left_mm_s = wheel_speed_mm_s(left, mm_per_count_q16, dt_ms)
            self.speed_right_mm_s = wheel_speed_mm_s(right, mm_per_count_q16, dt_ms)
        if left == 0 and right == 0:
            return
        limit = DELTA_LIMIT_COUNTS
        total = clamp(wrap_i32(left + right), -limit, limit)
        difference = clamp(wrap_i32(right - left), -limit, limit)
        mm_per_count = min(mm_per_count_q16, MM_PER_COUNT_LIMIT_Q16)
        turn_per_count = min(geometry.turn_per_count_q32, TURN_PER_COUNT_LIMIT_Q32)
        distance_q8 = (total * mm_per_count) >> 9  # half the sum, Q16 -> Q8
        dtheta_q32 = difference * turn_per_count
        mid_q32 = wrap_u32(self.theta_q32 + (dtheta_q32 >> 1))
        # Q8 * Q14 = Q22, to Q16 rounded
        self.x_q16 = wrap_i32(self.x_q16 + round_shift(distance_q8 * cosine_q14(mid_q32), 6))
        self.y_q16 = wrap_i32(self.y_q16 + round_shift(distance_q8 * sine_q14(mid_q32), 6))
        self.theta_q32 = wrap_u32(self.theta_q32 + dtheta_q32)

    def update(self, encoder_left: int, encoder_right: int, dt_ms: int, geometry) -> None:
        self.update_counts(encoder_left, encoder_right)
        self.update_pose(dt_ms, geometry)
