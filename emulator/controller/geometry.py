"""Wheel and encoder geometry from the board parameters: mm per count, counts per cell and turn.

Read once when a motion starts (the parameters may be changed between motions). The C++ mirror
is `geometry.h` with the same struct and field names.
"""
from __future__ import annotations

import math

CELL_MM = 180.0  # classic maze cell pitch (docs/CONVENTIONS.md)


class RobotGeometry:
    """`mm_per_count`, `cell_counts` (encoder counts per cell), `quarter_turn_counts` (counts
    each wheel travels in a 90-degree turn in place), `wheel_base_mm`."""

    def __init__(self) -> None:
        self.mm_per_count = 1.0
        self.cell_counts = 1.0
        self.quarter_turn_counts = 1.0
        self.wheel_base_mm = 1.0

    def load(self, params) -> None:
        wheel_circumference_mm = math.pi * params["wheel_diameter_mm"]
        self.mm_per_count = wheel_circumference_mm / params["encoder_counts_per_rev"]
        self.wheel_base_mm = params["wheel_base_mm"]
        self.cell_counts = CELL_MM / self.mm_per_count
        quarter_arc_mm = (math.pi / 2.0) * (self.wheel_base_mm / 2.0)
        self.quarter_turn_counts = quarter_arc_mm / self.mm_per_count
