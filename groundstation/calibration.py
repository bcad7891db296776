"""IR sensor calibration, the paper's Table 1 done properly (no UI here; the TUI drives it).

For each ruler distance the robot is placed and N samples per sensor are taken. The table shows
the readings P1..PN converted to centimetres by the board's current model, their average and
the error |average - ruler| / ruler (computed, not copied: Table 1's own Error column does not
follow from its averages). Then the distance model `distance_mm = a * raw ** -b + c` is fitted
per sensor, with its residuals, and the coefficients go to the board's parameters
`ir{N}_cal_a/_b/_c` (then EEPROM), to a JSON file, and the table to CSV.
"""
from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from emulator.physics.ir_model import fit_calibration, raw_to_distance_mm

SENSOR_NAMES = ("LEFT", "FRONT_LEFT", "FRONT_RIGHT", "RIGHT")
DEFAULT_DISTANCES_CM = tuple(float(d) for d in range(1, 11))
DEFAULT_SAMPLES = 10


@dataclass
class TableRow:
    ruler_cm: float
    readings_cm: list[float]
    average_cm: float
    error_pct: float


@dataclass
class SensorFit:
    coefficients: tuple[float, float, float]    # a, b, c
    residuals_mm: list[tuple[float, float]]     # (ruler_mm, mean residual mm)
    mean_abs_error_pct: float


def parse_distances(text: str) -> tuple[float, ...]:
    """'1,2,3' or '1-10' (whole centimetres) -> distances in cm; ValueError says what is wrong."""
    text = text.strip()
    if "-" in text and "," not in text:
        low, _, high = text.partition("-")
        try:
            low_cm, high_cm = int(low), int(high)
        except ValueError:
            raise ValueError(f"{text!r}: a range is two whole numbers like 1-10") from None
        if not 0 < low_cm < high_cm:
            raise ValueError(f"{text!r}: the range must run upwards from above 0")
        return tuple(float(d) for d in range(low_cm, high_cm + 1))
    try:
        distances = tuple(float(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise ValueError(f"{text!r}: give distances in cm separated by commas") from None
    if not distances or any(not math.isfinite(d) or d <= 0 for d in distances):
        raise ValueError(f"{text!r}: every distance must be a positive number of cm")
    if len(set(distances)) != len(distances):
        raise ValueError(f"{text!r}: a distance is listed twice")
    return distances


@dataclass
class CalibrationSession:
    distances_cm: tuple[float, ...] = DEFAULT_DISTANCES_CM
    samples_per_distance: int = DEFAULT_SAMPLES
    # coefficients the readings are shown with: the board's current model, per sensor
    model: list[tuple[float, float, float]] = field(default_factory=lambda: [(1.0, 0.0, 0.0)] * 4)
    raw: dict[float, list[tuple[int, int, int, int]]] = field(default_factory=dict)
    fits: list[SensorFit] | None = None

    def record(self, ruler_cm: float, samples: list[tuple[int, int, int, int]]) -> None:
        """Store the raw samples (one 4-tuple per sample) taken at a ruler distance."""
        if ruler_cm not in self.distances_cm:
            raise ValueError(f"{ruler_cm} cm is not one of the session's distances")
        self.raw[ruler_cm] = [tuple(s) for s in samples]
        self.fits = None

    def next_distance(self) -> float | None:
        return next((d for d in self.distances_cm if d not in self.raw), None)

    @property
    def complete(self) -> bool:
        return self.next_distance() is None

    def reading_cm(self, sensor: int, raw: int, model=None) -> float:
        a, b, c = (model or self.model)[sensor]
        return raw_to_distance_mm(raw, a, b, c) / 10.0

    def table(self, sensor: int, model=None) -> list[TableRow]:
        """Table 1's rows for one sensor: readings in cm, average, error %."""
        rows = []
        for ruler_cm in self.distances_cm:
            samples = self.raw.get(ruler_cm)
            if not samples:
                continue
            readings = [self.reading_cm(sensor, s[sensor], model) for s in samples]
            average = sum(readings) / len(readings)
            rows.append(TableRow(ruler_cm, readings, average,
                                 abs(average - ruler_cm) / ruler_cm * 100.0))
        return rows

    def mean_abs_error_pct(self, sensor: int, model=None) -> float:
        rows = self.table(sensor, model)
        return sum(r.error_pct for r in rows) / len(rows) if rows else float("nan")

    def fit(self) -> list[SensorFit]:
        """Fit the distance model per sensor from every sample; needs two distances at least."""
        if len(self.raw) < 2:
            raise ValueError("sample at least two distances before fitting")
        fits = []
        for sensor in range(4):
            raws, truths_mm = [], []
            for ruler_cm, samples in self.raw.items():
                for s in samples:
                    raws.append(s[sensor])
                    truths_mm.append(ruler_cm * 10.0)
            fitted = fit_calibration(raws, truths_mm)
            coefficients = (float(fitted.a), float(fitted.b), float(fitted.c))
            model = list(self.model)
            model[sensor] = coefficients
            residuals = [(row.ruler_cm * 10.0, (row.average_cm - row.ruler_cm) * 10.0)
                         for row in self.table(sensor, model)]
            fits.append(SensorFit(coefficients, residuals, self.mean_abs_error_pct(sensor, model)))
        self.fits = fits
        return fits

    def fitted_model(self) -> list[tuple[float, float, float]]:
        if self.fits is None:
            raise ValueError("no fit yet")
        return [f.coefficients for f in self.fits]

    def param_values(self) -> dict[str, float]:
        """The board parameters that hold the fitted model."""
        values = {}
        for sensor, (a, b, c) in enumerate(self.fitted_model()):
            values.update({f"ir{sensor}_cal_a": a, f"ir{sensor}_cal_b": b, f"ir{sensor}_cal_c": c})
        return values

    def save(self, path: str | Path) -> None:
        """The calibration as JSON: distances, raw samples, the fitted model and its errors."""
        document = {
            "model": "distance_mm = a * raw ** -b + c",
            "distances_cm": list(self.distances_cm),
            "samples_per_distance": self.samples_per_distance,
            "raw": {str(d): [list(s) for s in samples] for d, samples in self.raw.items()},
            "sensors": [
                {"name": SENSOR_NAMES[i], "a": f.coefficients[0], "b": f.coefficients[1],
                 "c": f.coefficients[2], "mean_abs_error_pct": f.mean_abs_error_pct}
                for i, f in enumerate(self.fits or [])
            ],
            "params": self.param_values() if self.fits else {},
        }
        Path(path).write_text(json.dumps(document, indent=1) + "\n")

    def export_csv(self, path: str | Path, model=None) -> None:
        """Table 1 for every sensor: sensor, ruler, P1..PN, average, error %."""
        columns = max((len(s) for s in self.raw.values()), default=self.samples_per_distance)
        with open(path, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(["sensor", "ruler_cm"] + [f"P{i + 1}" for i in range(columns)]
                            + ["average_cm", "error_pct"])
            for sensor in range(4):
                for row in self.table(sensor, model):
                    writer.writerow([SENSOR_NAMES[sensor], f"{row.ruler_cm:g}"]
                                    + [f"{r:.2f}" for r in row.readings_cm]
                                    + [f"{row.average_cm:.2f}", f"{row.error_pct:.1f}"])
