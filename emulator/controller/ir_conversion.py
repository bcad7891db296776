"""The IR conversion in integers: distance = a * raw**(-b) + c (the shared calibration model of
docs/PHYSICS.md) with a and c in Q4 mm and b in Q12, the result in Q4 mm clamped to 0..1000 mm
(raw 0: no reflection, 1000 mm). C++ mirror: `walls.cpp` (the same operations, the same tables).

raw**(-b) = 2**(-y) with y = b * log2(raw): raw = 2**e * m with m in [1, 2), log2(m) from
IR_LOG2_DEV_Q18; y in Q16 = n + f; 2**(-y) = 2**-(n + 1) * 2**(1 - f) with 2**(1 - f) from
IR_EXP2_DEV_Q18. Within about 1e-4 of the float model (tests/test_firmware_native_walls.py).
"""
from __future__ import annotations

from emulator.controller.fixed_tables import IR_EXP2_DEV_Q18, IR_LOG2_DEV_Q18

NO_REFLECTION_Q4 = 1000 << 4


def table_q16(table, u: int) -> int:
    """65536 * f(u / 65536) for u in [0, 65536), f(x) = x + the table's departure, by Newton's
    forward quadratic through the nodes i, i + 1, i + 2 of u's interval (units of 2**-34)."""
    i = u >> 10
    s_q16 = (u << 6) & 0xFFFF
    g0, g1, g2 = table[i], table[i + 1], table[i + 2]
    d1 = g1 - g0
    d2 = g2 - 2 * g1 + g0
    s_q8 = s_q16 >> 8
    spread_q16 = s_q8 * (255 - s_q8)
    departure_q34 = g0 * 65536 + d1 * s_q16 - ((d2 * spread_q16) >> 1)
    departure_q16 = ((departure_q34 + (1 << 17)) >> 16) >> 2
    return u + departure_q16


def ir_distance_q4(raw: int, a_q4: int, b_q12: int, c_q4: int) -> int:
    if raw == 0:
        return NO_REFLECTION_Q4
    e = 15
    m = raw
    while not m & 0x8000:  # normalise: m = raw * 2**(15 - e) in [2**15, 2**16)
        m <<= 1
        e -= 1
    log2_q16 = (e << 16) + table_q16(IR_LOG2_DEV_Q18, (m << 1) & 0xFFFF)
    y_q16 = (b_q12 * (log2_q16 >> 4) + (1 << 7)) >> 8  # Q12 * Q12 = Q24
    n = y_q16 >> 16
    f = y_q16 & 0xFFFF
    # 2**(1 - f) in Q15 (f = 0: 2**-n = 2 * 2**-(n + 1))
    mantissa_q15 = 1 << 16 if f == 0 else (65536 + table_q16(IR_EXP2_DEV_Q18, 65536 - f)) >> 1
    power_term_q4 = (a_q4 * mantissa_q15) >> (n + 16) if n < 32 else 0
    distance_q4 = power_term_q4 + c_q4
    return min(max(distance_q4, 0), NO_REFLECTION_Q4)
