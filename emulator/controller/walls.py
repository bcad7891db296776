"""Walls from the IR readings only: ADC counts -> mm (the shared calibration model) -> wall flags.

The conversion is the firmware's, `emulator.physics.ir_model.raw_to_distance_mm` with the board
parameters ir{0..3}_cal_a/b/c (docs/PHYSICS.md gives its form). Side sensors compare with
`wall_side_threshold_mm`, the front pair's mean with `wall_front_threshold_mm`.

`flags` is this tick's verdict (telemetry); `sensed_walls()` decides on the mean of the last
`WALL_AVERAGE_TICKS` readings (the robot stands still at a cell centre while it senses, so the
mean only removes noise). C++ mirror: `walls.h`.
"""
from __future__ import annotations

from emulator.physics.ir_model import raw_to_distance_mm as ir_distance_mm

IR_LEFT = 0
IR_FRONT_LEFT = 1
IR_FRONT_RIGHT = 2
IR_RIGHT = 3
IR_SENSOR_COUNT = 4

WALL_FLAG_LEFT = 1
WALL_FLAG_FRONT = 2
WALL_FLAG_RIGHT = 4

WALL_AVERAGE_TICKS = 3

CAL_PARAM_NAMES = tuple((f"ir{i}_cal_a", f"ir{i}_cal_b", f"ir{i}_cal_c") for i in range(4))

__all__ = ["ir_distance_mm", "WallSensor", "wall_flags_from_distances"]


def wall_flags_from_distances(left_mm: float, front_left_mm: float, front_right_mm: float,
                              right_mm: float, side_threshold_mm: float,
                              front_threshold_mm: float) -> int:
    flags = 0
    if left_mm < side_threshold_mm:
        flags |= WALL_FLAG_LEFT
    if 0.5 * (front_left_mm + front_right_mm) < front_threshold_mm:
        flags |= WALL_FLAG_FRONT
    if right_mm < side_threshold_mm:
        flags |= WALL_FLAG_RIGHT
    return flags


class WallSensor:
    def __init__(self) -> None:
        self.distance_mm = [0.0] * IR_SENSOR_COUNT  # this tick
        self.mean_distance_mm = [0.0] * IR_SENSOR_COUNT  # mean of the history ring
        self.history_mm = [[0.0] * WALL_AVERAGE_TICKS for _ in range(IR_SENSOR_COUNT)]
        self.history_next = 0
        self.history_count = 0
        self.flags = 0
        self.side_threshold_mm = 0.0
        self.front_threshold_mm = 0.0

    def update(self, ir_raw, params) -> int:
        """Convert this tick's readings and return the wall flags (bit0 L, bit1 F, bit2 R)."""
        slot = self.history_next
        if self.history_count < WALL_AVERAGE_TICKS:
            self.history_count += 1
        count = self.history_count
        for i in range(IR_SENSOR_COUNT):
            names = CAL_PARAM_NAMES[i]
            d = ir_distance_mm(ir_raw[i], params[names[0]], params[names[1]], params[names[2]])
            self.distance_mm[i] = d
            ring = self.history_mm[i]
            ring[slot] = d
            total = 0.0
            for k in range(count):
                total += ring[k]
            self.mean_distance_mm[i] = total / count
        self.history_next = (slot + 1) % WALL_AVERAGE_TICKS
        self.side_threshold_mm = params["wall_side_threshold_mm"]
        self.front_threshold_mm = params["wall_front_threshold_mm"]
        d = self.distance_mm
        self.flags = wall_flags_from_distances(d[0], d[1], d[2], d[3], self.side_threshold_mm,
                                               self.front_threshold_mm)
        return self.flags

    def sensed_walls(self) -> int:
        """Wall flags from the averaged readings (what SENSE_UPDATE records)."""
        m = self.mean_distance_mm
        return wall_flags_from_distances(m[0], m[1], m[2], m[3], self.side_threshold_mm,
                                         self.front_threshold_mm)

    def front_wall_seen(self) -> bool:
        return bool(self.sensed_walls() & WALL_FLAG_FRONT)
