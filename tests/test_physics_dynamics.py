"""Robot dynamics: motors, TB6612 modes, battery and energy, tyre slip, encoders, determinism."""
import math

import pytest

from emulator.maze import Maze
from emulator.physics import ActuatorFrame, MotorMode, RobotConfig, RobotPhysics

TICK_S = 0.016  # the paper's control period


def open_floor() -> Maze:
    return Maze.bordered(16, 16)


def drive(robot: RobotPhysics, pwm_profile, ticks: int, dt: float = TICK_S) -> list:
    frames = []
    for k in range(ticks):
        left, right = pwm_profile(k)
        robot.step(ActuatorFrame(int(left), int(right)), dt)
        frames.append(robot.sensor_frame())
    return frames


def paper_ramp(k: int, top: float = 255.0) -> tuple[float, float]:
    pwm = min(30.0 + 0.5 * k, top)  # start 30 PWM, +0.5 per 16 ms iteration
    return pwm, pwm


def full_step(k: int) -> tuple[float, float]:
    return 255.0, 255.0


def test_same_seed_same_run_and_dt_split_does_not_matter():
    a, b = RobotPhysics(open_floor(), seed=5), RobotPhysics(open_floor(), seed=5)
    frames_a = drive(a, lambda k: (120, 100), 100)
    frames_b = []
    for k in range(100):  # the same commands, stepped 1 ms at a time
        for _ in range(16):
            b.step(ActuatorFrame(120, 100), 0.001)
        frames_b.append(b.sensor_frame())
    assert frames_a == frames_b
    assert a.pose == pytest.approx(b.pose)
    other = RobotPhysics(open_floor(), seed=6)
    frames_other = drive(other, lambda k: (120, 100), 100)
    assert [f.encoder_left for f in frames_other] == [f.encoder_left for f in frames_a]  # dynamics
    assert [f.ir_raw for f in frames_other] != [f.ir_raw for f in frames_a]  # sensor noise differs


def test_any_dt_works_including_odd_ones():
    robot = RobotPhysics(open_floor())
    robot.step(ActuatorFrame(100, 100), 0.0163)
    robot.step(ActuatorFrame(100, 100), 0.0001)
    assert robot.time_s == pytest.approx(0.0164)
    for bad in (-0.001, math.nan, math.inf):
        with pytest.raises(ValueError, match="dt_s"):
            robot.step(ActuatorFrame(0, 0), bad)


def test_hard_start_slips_much_more_than_the_papers_ramp():
    hard, ramp = RobotPhysics(open_floor()), RobotPhysics(open_floor())
    drive(hard, full_step, 60)
    drive(ramp, paper_ramp, 60)
    assert hard.slip_distance_mm > 20.0  # a real wheel spin
    assert hard.slip_distance_mm > 20 * ramp.slip_distance_mm
    assert ramp.slip_distance_mm < 1.0  # only the tyres' creep


def test_encoders_count_wheel_rotation_so_slip_becomes_encoder_error():
    for profile, max_error_mm in ((paper_ramp, 1.0), (full_step, None)):
        robot = RobotPhysics(open_floor())
        start_y = robot.pose.y_mm
        frames = drive(robot, profile, 40)
        encoder_mm = (frames[-1].encoder_left + frames[-1].encoder_right) / 2 * robot.config.mm_per_encoder_count
        ground_mm = robot.pose.y_mm - start_y
        error = encoder_mm - ground_mm
        if max_error_mm is not None:
            assert abs(error) < max_error_mm
        else:
            assert error > 15.0  # the wheels turned further than the robot went
            assert error == pytest.approx(robot.slip_distance_mm / 2, rel=0.1, abs=2 * robot.config.mm_per_encoder_count)


def test_encoders_are_quantised_cumulative_and_forward_positive():
    robot = RobotPhysics(open_floor())
    frames = drive(robot, lambda k: (80, 80), 30)
    counts = [f.encoder_left for f in frames]
    assert all(isinstance(c, int) for c in counts)
    assert counts == sorted(counts) and counts[-1] > 100
    frames = drive(robot, lambda k: (-80, -80), 80)
    assert frames[-1].encoder_left < counts[-1] and frames[-1].encoder_right < 0
    assert robot.config.encoder_counts_per_wheel_rev == 420
    revolutions = robot.left.angle_rad / (2 * math.pi)
    assert frames[-1].encoder_left == math.floor(revolutions * 420)


def test_speed_has_a_first_order_response_without_overshoot():
    robot = RobotPhysics(open_floor())
    speeds = []
    for _ in range(400):
        robot.step(ActuatorFrame(60, 60), 0.001)
        speeds.append(robot.forward_speed_mm_s)
    final = speeds[-1]
    assert all(b >= a - 1e-6 for a, b in zip(speeds, speeds[1:]))  # monotone, no overshoot
    tau_ms = next(k for k, s in enumerate(speeds) if s >= 0.632 * final)
    three_tau = next(k for k, s in enumerate(speeds) if s >= 0.95 * final)
    assert 10 <= tau_ms <= 80
    assert three_tau == pytest.approx(3 * tau_ms, rel=0.35)
    assert robot.slip_distance_mm < 0.5


def test_top_speed_follows_the_motor_and_battery():
    config = RobotConfig()
    robot = RobotPhysics(open_floor(), config)
    robot.reset_pose(90.0, 90.0, 0.0)  # along the south row: 16 cells of run-up
    drive(robot, lambda k: (min(30 + 5 * k, 255),) * 2, 100)  # a quick ramp: no wheel spin
    no_load_mm_s = config.wheel_no_load_speed_rpm / 60 * math.pi * config.wheel_diameter_mm
    expected = no_load_mm_s * robot.battery_voltage_v / config.motor_rated_voltage_v
    assert robot.forward_speed_mm_s == pytest.approx(expected, rel=0.12)
    half = RobotPhysics(open_floor(), config)
    half.reset_pose(90.0, 90.0, 0.0)
    drive(half, lambda k: (128, 128), 150)
    assert half.forward_speed_mm_s == pytest.approx(robot.forward_speed_mm_s / 2, rel=0.12)


def test_reverse_pwm_drives_backwards_and_opposite_pwm_turns_in_place():
    robot = RobotPhysics(open_floor())
    robot.reset_pose(990.0, 990.0, math.pi / 2)
    drive(robot, lambda k: (-100, -100), 30)
    assert robot.pose.y_mm < 940 and robot.pose.x_mm == pytest.approx(990.0)
    robot.reset_pose(990.0, 990.0, math.pi / 2)
    before = robot.sensor_frame()
    frames = drive(robot, lambda k: (-70, 70), 30)
    assert robot.pose.theta_rad > math.pi / 2 + 0.5  # counter-clockwise = turning left
    assert math.hypot(robot.pose.x_mm - 990.0, robot.pose.y_mm - 990.0) < 1.0
    assert frames[-1].encoder_left - before.encoder_left < 0 < frames[-1].encoder_right - before.encoder_right


def test_short_brake_stops_sooner_than_coasting():
    distances = {}
    for mode in (MotorMode.SHORT_BRAKE, MotorMode.STOP):
        robot = RobotPhysics(open_floor())
        drive(robot, lambda k: paper_ramp(k, 150), 100)
        y0 = robot.pose.y_mm
        for _ in range(100):
            robot.step(ActuatorFrame(0, 0, mode, mode), TICK_S)
        assert robot.forward_speed_mm_s == pytest.approx(0.0, abs=1e-6)
        distances[mode] = robot.pose.y_mm - y0
    assert distances[MotorMode.SHORT_BRAKE] < 0.5 * distances[MotorMode.STOP]
    # DRIVE at PWM 0 is a short brake on the TB6612FNG (PWM low = brake)
    robot = RobotPhysics(open_floor())
    drive(robot, lambda k: paper_ramp(k, 150), 100)
    y0 = robot.pose.y_mm
    for _ in range(100):
        robot.step(ActuatorFrame(0, 0), TICK_S)
    assert robot.pose.y_mm - y0 == pytest.approx(distances[MotorMode.SHORT_BRAKE], rel=0.01)


def test_battery_sags_under_load_and_energy_is_the_integral_of_v_times_i():
    config = RobotConfig()
    robot = RobotPhysics(open_floor(), config)
    rest_mv = robot.sensor_frame().battery_mv
    integral_j = 0.0
    for k in range(600):
        pwm = 255 if k < 300 else -255 if k < 400 else 0
        robot.step(ActuatorFrame(pwm, pwm), 0.001)
        integral_j += robot.battery_voltage_v * robot.battery_current_a * 0.001
        if k == 0:
            loaded_mv = robot.sensor_frame().battery_mv
            assert robot.battery_current_a > 1.0  # two stalled N20s
            assert rest_mv - loaded_mv == pytest.approx(
                1000 * config.battery_internal_resistance_ohm * (robot.battery_current_a - config.logic_current_a), rel=0.05)
    assert robot.battery_energy_j == pytest.approx(integral_j, rel=1e-9)
    logic_j = config.logic_current_a * 0.6 * robot.battery_voltage_v
    assert robot.battery_energy_j == pytest.approx(robot.motor_energy_j + logic_j, rel=0.01)
    assert robot.battery.charge_fraction < config.battery_initial_charge_fraction


@pytest.mark.parametrize("profile", [paper_ramp, full_step])
def test_energy_drawn_by_the_motors_equals_losses_plus_kinetic_energy(profile):
    robot = RobotPhysics(open_floor())
    drive(robot, profile, 50)
    for _ in range(40):
        robot.step(ActuatorFrame(0, 0), TICK_S)  # short brake to rest
    wheels = (robot.left, robot.right)
    losses = sum(w.copper_loss_j + w.gear_loss_j + w.friction_loss_j + w.tyre_loss_j for w in wheels)
    assert robot.collisions == []
    assert robot.motor_energy_j == pytest.approx(losses + robot.kinetic_energy_j + robot.collision_loss_j, rel=0.01)
    assert all(w.tyre_loss_j >= 0 and w.gear_loss_j >= 0 for w in wheels)


def test_short_brake_draws_nothing_from_the_battery_and_coasting_no_current():
    robot = RobotPhysics(open_floor())
    drive(robot, lambda k: paper_ramp(k, 150), 60)
    robot.step(ActuatorFrame(0, 0, MotorMode.SHORT_BRAKE, MotorMode.SHORT_BRAKE), 0.001)
    assert robot.left.battery_current_a == 0.0 and robot.left.motor_current_a < -0.05  # braking current
    robot.step(ActuatorFrame(0, 0, MotorMode.STOP, MotorMode.STOP), 0.001)
    assert robot.left.motor_current_a == 0.0 and robot.battery_current_a == pytest.approx(0.05)


def test_bad_frames_and_configs_are_refused_with_the_field_named():
    with pytest.raises(ValueError, match="pwm_left = 256"):
        ActuatorFrame(256, 0)
    with pytest.raises(ValueError, match="mode_right = 3"):
        ActuatorFrame(0, 0, 0, 3)
    with pytest.raises(ValueError, match="body_length_mm = 170.0 exceeds the 168 mm rule"):
        RobotConfig(body_length_mm=170.0)
    with pytest.raises(ValueError, match="mass_kg"):
        RobotConfig(mass_kg=0.0)
