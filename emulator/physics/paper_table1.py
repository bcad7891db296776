"""The paper's Table 1: IR distance printed by its uncalibrated firmware against a ruler.

Ten readings (cm) at each ruler distance 1..10 cm, as printed in the paper (cells like "0.8 2"
read as 0.82), with the paper's printed Average and Error columns. The printed averages of the
2 cm and 9 cm rows differ from the mean of their readings (1.844 and 7.428), and the Error column
does not follow from the averages at all: `computed_error_percent` gives |average - ruler| / ruler.
"""
from __future__ import annotations

import statistics

TABLE1_READINGS_CM: dict[int, tuple[float, ...]] = {
    1: (0.82, 1.03, 0.92, 1.01, 1.11, 1.21, 1.06, 1.11, 0.94, 0.84),
    2: (1.55, 1.61, 1.53, 1.63, 2.07, 1.77, 2.68, 1.83, 2.09, 1.68),
    3: (2.55, 2.81, 2.43, 2.64, 2.78, 2.78, 2.66, 2.52, 2.74, 2.58),
    4: (3.17, 3.49, 3.09, 3.71, 3.25, 3.55, 3.49, 3.33, 3.28, 3.16),
    5: (3.83, 4.07, 3.75, 3.94, 4.15, 3.64, 4.03, 3.71, 3.48, 3.92),
    6: (4.77, 4.66, 4.61, 4.18, 5.37, 4.98, 5.21, 4.62, 5.05, 4.63),
    7: (6.07, 5.49, 6.01, 5.75, 5.93, 6.01, 5.96, 6.02, 5.76, 6.06),
    8: (6.86, 6.62, 6.63, 6.96, 7.04, 6.76, 6.55, 6.69, 6.82, 6.83),
    9: (7.59, 7.71, 7.28, 7.58, 7.47, 7.17, 7.12, 7.51, 7.43, 7.42),
    10: (8.67, 8.25, 8.73, 8.33, 8.37, 8.68, 8.24, 8.07, 8.41, 8.61),
}
TABLE1_PRINTED_AVERAGE_CM: dict[int, float] = {
    1: 1.00, 2: 1.86, 3: 2.64, 4: 3.35, 5: 3.85, 6: 4.81, 7: 5.90, 8: 6.77, 9: 7.48, 10: 8.43,
}
TABLE1_PRINTED_ERROR_PERCENT: dict[int, float] = {
    1: 22, 2: 20, 3: 4, 4: 6, 5: 1, 6: 1, 7: 3, 8: 1, 9: 1, 10: 3,
}


def row_mean_cm(ruler_cm: int) -> float:
    return statistics.fmean(TABLE1_READINGS_CM[ruler_cm])


def row_stdev_cm(ruler_cm: int) -> float:
    """Sample standard deviation (n - 1) of a row's ten readings."""
    return statistics.stdev(TABLE1_READINGS_CM[ruler_cm])


def computed_error_percent(ruler_cm: int) -> float:
    """|mean of the readings - ruler| / ruler, in percent (what the Error column should say)."""
    return abs(row_mean_cm(ruler_cm) - ruler_cm) / ruler_cm * 100.0
