"""IR sensor model: Table 1 of the paper reproduced, calibration, ambient light."""
import math
import random
import statistics
from dataclasses import replace

import pytest

from emulator.maze import Maze
from emulator.physics import ActuatorFrame, RobotConfig, RobotPhysics
from emulator.physics.ir_model import (FIRMWARE_DEFAULT_CALIBRATION, NO_REFLECTION_DISTANCE_MM,
                                       IrCalibration, IrReadingModel, calibration_samples,
                                       fit_calibration, raw_to_distance_mm, signal_counts)

# The paper's Table 1, as printed (cm; a cell "0.8 2" is 0.82): ten readings per ruler distance.
PAPER_TABLE1_CM = {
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
READINGS_PER_ROW = 100  # more than the paper's ten, so the emulated mean is well determined


def emulated_table_via_robot(seed: int) -> dict[int, list[float]]:
    """The paper's experiment in the emulator: the LEFT sensor (gain 1.0) faces a wall at each
    ruler distance; each reading is converted by the firmware's default coefficients (cm)."""
    config = RobotConfig()
    assert config.ir_gain_factors[0] == 1.0
    maze = Maze.bordered(3, 3)
    robot = RobotPhysics(maze, config, seed=seed)
    mount = config.ir_mounts[0]
    table = {}
    for ruler_cm in PAPER_TABLE1_CM:
        # facing North, the LEFT sensor looks West at the west wall's face (x = 6 mm)
        robot.reset_pose(6.0 + mount.left_mm + ruler_cm * 10.0, 90.0, math.pi / 2)
        assert robot.ir_distances_mm()[0] == pytest.approx(ruler_cm * 10.0)
        table[ruler_cm] = [FIRMWARE_DEFAULT_CALIBRATION.distance_mm(robot.sensor_frame().ir_raw[0]) / 10.0
                           for _ in range(READINGS_PER_ROW)]
    return table


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_uncalibrated_readings_reproduce_table1_means_within_the_rows_spread(seed):
    table = emulated_table_via_robot(seed)
    for ruler_cm, paper in PAPER_TABLE1_CM.items():
        paper_mean, paper_sd = statistics.fmean(paper), statistics.stdev(paper)
        emulated_mean = statistics.fmean(table[ruler_cm])
        assert abs(emulated_mean - paper_mean) <= paper_sd, (ruler_cm, emulated_mean, paper_mean, paper_sd)


def test_uncalibrated_readings_have_table1s_bias_and_a_similar_spread():
    table = emulated_table_via_robot(seed=7)
    ratios = []
    for ruler_cm, paper in PAPER_TABLE1_CM.items():
        ratio = statistics.stdev(table[ruler_cm]) / statistics.stdev(paper)
        assert 1 / 3 <= ratio <= 3, (ruler_cm, ratio)
        ratios.append(ratio)
    pooled_paper = math.sqrt(statistics.fmean(statistics.variance(v) for v in PAPER_TABLE1_CM.values()))
    pooled_emulated = math.sqrt(statistics.fmean(statistics.variance(v) for v in table.values()))
    assert 0.7 <= pooled_emulated / pooled_paper <= 1.3
    # the bias the paper saw: reads low beyond 2 cm, 8.4 cm at 10 cm
    assert all(statistics.fmean(table[r]) < r * 0.95 for r in range(3, 11))
    assert statistics.fmean(table[10]) == pytest.approx(8.44, abs=0.25)


def test_table1_error_column_does_not_follow_from_its_averages():
    errors = {r: abs(statistics.fmean(v) - r) / r * 100 for r, v in PAPER_TABLE1_CM.items()}
    assert errors[5] == pytest.approx(23.0, abs=0.1)  # the paper prints 1%
    assert errors[1] == pytest.approx(0.5, abs=0.1)  # the paper prints 22%


def test_calibration_fit_brings_mean_error_under_3_percent():
    rng = random.Random(11)
    model = IrReadingModel()
    rulers_mm = [10.0 * r for r in range(1, 11)]
    raws, dists = calibration_samples(model, rulers_mm, 50, rng)
    fitted = fit_calibration(raws, dists)
    errors_before, errors_after = [], []
    for d in rulers_mm:
        readings = [model.read(d, rng) for _ in range(200)]
        errors_before.append(abs(statistics.fmean(FIRMWARE_DEFAULT_CALIBRATION.distance_mm(r) for r in readings) - d) / d)
        errors_after.append(abs(statistics.fmean(fitted.distance_mm(r) for r in readings) - d) / d)
    assert statistics.fmean(errors_after) < 0.03
    assert statistics.fmean(errors_before) > 0.10


def test_calibration_fit_recovers_exact_coefficients_from_noise_free_data():
    truth = IrCalibration(a=700.0, b=0.45, c=-20.0)
    raws = [5.0, 10.0, 20.0, 40.0, 80.0, 160.0, 320.0, 640.0]
    dists = [truth.distance_mm(r) for r in raws]
    fitted = fit_calibration(raws, dists)
    assert fitted.a == pytest.approx(700.0, rel=1e-3)
    assert fitted.b == pytest.approx(0.45, rel=1e-3)
    assert fitted.c == pytest.approx(-20.0, abs=0.05)


def test_each_robot_sensor_is_biased_differently_and_calibration_removes_it():
    config = RobotConfig()
    rng = random.Random(3)
    rulers_mm = [10.0 * r for r in range(1, 11)]
    for gain in config.ir_gain_factors:
        model = IrReadingModel(gain=gain)
        fitted = fit_calibration(*calibration_samples(model, rulers_mm, 50, rng))
        errors = [abs(statistics.fmean(fitted.distance_mm(model.read(d, rng)) for _ in range(200)) - d) / d
                  for d in rulers_mm]
        assert statistics.fmean(errors) < 0.03, gain


@pytest.mark.parametrize("raws, dists, message", [
    ([100, 200], [10.0], "2 raw samples but 1 distances"),
    ([100, 200, 300], [10.0, 20.0, -1.0], "distance #2 is -1.0 mm"),
    ([100, 200, 0], [10.0, 20.0, 30.0], "3 or more distinct distances"),
])
def test_calibration_fit_rejects_bad_input_with_a_clear_message(raws, dists, message):
    with pytest.raises(ValueError, match=message):
        fit_calibration(raws, dists)


def test_conversion_of_no_reflection_is_the_no_wall_distance():
    assert raw_to_distance_mm(0, 660.0, 0.5, -14.0) == NO_REFLECTION_DISTANCE_MM
    assert raw_to_distance_mm(-3, 660.0, 0.5, -14.0) == NO_REFLECTION_DISTANCE_MM
    assert raw_to_distance_mm(400, 660.0, 0.5, -14.0) == pytest.approx(660.0 / 20.0 - 14.0)


def test_response_falls_with_distance_and_vanishes_beyond_range():
    values = [signal_counts(d) for d in range(0, 300, 5)]
    assert all(a > b for a, b in zip(values, values[1:]))
    model = IrReadingModel(adc_noise_counts=0.0, distance_jitter_mm=0.0)
    assert model.read(350.0, random.Random(0)) == 0
    assert model.read(0.0, random.Random(0)) == 1023  # saturated against the wall


def test_ambient_light_is_rejected_by_the_difference_and_biases_without_it():
    rng = random.Random(5)
    d = 60.0
    dark = statistics.fmean(IrReadingModel().read(d, rng) for _ in range(300))
    lit = statistics.fmean(IrReadingModel(ambient_counts=300.0).read(d, rng) for _ in range(300))
    on_only = statistics.fmean(IrReadingModel(ambient_counts=300.0, difference_enabled=False).read(d, rng)
                               for _ in range(300))
    assert lit == pytest.approx(dark, rel=0.05)  # the on-off difference rejects it
    assert on_only > dark + 250  # without it, the reading is biased (the wall seems nearer)
    assert FIRMWARE_DEFAULT_CALIBRATION.distance_mm(on_only) < 0.6 * FIRMWARE_DEFAULT_CALIBRATION.distance_mm(dark)
    steady = IrReadingModel(distance_jitter_mm=0.0)
    lit_noise = statistics.stdev(replace(steady, ambient_counts=300.0).read(d, rng) for _ in range(300))
    dark_noise = statistics.stdev(steady.read(d, rng) for _ in range(300))
    assert lit_noise > dark_noise  # shot noise of the ambient light remains


def test_bright_ambient_light_saturates_the_adc_and_hides_the_wall():
    rng = random.Random(5)
    near = 20.0
    dark = statistics.fmean(IrReadingModel().read(near, rng) for _ in range(100))
    blinding = statistics.fmean(IrReadingModel(ambient_counts=1000.0).read(near, rng) for _ in range(100))
    assert dark > 300
    assert blinding < 30  # emitter-on and -off both clip at 1023: no difference left


def test_robot_ambient_setting_changes_the_frames():
    maze = Maze.bordered(3, 3)
    robot = RobotPhysics(maze, RobotConfig(ir_difference_enabled=False), seed=1)
    before = statistics.fmean(robot.sensor_frame().ir_raw[0] for _ in range(50))
    robot.ambient_counts = 200.0
    after = statistics.fmean(robot.sensor_frame().ir_raw[0] for _ in range(50))
    assert after > before + 150
    with pytest.raises(ValueError, match="ambient_counts"):
        robot.ambient_counts = -1.0
    robot.step(ActuatorFrame(0, 0), 0.016)


def test_the_models_copy_of_table1_is_the_papers():
    from emulator.physics.paper_table1 import TABLE1_READINGS_CM
    assert TABLE1_READINGS_CM == PAPER_TABLE1_CM
