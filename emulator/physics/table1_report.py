"""Prints the paper's Table 1 beside the emulated sensor's (uncalibrated and calibrated).

Run: `python -m emulator.physics.table1_report [--seed N] [--readings N]`. The emulated rows
come from the full chain: the LEFT sensor of a RobotPhysics robot faces a wall at each ruler
distance (ray cast), reads with noise, and the firmware's default conversion prints cm; then
the calibration fit on those readings and its per-row error.
"""
from __future__ import annotations

import argparse
import math
import statistics

from emulator.maze import Maze
from emulator.physics.config import RobotConfig
from emulator.physics.ir_model import FIRMWARE_DEFAULT_CALIBRATION, fit_calibration
from emulator.physics.paper_table1 import (TABLE1_PRINTED_AVERAGE_CM, TABLE1_PRINTED_ERROR_PERCENT,
                                           TABLE1_READINGS_CM, computed_error_percent, row_mean_cm,
                                           row_stdev_cm)
from emulator.physics.robot import RobotPhysics


def emulated_raw_rows(seed: int, readings: int) -> dict[int, list[int]]:
    config = RobotConfig()
    robot = RobotPhysics(Maze.bordered(3, 3), config, seed=seed)
    left_mm = config.ir_mounts[0].left_mm
    rows = {}
    for ruler_cm in TABLE1_READINGS_CM:
        robot.reset_pose(6.0 + left_mm + ruler_cm * 10.0, 90.0, math.pi / 2)
        rows[ruler_cm] = [robot.sensor_frame().ir_raw[0] for _ in range(readings)]
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--readings", type=int, default=10, help="readings per ruler distance (paper: 10)")
    args = parser.parse_args(argv)
    rows = emulated_raw_rows(args.seed, args.readings)
    raws = [r for ruler in rows for r in rows[ruler]]
    dists = [ruler * 10.0 for ruler in rows for _ in rows[ruler]]
    fitted = fit_calibration(raws, dists)
    print(f"| ruler cm | paper mean (printed) | paper sd | paper error: printed / computed "
          f"| emulated mean | emulated sd | emulated error | calibrated mean | calibrated error |")
    print("|---|---|---|---|---|---|---|---|---|")
    errors = []
    for ruler, raw in rows.items():
        uncal = [FIRMWARE_DEFAULT_CALIBRATION.distance_mm(r) / 10 for r in raw]
        cal = [fitted.distance_mm(r) / 10 for r in raw]
        cal_error = abs(statistics.fmean(cal) - ruler) / ruler * 100
        errors.append(cal_error)
        print(f"| {ruler} | {row_mean_cm(ruler):.3f} ({TABLE1_PRINTED_AVERAGE_CM[ruler]:.2f}) "
              f"| {row_stdev_cm(ruler):.3f} | {TABLE1_PRINTED_ERROR_PERCENT[ruler]}% / "
              f"{computed_error_percent(ruler):.1f}% | {statistics.fmean(uncal):.3f} "
              f"| {statistics.stdev(uncal):.3f} | {abs(statistics.fmean(uncal) - ruler) / ruler * 100:.1f}% "
              f"| {statistics.fmean(cal):.3f} | {cal_error:.1f}% |")
    print(f"\nfitted: a = {fitted.a:.2f}, b = {fitted.b:.4f}, c = {fitted.c:.2f} "
          f"(defaults a = {FIRMWARE_DEFAULT_CALIBRATION.a}, b = {FIRMWARE_DEFAULT_CALIBRATION.b}, "
          f"c = {FIRMWARE_DEFAULT_CALIBRATION.c}); calibrated mean absolute error over 1-10 cm: "
          f"{statistics.fmean(errors):.2f}% ({args.readings} readings per distance, seed {args.seed})")


if __name__ == "__main__":
    main()
