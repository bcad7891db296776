"""Single moves of the emulated robot, measured against the physics' true pose.

`MoveRig` couples `emulator.physics.RobotPhysics` with the controller's own motion code
(`emulator.controller.motion.Motion`, `Odometry`, `WallSensor`, `RobotGeometry`), ticked exactly
as the state machine ticks them in EXECUTE_FORWARD / EXECUTE_TURN, but one move at a time: the
robot is put at rest in a cell centre, the move is started with `forward_init` / `turn_init`,
and the rig ticks until the motion is done and the robot stands still. The result holds the
final pose error against the ideal end pose (from the true pose of the physics, not odometry),
the wheel slip and the energy drawn during the move, and optionally every tick (`MoveTrace`).

The step baseline (`step_baseline_params`) is the same controller with the trapezoid given nothing
to ramp: `profile_start_pwm` at or above the cruise speed makes the profile start at the cruise
PWM and keeps its deceleration floor there, so the PWM steps from 0 to the cruise at once and the
motion's final short brake stops the robot. Two baselines: "full" (the issue's: the cruise PWMs
`profile_max_pwm` and `turn_max_pwm` raised to 255 too, so forward moves and turns step straight
to full PWM) and "cruise" (only the start raised: the step goes to the profile's own cruise PWM,
the same top speed as the profile). No controller code is changed for either.

A `Disturbance` replaces the controller's output of one wheel for some ticks (between the
controller and the physics), e.g. a short brake of the left wheel during a straight: the PD
straight's step response is read from the PD error that follows. `left_pwm_scale` < 1 makes
the left motor weaker than the right (its PWM is scaled on the way to the physics), the
mismatch every real pair of motors has and the PD straight exists for.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from emulator.controller.geometry import CELL_MM, RobotGeometry
from emulator.controller.motion import STAGE_RUN, Motion
from emulator.controller.fixed_point import POSE_FRAC_BITS
from emulator.controller.odometry import HEADING_THETA_Q32, Odometry, wrap_angle_rad
from emulator.controller.walls import WallSensor
from emulator.maze import Direction
from emulator.params import ParamStore
from emulator.physics import ActuatorFrame, MotorMode, RobotConfig, RobotPhysics

HEADING_THETA_RAD = (math.pi / 2, 0.0, -math.pi / 2, math.pi)  # N, E, S, W (docs/CONVENTIONS.md)
STEP_DX = (0, 1, 0, -1)
STEP_DY = (1, 0, -1, 0)
FULL_PWM = 255  # the top of the U8 PWM parameters (protocol/schema.py)
# The step baselines: the parameters each one sets (the start at or above any cruise PWM).
STEP_BASELINES = {
    "full": {"profile_start_pwm": FULL_PWM, "profile_max_pwm": FULL_PWM, "turn_max_pwm": FULL_PWM},
    "cruise": {"profile_start_pwm": FULL_PWM},
}
REST_SPEED_MM_S = 0.5  # the robot counts as standing still below this (body and wheels)
REST_TICKS_MAX = 20  # after the motion is done, wait at most this long for the body to stop


def step_baseline_params(params: ParamStore, baseline: str = "full") -> ParamStore:
    """A copy of `params` whose profile steps at once to full PWM ("full") or to its own cruise
    PWM ("cruise"); see the module doc."""
    if baseline not in STEP_BASELINES:
        raise ValueError(f"step baseline {baseline!r}: expected one of "
                         f"{', '.join(STEP_BASELINES)}")
    stepped = ParamStore(params.as_dict())
    for name, value in STEP_BASELINES[baseline].items():
        stepped.set(stepped.index_of(name), value)
    return stepped


@dataclass(frozen=True)
class MoveSpec:
    """A move from the centre of cell (x, y) facing `heading` (0 N .. 3 W). `kind` "forward":
    `amount` cells ahead; "turn": `amount` quarter turns in place (+1 right, -1 left)."""

    kind: str
    amount: int
    x: int
    y: int
    heading: int

    @property
    def label(self) -> str:
        if self.kind == "forward":
            return f"forward {self.amount} cell{'s' if self.amount != 1 else ''}"
        return {1: "turn right 90", -1: "turn left 90", 2: "turn about 180"}.get(
            self.amount, f"turn {self.amount * 90}")

    def ideal_end(self) -> tuple[float, float, float]:
        """The end pose in the world frame (mm, mm, rad) if the move were perfect."""
        x_mm, y_mm = (self.x + 0.5) * CELL_MM, (self.y + 0.5) * CELL_MM
        theta = HEADING_THETA_RAD[self.heading]
        if self.kind == "forward":
            x_mm += STEP_DX[self.heading] * self.amount * CELL_MM
            y_mm += STEP_DY[self.heading] * self.amount * CELL_MM
        else:
            theta -= self.amount * math.pi / 2  # a right turn is clockwise (negative)
        return x_mm, y_mm, theta


@dataclass(frozen=True)
class Disturbance:
    """From `after_counts` of travel on, for `ticks` control ticks, drive `wheel` ("left" or
    "right") with `mode` (MotorMode) at `pwm` instead of the controller's output."""

    wheel: str = "left"
    after_counts: float = 376.0  # half a cell with the default geometry
    ticks: int = 1
    mode: int = MotorMode.SHORT_BRAKE
    pwm: int = 0


@dataclass
class MoveTrace:
    """One row per control tick (parallel lists); times from the move's start."""

    time_s: list = field(default_factory=list)
    true_x_mm: list = field(default_factory=list)
    true_y_mm: list = field(default_factory=list)
    true_theta_rad: list = field(default_factory=list)
    odometry_x_mm: list = field(default_factory=list)
    odometry_y_mm: list = field(default_factory=list)
    speed_left_mm_s: list = field(default_factory=list)  # from the encoders (what the robot sees)
    speed_right_mm_s: list = field(default_factory=list)
    ground_speed_mm_s: list = field(default_factory=list)  # the body's true forward speed
    wheel_surface_mm_s: list = field(default_factory=list)  # true tyre surface speed, wheel mean
    profile_pwm: list = field(default_factory=list)
    pd_error_counts: list = field(default_factory=list)
    pwm_left: list = field(default_factory=list)
    pwm_right: list = field(default_factory=list)
    ir_raw: list = field(default_factory=list)  # tuples of 4
    battery_mv: list = field(default_factory=list)
    slip_mm: list = field(default_factory=list)  # cumulative, both wheels, since the move began
    motor_energy_j: list = field(default_factory=list)  # cumulative, both channels
    disturbed: list = field(default_factory=list)  # True on the ticks the disturbance acted
    running: list = field(default_factory=list)  # True while the profile and the PD drive (RUN)


@dataclass
class MoveResult:
    spec: MoveSpec
    mode: str  # "profile" or "step"
    duration_s: float
    along_error_mm: float  # forward: signed, + = beyond the target; turn: 0
    cross_error_mm: float  # signed, + = to the left of the ideal line
    position_error_mm: float  # distance of the final true position from the ideal one
    heading_error_deg: float  # signed, + = counter-clockwise of the ideal heading
    odometry_position_error_mm: float  # where the robot believes it is minus where it is
    odometry_heading_error_deg: float  # signed: the robot's heading belief minus the true heading
    slip_mm: float  # both wheels
    motor_energy_j: float  # both motor channels, from the battery
    battery_energy_j: float  # everything drawn, logic included
    collisions: int
    finished: bool  # the motion ended by itself (not on the time limit)
    trace: MoveTrace | None = None

    @property
    def cells(self) -> int:
        return self.spec.amount if self.spec.kind == "forward" else 0


class MoveRig:
    """The physics and the controller's motion, one move at a time."""

    def __init__(self, maze, params: ParamStore, config: RobotConfig | None = None,
                 seed: int = 0, left_pwm_scale: float = 1.0) -> None:
        if not 0.0 < left_pwm_scale <= 1.0:
            raise ValueError(f"left_pwm_scale = {left_pwm_scale}: must be in (0, 1]")
        self.maze = maze
        self.params = params
        self.left_pwm_scale = left_pwm_scale  # < 1: a weaker left motor (its PWM scaled)
        self.physics = RobotPhysics(maze, config or RobotConfig(), seed)
        self.geometry = RobotGeometry()
        self.motion = Motion()
        self.odometry = Odometry()
        self.walls = WallSensor()
        self.time_ms = 0

    @property
    def period_ms(self) -> int:
        return int(self.params["control_period_ms"])

    def place(self, x: int, y: int, heading: int) -> None:
        """The robot at rest in the centre of cell (x, y), square to the maze: as after an
        ALIGN_FRONT, the current encoder counts become the motion's references."""
        self.physics.reset_pose((x + 0.5) * CELL_MM, (y + 0.5) * CELL_MM, HEADING_THETA_RAD[heading])
        self.odometry.reset(((2 * x + 1) * (CELL_MM // 2)) << POSE_FRAC_BITS,
                            ((2 * y + 1) * (CELL_MM // 2)) << POSE_FRAC_BITS, HEADING_THETA_Q32[heading])
        left, right = self.physics.encoder_counts()
        self.odometry.update(left, right, self.period_ms, self.geometry)  # prime: no motion
        self.motion.set_references(left, right)

    def run(self, spec: MoveSpec, params: ParamStore | None = None, mode: str = "profile",
            disturbance: Disturbance | None = None, record: bool = False,
            max_s: float = 15.0) -> MoveResult:
        """Place the robot for `spec`, run the move with `params` (default: the rig's) and
        measure it. `mode` only labels the result (the params decide the profile)."""
        params = params or self.params
        physics = self.physics
        self.place(spec.x, spec.y, spec.heading)
        geometry = self.geometry
        geometry.load(params)
        left, right = physics.encoder_counts()
        if spec.kind == "forward":
            self.motion.forward_init(spec.amount, int(params["profile_max_pwm"]), left, right,
                                     params, geometry)
        elif spec.kind == "turn":
            self.motion.turn_init(spec.amount, left, right, params, geometry)
        else:
            raise ValueError(f"MoveSpec.kind = {spec.kind!r}: expected 'forward' or 'turn'")
        trace = MoveTrace() if record else None
        start_s = physics.time_s
        start_slip = physics.slip_distance_mm
        start_motor = physics.motor_energy_j
        start_battery = physics.battery_energy_j
        start_collisions = len(physics.collisions)
        limit_ticks = int(max_s * 1000 / self.period_ms)
        disturbed_ticks = 0
        rest_ticks = 0
        finished = False
        for _ in range(limit_ticks):
            frame = physics.sensor_frame()
            self._controller_tick(frame, params)
            motion = self.motion
            actuators = [motion.pwm_left, motion.pwm_right, motion.mode_left, motion.mode_right]
            disturbed = False
            if disturbance is not None and disturbed_ticks < disturbance.ticks and \
                    motion.progress_q4 >= disturbance.after_counts * 16 and not motion.is_done():
                side = 0 if disturbance.wheel == "left" else 1
                actuators[side], actuators[2 + side] = disturbance.pwm, disturbance.mode
                disturbed_ticks += 1
                disturbed = True
            if self.left_pwm_scale != 1.0:
                actuators[0] = int(actuators[0] * self.left_pwm_scale)
            if trace is not None:
                self._sample(trace, frame, start_s, start_slip, start_motor, actuators, disturbed)
            if motion.is_done():
                finished = True
                if self._at_rest() or rest_ticks >= REST_TICKS_MAX:
                    break
                rest_ticks += 1
            physics.step(ActuatorFrame(*actuators), self.period_ms / 1000.0)
        return self._result(spec, mode, start_s, start_slip, start_motor, start_battery,
                            start_collisions, finished, trace)

    # -- the controller's tick, as Controller.tick runs it for a motion state ----------------------
    def _controller_tick(self, frame, params) -> None:
        dt_ms = self.period_ms
        self.time_ms += dt_ms
        geometry = self.geometry
        odometry = self.odometry
        odometry.update(frame.encoder_left, frame.encoder_right, dt_ms, geometry)
        self.walls.update(frame.ir_raw, params)
        self.motion.update(frame.encoder_left, frame.encoder_right, odometry.delta_left_counts,
                           odometry.delta_right_counts, dt_ms, self.walls, params)

    def _at_rest(self) -> bool:
        physics = self.physics
        r_mm = physics.config.wheel_diameter_mm / 2
        return (abs(physics.forward_speed_mm_s) < REST_SPEED_MM_S
                and abs(physics.yaw_rate_rad_s) * physics.config.wheel_base_mm / 2 < REST_SPEED_MM_S
                and abs(physics.left.speed_rad_s) * r_mm < REST_SPEED_MM_S
                and abs(physics.right.speed_rad_s) * r_mm < REST_SPEED_MM_S)

    def _sample(self, trace: MoveTrace, frame, start_s, start_slip, start_motor, actuators,
                disturbed) -> None:
        physics = self.physics
        pose = physics.pose
        motion = self.motion
        trace.time_s.append(physics.time_s - start_s)
        trace.true_x_mm.append(pose.x_mm)
        trace.true_y_mm.append(pose.y_mm)
        trace.true_theta_rad.append(pose.theta_rad)
        trace.odometry_x_mm.append(self.odometry.x_mm)
        trace.odometry_y_mm.append(self.odometry.y_mm)
        trace.speed_left_mm_s.append(self.odometry.speed_left_mm_s)
        trace.speed_right_mm_s.append(self.odometry.speed_right_mm_s)
        trace.ground_speed_mm_s.append(physics.forward_speed_mm_s)
        trace.wheel_surface_mm_s.append(0.25 * physics.config.wheel_diameter_mm
                                        * (physics.left.speed_rad_s + physics.right.speed_rad_s))
        trace.profile_pwm.append(motion.profile.pwm_q10 / 1024 if motion.is_active() else 0.0)
        trace.pd_error_counts.append(motion.pd.error_q4 / 16 if motion.is_active() else 0.0)
        trace.pwm_left.append(actuators[0])  # as applied (a disturbance overrides one wheel)
        trace.pwm_right.append(actuators[1])
        trace.ir_raw.append(tuple(frame.ir_raw))
        trace.battery_mv.append(frame.battery_mv)
        trace.slip_mm.append(physics.slip_distance_mm - start_slip)
        trace.motor_energy_j.append(physics.motor_energy_j - start_motor)
        trace.disturbed.append(disturbed)
        trace.running.append(motion.stage == STAGE_RUN)

    def _result(self, spec, mode, start_s, start_slip, start_motor, start_battery,
                start_collisions, finished, trace) -> MoveResult:
        physics = self.physics
        pose = physics.pose
        ideal_x, ideal_y, ideal_theta = spec.ideal_end()
        dx, dy = pose.x_mm - ideal_x, pose.y_mm - ideal_y
        travel_theta = HEADING_THETA_RAD[spec.heading]
        along = dx * math.cos(travel_theta) + dy * math.sin(travel_theta)
        cross = -dx * math.sin(travel_theta) + dy * math.cos(travel_theta)
        heading_error = math.degrees(wrap_angle_rad(pose.theta_rad - ideal_theta))
        odometry = self.odometry
        return MoveResult(
            spec=spec, mode=mode, duration_s=physics.time_s - start_s,
            along_error_mm=along if spec.kind == "forward" else 0.0, cross_error_mm=cross,
            position_error_mm=math.hypot(dx, dy), heading_error_deg=heading_error,
            odometry_position_error_mm=math.hypot(odometry.x_mm - pose.x_mm,
                                                  odometry.y_mm - pose.y_mm),
            odometry_heading_error_deg=math.degrees(wrap_angle_rad(odometry.theta_rad
                                                                   - pose.theta_rad)),
            slip_mm=physics.slip_distance_mm - start_slip,
            motor_energy_j=physics.motor_energy_j - start_motor,
            battery_energy_j=physics.battery_energy_j - start_battery,
            collisions=len(physics.collisions) - start_collisions, finished=finished, trace=trace)


def straight_moves(maze, lengths) -> list[MoveSpec]:
    """For each length in `lengths`, the first (row-major from the start) cell and heading with
    that many open cells straight ahead; lengths the maze has no straight for are left out."""
    found = []
    for length in lengths:
        spec = _first_straight(maze, length)
        if spec is not None:
            found.append(spec)
    return found


def open_cells_ahead(maze, x: int, y: int, heading: int) -> int:
    cells = 0
    while not maze.has_wall(x, y, Direction(heading)):
        x, y = x + STEP_DX[heading], y + STEP_DY[heading]
        if not maze.in_bounds(x, y):
            break
        cells += 1
    return cells


def _first_straight(maze, length: int) -> MoveSpec | None:
    sx, sy = maze.start
    candidates = [(sx, sy)] + [(x, y) for y in range(maze.height) for x in range(maze.width)
                               if (x, y) != (sx, sy)]
    for x, y in candidates:
        for heading in range(4):
            if open_cells_ahead(maze, x, y, heading) >= length:
                return MoveSpec("forward", length, x, y, heading)
    return None


def longest_straight(maze) -> int:
    return max(open_cells_ahead(maze, x, y, h) for x in range(maze.width) for y in range(maze.height)
               for h in range(4))
