"""A LiPo battery pack: open-circuit voltage from the state of charge, internal resistance.

The terminal voltage under a load current is `ocv - R_internal * I`; the charge drawn lowers the
state of charge. The per-cell curve is a typical LiPo discharge curve at low rate.
"""
from __future__ import annotations

import bisect

# (state of charge, open-circuit volts per cell), typical LiPo at low discharge rate
LIPO_CELL_OCV_CURVE: tuple[tuple[float, float], ...] = (
    (0.00, 3.30), (0.05, 3.50), (0.10, 3.60), (0.20, 3.70), (0.40, 3.78),
    (0.60, 3.87), (0.80, 4.00), (0.90, 4.08), (1.00, 4.20),
)
_SOC = [p[0] for p in LIPO_CELL_OCV_CURVE]
_OCV = [p[1] for p in LIPO_CELL_OCV_CURVE]


def cell_open_circuit_v(charge_fraction: float) -> float:
    soc = min(max(charge_fraction, 0.0), 1.0)
    k = min(max(bisect.bisect_right(_SOC, soc), 1), len(_SOC) - 1)
    w = (soc - _SOC[k - 1]) / (_SOC[k] - _SOC[k - 1])
    return _OCV[k - 1] + w * (_OCV[k] - _OCV[k - 1])


class Battery:
    """State of one pack: charge drawn (C) and the open-circuit voltage it implies."""

    def __init__(self, cells: int, capacity_mah: float, internal_resistance_ohm: float,
                 initial_charge_fraction: float) -> None:
        self.cells = cells
        self.capacity_c = capacity_mah * 3.6
        self.internal_resistance_ohm = internal_resistance_ohm
        self.initial_charge_fraction = initial_charge_fraction
        self.charge_drawn_c = 0.0
        self.open_circuit_v = cells * cell_open_circuit_v(initial_charge_fraction)
        self.next_refresh_c = self.REFRESH_C

    REFRESH_C = 0.036  # the open-circuit voltage is re-read every 0.01 mAh (it moves ~0.03 mV)

    @property
    def charge_fraction(self) -> float:
        return self.initial_charge_fraction - self.charge_drawn_c / self.capacity_c

    def draw(self, current_a: float, dt_s: float) -> None:
        self.charge_drawn_c += current_a * dt_s
        if self.charge_drawn_c >= self.next_refresh_c or self.charge_drawn_c < 0:
            self.refresh()

    def refresh(self) -> None:
        self.open_circuit_v = self.cells * cell_open_circuit_v(self.charge_fraction)
        self.next_refresh_c = self.charge_drawn_c + self.REFRESH_C
