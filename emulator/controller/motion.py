"""Non-blocking motion (the paper's section M): forward N cells, turn in place, align on a wall.

Each motion is started by one `*_init` call and advanced by `update()` once per control tick
until `is_done()`; the outputs of the tick are `pwm_left`, `pwm_right`, `mode_left`,
`mode_right`. Stages: `STAGE_RUN` (the profile and the PD drive), `STAGE_BRAKE` (both motors
short-braked until the wheels stood still for `BRAKE_STILL_TICKS`), `STAGE_DONE`.

Two references carry each motion's residual error into the next one (beyond the paper, see
docs/CONTROLLER.md): `heading_reference_counts` is the encoder difference (left - right) the
robot should have if every turn had been exact, so the straight PD steers a turn's overshoot
out and the next turn's target absorbs it; `distance_reference_counts` is the mean encoder
count where the current straight should end, so a forward move's overshoot shortens the next
one. A turn drops the distance reference (its error is now sideways); ALIGN_FRONT resets both
(the robot is square to a real wall). C++ mirror: `motion.h`.
"""
from __future__ import annotations

from emulator.controller.pd import PdController
from emulator.controller.profile import PROFILE_DONE, TrapezoidProfile
from emulator.controller.walls import IR_FRONT_LEFT, IR_FRONT_RIGHT, IR_LEFT, IR_RIGHT

MOTOR_DRIVE = 0
MOTOR_SHORT_BRAKE = 1
MOTOR_STOP = 2
PWM_LIMIT = 255

MOTION_NONE = 0
MOTION_FORWARD = 1
MOTION_TURN = 2
MOTION_ALIGN = 3
MOTION_BRAKE = 4

STAGE_RUN = 0
STAGE_BRAKE = 1
STAGE_DONE = 2

BRAKE_LEAD_TICKS = 0.5  # brake this many ticks of travel before the target (the brake's slide)
BRAKE_STILL_TICKS = 2  # ticks without an encoder count that end the brake
BRAKE_MAX_TICKS = 25
STALL_MS = 1000  # driving with no encoder count for this long: the motion is stuck

ALIGN_MEASURE_TICKS = 8  # ALIGN_FRONT first stands still and averages this many readings
ALIGN_SQUARE_MIN_MM = 5.0  # front pair difference (about 6.5 degrees) above which it squares up
ALIGN_TOLERANCE_MM = 1.5  # distance and squareness error accepted by ALIGN_FRONT
ALIGN_SETTLE_TICKS = 3  # ticks within tolerance that end the alignment
ALIGN_TIMEOUT_MS = 1500
ALIGN_MAX_PWM = 50.0
ALIGN_MIN_PWM = 22.0  # just above the motors' dead band, so a small error still moves
ALIGN_FILTER = 0.35  # exponential smoothing of the alignment errors (noise of the IR readings)


def clamp_pwm(value: float) -> int:
    if value > PWM_LIMIT:
        return PWM_LIMIT
    if value < -PWM_LIMIT:
        return -PWM_LIMIT
    return int(round(value))


def _magnitude_floor(value: float, floor: float, limit: float) -> float:
    """Clamp |value| to `limit` and raise a non-zero |value| to at least `floor`."""
    if value > limit:
        return limit
    if value < -limit:
        return -limit
    if 0.0 < value < floor:
        return floor
    if -floor < value < 0.0:
        return -floor
    return value


class Motion:
    def __init__(self) -> None:
        self.kind = MOTION_NONE
        self.stage = STAGE_DONE
        self.profile = TrapezoidProfile()
        self.pd = PdController()
        self.heading_reference_counts = 0.0
        self.distance_reference_counts = 0.0
        self.start_left = 0
        self.start_right = 0
        self.target_counts = 0.0  # forward: mean counts to travel; turn: arc counts per wheel
        self.progress_counts = 0.0
        self.turn_sign = 1  # +1 clockwise (right), -1 counter-clockwise (left)
        self.drive_sign = 1  # forward motions: +1 ahead, -1 backwards (recentre_init only)
        self.brake_ticks = 0
        self.still_ticks = 0
        self.stall_ms = 0
        self.elapsed_ms = 0
        self.settled_ticks = 0
        self.stalled = False
        self.align_distance_error_mm = 0.0
        self.align_rotation_error_mm = 0.0
        self.align_measure_ticks = 0
        self.align_squaring = False  # the front pair said the robot is askew: square up
        self.align_target_mm = 0.0
        self.pwm_left = 0
        self.pwm_right = 0
        self.mode_left = MOTOR_SHORT_BRAKE
        self.mode_right = MOTOR_SHORT_BRAKE

    # -- references ----------------------------------------------------------------------------
    def set_references(self, encoder_left: int, encoder_right: int) -> None:
        """The robot is where it should be: the current counts become the references."""
        self.heading_reference_counts = float(encoder_left - encoder_right)
        self.distance_reference_counts = 0.5 * (encoder_left + encoder_right)

    # -- starting a motion -----------------------------------------------------------------------
    def _begin(self, kind: int, encoder_left: int, encoder_right: int) -> None:
        self.kind = kind
        self.stage = STAGE_RUN
        self.start_left = encoder_left
        self.start_right = encoder_right
        self.progress_counts = 0.0
        self.brake_ticks = 0
        self.still_ticks = 0
        self.stall_ms = 0
        self.elapsed_ms = 0
        self.settled_ticks = 0
        self.stalled = False
        self.pd.reset()

    def forward_init(self, cells: int, max_pwm: float, encoder_left: int, encoder_right: int,
                     params, geometry) -> None:
        """Drive `cells` cells straight ahead (the paper's forward initialisation)."""
        self._begin(MOTION_FORWARD, encoder_left, encoder_right)
        self.drive_sign = 1
        self.distance_reference_counts += cells * geometry.cell_counts
        self.target_counts = self.distance_reference_counts - 0.5 * (encoder_left + encoder_right)
        self.profile.init(self.target_counts, params["profile_start_pwm"], max_pwm,
                          params["profile_accel_pwm"], params["profile_decel_pwm"],
                          params["profile_decel_counts"])

    def turn_init(self, quarter_turns: int, encoder_left: int, encoder_right: int, params,
                  geometry) -> None:
        """Turn in place by `quarter_turns` x 90 degrees: +1 right, -1 left, +2 about."""
        self._begin(MOTION_TURN, encoder_left, encoder_right)
        self.heading_reference_counts += 2.0 * quarter_turns * geometry.quarter_turn_counts
        self.turn_sign = 1 if quarter_turns > 0 else -1
        difference_now = float(encoder_left - encoder_right)
        self.target_counts = 0.5 * self.turn_sign * (self.heading_reference_counts - difference_now)
        self.profile.init(self.target_counts, params["profile_start_pwm"], params["turn_max_pwm"],
                          params["profile_accel_pwm"], params["profile_decel_pwm"],
                          params["profile_decel_counts"])

    def recentre_init(self, encoder_left: int, encoder_right: int, params) -> None:
        """Drive straight, ahead or backwards, at the profile's start speed until the mean count
        is the distance reference: back to the cell centre a stopped forward move left behind or
        ahead (the caller set the reference to it)."""
        self._begin(MOTION_FORWARD, encoder_left, encoder_right)
        error = self.distance_reference_counts - 0.5 * (encoder_left + encoder_right)
        self.drive_sign = 1 if error >= 0.0 else -1
        self.target_counts = self.drive_sign * error
        start_pwm = params["profile_start_pwm"]
        self.profile.init(self.target_counts, start_pwm, start_pwm, params["profile_accel_pwm"],
                          params["profile_decel_pwm"], params["profile_decel_counts"])

    def square_to_reference_init(self, encoder_left: int, encoder_right: int, params) -> None:
        """Turn in place, whichever way is shorter, until the encoder difference is the heading
        reference: a turn a stop cut short, finished or undone (the caller sets the reference)."""
        self._begin(MOTION_TURN, encoder_left, encoder_right)
        error = self.heading_reference_counts - float(encoder_left - encoder_right)
        self.turn_sign = 1 if error >= 0.0 else -1
        self.target_counts = 0.5 * self.turn_sign * error
        self.profile.init(self.target_counts, params["profile_start_pwm"], params["turn_max_pwm"],
                          params["profile_accel_pwm"], params["profile_decel_pwm"],
                          params["profile_decel_counts"])

    def align_init(self, encoder_left: int, encoder_right: int, params) -> None:
        """Square up on the front wall and stop at `align_front_target_mm` from it."""
        self._begin(MOTION_ALIGN, encoder_left, encoder_right)
        self.align_measure_ticks = 0
        self.align_distance_error_mm = 0.0
        self.align_rotation_error_mm = 0.0
        self.align_squaring = False
        self.align_target_mm = params["align_front_target_mm"]
        self.profile.pwm = 0.0
        self.profile.phase = PROFILE_DONE

    def brake_init(self, encoder_left: int, encoder_right: int) -> None:
        """Short-brake until the wheels stand still."""
        self._begin(MOTION_BRAKE, encoder_left, encoder_right)
        self._enter_brake()

    def is_done(self) -> bool:
        return self.stage == STAGE_DONE

    def is_active(self) -> bool:
        return self.kind != MOTION_NONE and self.stage != STAGE_DONE

    # -- every tick ------------------------------------------------------------------------------
    def update(self, encoder_left: int, encoder_right: int, delta_left: int, delta_right: int,
               dt_ms: int, walls, params) -> None:
        self.elapsed_ms += dt_ms
        if self.stage == STAGE_RUN:
            if self.kind == MOTION_FORWARD:
                self._forward(encoder_left, encoder_right, delta_left, delta_right, walls, params)
            elif self.kind == MOTION_TURN:
                self._turn(encoder_left, encoder_right, delta_left, delta_right, params)
            elif self.kind == MOTION_ALIGN:
                self._align(walls, params)
            else:
                self._enter_brake()
            if self.stage == STAGE_RUN:
                self._watch_stall(delta_left, delta_right, dt_ms, params)
        if self.stage == STAGE_BRAKE:
            self._brake(encoder_left, encoder_right, delta_left, delta_right)
        if self.stage == STAGE_DONE:
            self.output_brake()

    def _forward(self, encoder_left, encoder_right, delta_left, delta_right, walls, params):
        sign = self.drive_sign
        self.progress_counts = 0.5 * sign * ((encoder_left - self.start_left)
                                             + (encoder_right - self.start_right))
        speed = 0.5 * sign * (delta_left + delta_right)
        if speed < 0.0:
            speed = 0.0
        pwm = self.profile.update(self.progress_counts, speed, speed * BRAKE_LEAD_TICKS)
        if self.profile.phase == PROFILE_DONE:
            self._enter_brake()
            return
        error = float(encoder_left - encoder_right) - self.heading_reference_counts
        correction = self.pd.update(error, params["kp_straight"], params["kd_straight"])
        side_kp = params["side_kp"]
        if side_kp > 0.0 and sign > 0:
            correction += side_kp * self._side_error_mm(walls)
        self._output_drive(sign * pwm - correction, sign * pwm + correction)

    @staticmethod
    def _side_error_mm(walls) -> float:
        """Positive when the robot is nearer the right wall than the left (both walls seen)."""
        left = walls.distance_mm[IR_LEFT]
        right = walls.distance_mm[IR_RIGHT]
        threshold = walls.side_threshold_mm
        if left < threshold and right < threshold:
            return 0.5 * (left - right)
        return 0.0

    def _turn(self, encoder_left, encoder_right, delta_left, delta_right, params):
        sign = self.turn_sign
        turned = (encoder_left - self.start_left) - (encoder_right - self.start_right)
        self.progress_counts = 0.5 * sign * turned
        speed = 0.5 * sign * (delta_left - delta_right)
        if speed < 0.0:
            speed = 0.0
        pwm = self.profile.update(self.progress_counts, speed, speed * BRAKE_LEAD_TICKS)
        if self.profile.phase == PROFILE_DONE:
            self._enter_brake()
            return
        drift = 0.5 * ((encoder_left - self.start_left) + (encoder_right - self.start_right))
        correction = self.pd.update(drift, params["kp_rotation"], params["kd_rotation"])
        self._output_drive(sign * pwm - correction, -sign * pwm - correction)

    def _align(self, walls, params):
        front_left = walls.distance_mm[IR_FRONT_LEFT]
        front_right = walls.distance_mm[IR_FRONT_RIGHT]
        distance_error = 0.5 * (front_left + front_right) - self.align_target_mm
        rotation_error = front_right - front_left  # > 0: turned clockwise, rotate left
        if self.align_measure_ticks < ALIGN_MEASURE_TICKS:
            # stand still and average: one reading's squareness is too noisy to act on
            self.align_distance_error_mm += distance_error / ALIGN_MEASURE_TICKS
            self.align_rotation_error_mm += rotation_error / ALIGN_MEASURE_TICKS
            self.align_measure_ticks += 1
            self.output_brake()
            if self.align_measure_ticks == ALIGN_MEASURE_TICKS:
                mean_distance_mm = self.align_distance_error_mm + self.align_target_mm
                if mean_distance_mm >= walls.front_threshold_mm:
                    self._enter_brake()  # no wall in front: nothing to align on
                    return
                rotation_mm = self.align_rotation_error_mm
                self.align_squaring = rotation_mm > ALIGN_SQUARE_MIN_MM or \
                    rotation_mm < -ALIGN_SQUARE_MIN_MM
            return
        self.align_distance_error_mm += ALIGN_FILTER * (distance_error - self.align_distance_error_mm)
        self.align_rotation_error_mm += ALIGN_FILTER * (rotation_error - self.align_rotation_error_mm)
        distance_f = self.align_distance_error_mm
        rotation_f = self.align_rotation_error_mm if self.align_squaring else 0.0
        self.pd.error = rotation_f
        distance_ok = -ALIGN_TOLERANCE_MM <= distance_f <= ALIGN_TOLERANCE_MM
        rotation_ok = -ALIGN_TOLERANCE_MM <= rotation_f <= ALIGN_TOLERANCE_MM
        if distance_ok and rotation_ok:
            self.settled_ticks += 1
            if self.settled_ticks >= ALIGN_SETTLE_TICKS:
                self._enter_brake()
                return
            self.output_brake()
            return
        self.settled_ticks = 0
        if self.elapsed_ms >= ALIGN_TIMEOUT_MS:
            self._enter_brake()
            return
        gain = params["align_kp"]
        forward = 0.0 if distance_ok else _magnitude_floor(gain * distance_f, ALIGN_MIN_PWM,
                                                           ALIGN_MAX_PWM)
        rotate = 0.0 if rotation_ok else _magnitude_floor(gain * rotation_f, ALIGN_MIN_PWM,
                                                          ALIGN_MAX_PWM)
        self.profile.pwm = forward
        self._output_drive(forward - rotate, forward + rotate)

    def _watch_stall(self, delta_left, delta_right, dt_ms, params):
        driving = self.pwm_left != 0 or self.pwm_right != 0
        if driving and delta_left == 0 and delta_right == 0:
            self.stall_ms += dt_ms
            if self.stall_ms >= STALL_MS:
                self.stalled = True
                self._enter_brake()
        else:
            self.stall_ms = 0

    def _enter_brake(self) -> None:
        self.stage = STAGE_BRAKE
        self.brake_ticks = 0
        self.still_ticks = 0
        self.profile.pwm = 0.0
        self.output_brake()

    def _brake(self, encoder_left, encoder_right, delta_left, delta_right):
        self.output_brake()
        self.brake_ticks += 1
        if delta_left == 0 and delta_right == 0:
            self.still_ticks += 1
        else:
            self.still_ticks = 0
        if self.still_ticks >= BRAKE_STILL_TICKS or self.brake_ticks >= BRAKE_MAX_TICKS:
            self._finish(encoder_left, encoder_right)

    def _finish(self, encoder_left, encoder_right) -> None:
        self.stage = STAGE_DONE
        if self.kind == MOTION_TURN:
            self.distance_reference_counts = 0.5 * (encoder_left + encoder_right)
        elif self.kind == MOTION_ALIGN:
            self.distance_reference_counts = 0.5 * (encoder_left + encoder_right)
            if self.align_squaring:  # the wall, not the encoders, now defines straight ahead
                self.heading_reference_counts = float(encoder_left - encoder_right)

    def _output_drive(self, left: float, right: float) -> None:
        self.pwm_left = clamp_pwm(left)
        self.pwm_right = clamp_pwm(right)
        self.mode_left = MOTOR_DRIVE
        self.mode_right = MOTOR_DRIVE

    def output_brake(self) -> None:
        self.pwm_left = 0
        self.pwm_right = 0
        self.mode_left = MOTOR_SHORT_BRAKE
        self.mode_right = MOTOR_SHORT_BRAKE
