"""Dead reckoning from the wheel encoders: the pose estimate and the wheel speeds.

World frame of docs/CONVENTIONS.md (mm from the outer south-west corner, theta 0 = East,
counter-clockwise positive). The midpoint rule: the distance of a tick is applied along the
mean heading of that tick. C++ mirror: `odometry.h`.
"""
from __future__ import annotations

import math

TWO_PI = 2.0 * math.pi


def wrap_angle_rad(angle_rad: float) -> float:
    """The same angle in -pi..pi."""
    while angle_rad > math.pi:
        angle_rad -= TWO_PI
    while angle_rad < -math.pi:
        angle_rad += TWO_PI
    return angle_rad


class Odometry:
    def __init__(self) -> None:
        self.x_mm = 0.0
        self.y_mm = 0.0
        self.theta_rad = 0.0
        self.encoder_left = 0
        self.encoder_right = 0
        self.delta_left_counts = 0  # counts of the last update
        self.delta_right_counts = 0
        self.speed_left_mm_s = 0.0
        self.speed_right_mm_s = 0.0
        self.primed = False  # the first update only records the encoders

    def reset(self, x_mm: float, y_mm: float, theta_rad: float) -> None:
        """Put the estimate at a pose; the encoders are re-read at the next update."""
        self.x_mm = x_mm
        self.y_mm = y_mm
        self.theta_rad = theta_rad

    def update(self, encoder_left: int, encoder_right: int, dt_ms: int,
               mm_per_count: float, wheel_base_mm: float) -> None:
        if not self.primed:
            self.encoder_left = encoder_left
            self.encoder_right = encoder_right
            self.primed = True
        delta_left = encoder_left - self.encoder_left
        delta_right = encoder_right - self.encoder_right
        self.encoder_left = encoder_left
        self.encoder_right = encoder_right
        self.delta_left_counts = delta_left
        self.delta_right_counts = delta_right
        left_mm = delta_left * mm_per_count
        right_mm = delta_right * mm_per_count
        if dt_ms > 0:
            self.speed_left_mm_s = left_mm * 1000.0 / dt_ms
            self.speed_right_mm_s = right_mm * 1000.0 / dt_ms
        if delta_left == 0 and delta_right == 0:
            return
        dtheta = (right_mm - left_mm) / wheel_base_mm
        mid_theta = self.theta_rad + 0.5 * dtheta
        distance_mm = 0.5 * (left_mm + right_mm)
        self.x_mm += distance_mm * math.cos(mid_theta)
        self.y_mm += distance_mm * math.sin(mid_theta)
        self.theta_rad = wrap_angle_rad(self.theta_rad + dtheta)
