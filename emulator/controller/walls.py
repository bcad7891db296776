"""Walls from the IR readings only: ADC counts -> mm (the shared calibration model, in integers:
`ir_conversion.py`) -> wall flags.

The ring keeps the last `WALL_AVERAGE_TICKS` raw readings; a distance (Q4 mm) is converted when
it is read, with the parameters ir{0..3}_cal_a/b/c in force then. Side sensors compare with
`wall_side_threshold_mm`, the mean of the front pair with `wall_front_threshold_mm`. `flags` is
this tick's verdict (telemetry); `sensed_walls()` decides on the mean distances of the ring (the
robot stands still at a cell centre while it senses, so the mean only removes noise). C++ mirror:
`walls.h`.
"""
from __future__ import annotations

from emulator.controller.fixed_point import fixed_param
from emulator.controller.ir_conversion import ir_distance_q4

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


def wall_flags_from_distances(left_q4: int, front_left_q4: int, front_right_q4: int,
                              right_q4: int, side_threshold_q4: int, front_threshold_q4: int) -> int:
    flags = 0
    if left_q4 < side_threshold_q4:
        flags |= WALL_FLAG_LEFT
    if (front_left_q4 + front_right_q4) >> 1 < front_threshold_q4:
        flags |= WALL_FLAG_FRONT
    if right_q4 < side_threshold_q4:
        flags |= WALL_FLAG_RIGHT
    return flags


class WallSensor:
    def __init__(self) -> None:
        self.history_raw = [[0] * IR_SENSOR_COUNT for _ in range(WALL_AVERAGE_TICKS)]
        self.history_next = 0
        self.history_count = 0
        self.last_slot = 0
        self.params = None  # the parameters of the conversion (those of the last update)
        self.flags = 0

    def update(self, ir_raw, params) -> int:
        """Record this tick's readings; returns this tick's wall flags (bit0 L, bit1 F, bit2 R)."""
        self.params = params
        self.last_slot = self.history_next
        if self.history_count < WALL_AVERAGE_TICKS:
            self.history_count += 1
        self.history_raw[self.last_slot] = [int(r) for r in ir_raw[:IR_SENSOR_COUNT]]
        self.history_next = 0 if self.last_slot + 1 == WALL_AVERAGE_TICKS else self.last_slot + 1
        self.flags = self._verdict(False)
        return self.flags

    def _convert(self, raw: int, sensor: int) -> int:
        a, b, c = CAL_PARAM_NAMES[sensor]
        params = self.params
        return ir_distance_q4(raw, fixed_param(params, a), fixed_param(params, b),
                              fixed_param(params, c))

    def distance_q4(self, sensor: int) -> int:
        """This tick's distance of `sensor`, Q4 mm (0 before the first update)."""
        if self.history_count == 0:
            return 0
        return self._convert(self.history_raw[self.last_slot][sensor], sensor)

    def mean_distance_q4(self, sensor: int) -> int:
        if self.history_count == 0:
            return 0
        total = 0
        for k in range(self.history_count):
            total += self._convert(self.history_raw[k][sensor], sensor)
        return total // self.history_count

    def side_threshold_q4(self) -> int:
        return fixed_param(self.params, "wall_side_threshold_mm")

    def front_threshold_q4(self) -> int:
        return fixed_param(self.params, "wall_front_threshold_mm")

    def _verdict(self, averaged: bool) -> int:
        if self.history_count == 0:
            return 0
        read = self.mean_distance_q4 if averaged else self.distance_q4
        d = [read(i) for i in range(IR_SENSOR_COUNT)]
        return wall_flags_from_distances(d[0], d[1], d[2], d[3], self.side_threshold_q4(),
                                         self.front_threshold_q4())

    def sensed_walls(self) -> int:
        """Wall flags from the averaged readings (what SENSE_UPDATE records)."""
        return self._verdict(True)

    def front_wall_seen(self) -> bool:
        return bool(self.sensed_walls() & WALL_FLAG_FRONT)
