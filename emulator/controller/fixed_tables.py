"""The integer tables of the controller's arithmetic, computed here once for both sides: the
firmware's copies are generated from these (`python arduino/tools/gen_ir_tables.py` writes
arduino/micromouse/ir_tables.h; a test checks it is current).

- `IR_LOG2_DEV_Q18`, `IR_EXP2_DEV_Q18`: at the 66 nodes x = i/64 (i = 0..65), how far log2(1 + x)
  and 2**x - 1 depart from the straight line y = x, times 2**18, rounded. The IR conversion
  (`ir_conversion.py`, `walls.cpp`) interpolates them quadratically (Newton's forward form through
  nodes i, i+1, i+2, hence the two nodes past x = 1). Storing the departure instead of the value
  keeps two more bits in an int16.
- `SINE_Q14`: sin(i/256 of a turn) * 2**14, rounded, for i = 0..64 (a quarter wave); the
  odometry interpolates it linearly.
"""
from __future__ import annotations

import math

IR_TABLE_INTERVALS = 64  # nodes per unit of x (a power of two: the input splits with shifts)
IR_TABLE_NODES = IR_TABLE_INTERVALS + 2
IR_TABLE_SCALE = 2 ** 18
SINE_TABLE_STEPS = 64  # per quarter turn
SINE_SCALE = 2 ** 14


def _departures(function) -> tuple[int, ...]:
    rows = tuple(round((function(i / IR_TABLE_INTERVALS) - i / IR_TABLE_INTERVALS) * IR_TABLE_SCALE)
                 for i in range(IR_TABLE_NODES))
    assert all(-32768 <= v <= 32767 for v in rows)
    return rows


IR_LOG2_DEV_Q18 = _departures(lambda x: math.log2(1 + x))
IR_EXP2_DEV_Q18 = _departures(lambda x: 2 ** x - 1)
SINE_Q14 = tuple(round(math.sin(i / SINE_TABLE_STEPS * math.pi / 2) * SINE_SCALE)
                 for i in range(SINE_TABLE_STEPS + 1))
