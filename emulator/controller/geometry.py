"""Wheel and encoder geometry from the board parameters, in integers: mm per count (Q16), counts
per cell and per quarter turn (Q4), the heading change per count of wheel difference (a
turn_q32 fraction). From wheel_diameter_mm and wheel_base_mm (Q10 mm) and
encoder_counts_per_rev.

Read when a motion starts (the parameters may be changed between motions). The C++ mirror is
`geometry.h` with the same struct and field names (it computes again only when one of the three
parameters changed: the result is the same).
"""
from __future__ import annotations

from emulator.controller.fixed_point import fixed_param

CELL_MM = 180  # classic maze cell pitch (docs/CONVENTIONS.md)
PI_Q13 = 25736  # round(pi * 2**13)


def turn_fraction_q32(mm_per_count_q16: int, two_pi_wheel_base_q10: int) -> int:
    """mm_per_count / (2 pi wheel_base) in 2**-32 turns: floor(mpc_q16 * 2**26 / 2pi_wb_q10),
    at most 2**32 - 1 (the firmware forms it by long division in 32 bits)."""
    return min((mm_per_count_q16 << 26) // two_pi_wheel_base_q10, 0xFFFFFFFF)


class RobotGeometry:
    def __init__(self) -> None:
        self.mm_per_count_q16 = 1 << 16
        self.cell_counts_q4 = 1 << 4
        self.quarter_turn_counts_q4 = 1 << 4
        self.turn_per_count_q32 = 1

    def load(self, params) -> None:
        diameter_q10 = fixed_param(params, "wheel_diameter_mm")
        counts_per_rev = fixed_param(params, "encoder_counts_per_rev")
        wheel_base_q10 = fixed_param(params, "wheel_base_mm")
        circumference_q10 = (diameter_q10 * PI_Q13 + (1 << 12)) >> 13
        self.mm_per_count_q16 = (circumference_q10 << 6) // counts_per_rev
        self.cell_counts_q4 = (CELL_MM << 20) // self.mm_per_count_q16
        quarter_arc_q10 = (wheel_base_q10 * PI_Q13 + (1 << 14)) >> 15  # (pi / 2) * (base / 2)
        self.quarter_turn_counts_q4 = (quarter_arc_q10 << 10) // self.mm_per_count_q16
        two_pi_wheel_base_q10 = (wheel_base_q10 * PI_Q13 + (1 << 11)) >> 12
        self.turn_per_count_q32 = turn_fraction_q32(self.mm_per_count_q16, two_pi_wheel_base_q10)
