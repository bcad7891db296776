"""Non-blocking motion (the paper's section M): forward N cells, turn in place, align on a wall.

Each motion is started by one `*_init` call and advanced by `update()` once per control tick
until `is_done()`; the outputs of the tick are `pwm_left`, `pwm_right`, `mode_left`,
`mode_right`. Stages: `STAGE_RUN` (the profile and the PD drive), `STAGE_BRAKE` (both motors
short-braked until the wheels stood still for `BRAKE_STILL_TICKS`), `STAGE_DONE`.

Two references carry each motion's residual error into the next one (beyond the paper, see
docs/CONTROLLER.md): `heading_reference_q4` is the encoder difference (left - right) the
robot should have if every turn had been exact, so the straight PD steers a turn's overshoot
out and the next turn's target absorbs it; `distance_reference_q4` is the mean encoder
count where the current straight should end, so a forward move's overshoot shortens the next
one. A turn drops the distance reference (its error is now sideways); ALIGN_FRONT resets both
(the robot is square to a real wall). All in integers: counts Q4, PWM Q10, ALIGN_FRONT's
distances Q4 mm (emulator/controller/fixed_point.py). C++ mirror: `motion.h`.
"""
from __future__ import annotations

from emulator.controller.fixed_point import (COUNTS_FRAC_BITS, GAIN_FRAC_BITS, PWM_FRAC_BITS,
                                             SPEED_LIMIT_Q4, clamp, fixed_param,
                                             round_half_even_shift,
                                             wrap_i32)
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

# Brake half a tick of travel before the target (the brake's slide): the lead is speed >> 1.
BRAKE_LEAD_SHIFT = 1
BRAKE_STILL_TICKS = 2  # ticks without an encoder count that end the brake
BRAKE_MAX_TICKS = 25
STALL_MS = 1000  # driving with no encoder count for this long: the motion is stuck

# ALIGN_FRONT's distances are Q4 mm, its PWM Q10.
ALIGN_MEASURE_TICKS = 8  # ALIGN_FRONT first stands still and averages this many readings
ALIGN_MEASURE_SHIFT = 3  # log2(ALIGN_MEASURE_TICKS)
ALIGN_SQUARE_MIN_Q4 = 5 << 4  # front pair difference (about 6.5 degrees) above which it squares
ALIGN_TOLERANCE_Q4 = 24  # 1.5 mm: distance and squareness error accepted by ALIGN_FRONT
ALIGN_SETTLE_TICKS = 3  # ticks within tolerance that end the alignment
ALIGN_TIMEOUT_MS = 1500
ALIGN_MAX_PWM_Q10 = 50 << PWM_FRAC_BITS
ALIGN_MIN_PWM_Q10 = 22 << PWM_FRAC_BITS  # just above the motors' dead band
ALIGN_FILTER_Q10 = 358  # 0.35: exponential smoothing of the alignment errors (IR noise)
# gain (Q10) * distance (Q4) is Q14; a PWM is Q10
GAIN_DISTANCE_SHIFT = GAIN_FRAC_BITS + 4 - PWM_FRAC_BITS


def clamp_pwm(value_q10: int) -> int:
    """A Q10 PWM as the motor's whole PWM: rounded (halves to even, as Python's round of the
    paper's 30.5), clamped to +-PWM_LIMIT."""
    return clamp(round_half_even_shift(value_q10, PWM_FRAC_BITS), -PWM_LIMIT, PWM_LIMIT)


def _magnitude_floor(value: int, floor: int, limit: int) -> int:
    """Clamp |value| to `limit` and raise a non-zero |value| to at least `floor`."""
    if value > limit:
        return limit
    if value < -limit:
        return -limit
    if 0 < value < floor:
        return floor
    if -floor < value < 0:
        return -floor
    return value


def counts_q4(counts_sum: int, shift: int) -> int:
    """A sum of encoder counts times 2**shift (the Q4 of counts or of half their sum), wrapped
    as the firmware's int32 wraps it."""
    return wrap_i32(wrap_i32(counts_sum) << shift)


class Motion:
    def __init__(self) -> None:
        self.kind = MOTION_NONE
        self.stage = STAGE_DONE
        self.profile = TrapezoidProfile()
        self.pd = PdController()
        self.heading_reference_q4 = 0
        self.distance_reference_q4 = 0
        self.start_left = 0
        self.start_right = 0
        self.target_q4 = 0  # forward: mean counts to travel; turn: arc counts per wheel
        self.progress_q4 = 0
        self.turn_sign = 1  # +1 clockwise (right), -1 counter-clockwise (left)
        # forward motions: +1 ahead, -1 backwards (recentre_init only); the firmware keeps it in
        # turn_sign's byte (each is read only by its own kind of motion)
        self.drive_sign = 1
        self.brake_ticks = 0
        self.still_ticks = 0
        self.stall_ms = 0
        self.elapsed_ms = 0
        self.settled_ticks = 0
        self.stalled = False
        self.align_distance_error_q4 = 0
        self.align_rotation_error_q4 = 0
        self.align_measure_ticks = 0
        self.align_squaring = False  # the front pair said the robot is askew: square up
        self.align_target_q4 = 0
        self.pwm_left = 0
        self.pwm_right = 0
        self.mode_left = MOTOR_SHORT_BRAKE
        self.mode_right = MOTOR_SHORT_BRAKE

    # -- references ----------------------------------------------------------------------------
    def set_references(self, encoder_left: int, encoder_right: int) -> None:
        """The robot is where it should be: the current counts become the references."""
        self.heading_reference_q4 = counts_q4(encoder_left - encoder_right, COUNTS_FRAC_BITS)
        self.distance_reference_q4 = counts_q4(encoder_left + encoder_right, COUNTS_FRAC_BITS - 1)

    # -- starting a motion -----------------------------------------------------------------------
    def _begin(self, kind: int, encoder_left: int, encoder_right: int) -> None:
        self.kind = kind
        self.stage = STAGE_RUN
        self.start_left = encoder_left
        self.start_right = encoder_right
        self.progress_q4 = 0
        self.brake_ticks = 0
        self.still_ticks = 0
        self.stall_ms = 0
        self.elapsed_ms = 0
        self.settled_ticks = 0
        self.stalled = False
        self.pd.reset()

    def _init_profile(self, max_pwm: int, params) -> None:
        self.profile.init(self.target_q4, fixed_param(params, "profile_start_pwm") << PWM_FRAC_BITS,
                          max_pwm << PWM_FRAC_BITS, fixed_param(params, "profile_accel_pwm"),
                          fixed_param(params, "profile_decel_pwm"),
                          fixed_param(params, "profile_decel_counts") << COUNTS_FRAC_BITS)

    def forward_init(self, cells: int, max_pwm: int, encoder_left: int, encoder_right: int,
                     params, geometry) -> None:
        """Drive `cells` cells straight ahead at up to `max_pwm` (the paper's forward init)."""
        self._begin(MOTION_FORWARD, encoder_left, encoder_right)
        self.drive_sign = 1
        self.distance_reference_q4 = wrap_i32(self.distance_reference_q4
                                              + cells * geometry.cell_counts_q4)
        self.target_q4 = wrap_i32(self.distance_reference_q4
                                  - counts_q4(encoder_left + encoder_right, COUNTS_FRAC_BITS - 1))
        self._init_profile(int(max_pwm), params)

    def turn_init(self, quarter_turns: int, encoder_left: int, encoder_right: int, params,
                  geometry) -> None:
        """Turn in place by `quarter_turns` x 90 degrees: +1 right, -1 left, +2 about."""
        self._begin(MOTION_TURN, encoder_left, encoder_right)
        self.heading_reference_q4 = wrap_i32(self.heading_reference_q4
                                             + 2 * quarter_turns * geometry.quarter_turn_counts_q4)
        self.turn_sign = 1 if quarter_turns > 0 else -1
        difference_now_q4 = counts_q4(encoder_left - encoder_right, COUNTS_FRAC_BITS)
        still_to_turn_q4 = wrap_i32(self.heading_reference_q4 - difference_now_q4)
        if self.turn_sign < 0:
            still_to_turn_q4 = wrap_i32(-still_to_turn_q4)
        self.target_q4 = still_to_turn_q4 >> 1
        self._init_profile(fixed_param(params, "turn_max_pwm"), params)

    def recentre_init(self, encoder_left: int, encoder_right: int, params) -> None:
        """Drive straight, ahead or backwards, at `profile_start_pwm` until the mean count is the
        distance reference: back to the cell centre a stopped forward move left the robot behind
        or past (the caller set the reference to that centre)."""
        self._begin(MOTION_FORWARD, encoder_left, encoder_right)
        error_q4 = wrap_i32(self.distance_reference_q4
                            - counts_q4(encoder_left + encoder_right, COUNTS_FRAC_BITS - 1))
        self.drive_sign = 1 if error_q4 >= 0 else -1
        self.target_q4 = error_q4 if error_q4 >= 0 else wrap_i32(-error_q4)
        self._init_profile(fixed_param(params, "profile_start_pwm"), params)

    def square_to_reference_init(self, encoder_left: int, encoder_right: int, params) -> None:
        """Turn in place, whichever way is shorter, until the encoder difference is the heading
        reference: a turn a stop cut short, finished or undone (the caller set the reference)."""
        self._begin(MOTION_TURN, encoder_left, encoder_right)
        error_q4 = wrap_i32(self.heading_reference_q4
                            - counts_q4(encoder_left - encoder_right, COUNTS_FRAC_BITS))
        self.turn_sign = 1 if error_q4 >= 0 else -1
        if self.turn_sign < 0:
            error_q4 = wrap_i32(-error_q4)
        self.target_q4 = error_q4 >> 1
        self._init_profile(fixed_param(params, "turn_max_pwm"), params)

    def align_init(self, encoder_left: int, encoder_right: int, params) -> None:
        """Square up on the front wall and stop at `align_front_target_mm` from it."""
        self._begin(MOTION_ALIGN, encoder_left, encoder_right)
        self.align_measure_ticks = 0
        self.align_distance_error_q4 = 0
        self.align_rotation_error_q4 = 0
        self.align_squaring = False
        self.align_target_q4 = fixed_param(params, "align_front_target_mm")
        self.profile.pwm_q10 = 0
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
                self._watch_stall(delta_left, delta_right, dt_ms)
        if self.stage == STAGE_BRAKE:
            self._brake(encoder_left, encoder_right, delta_left, delta_right)
        if self.stage == STAGE_DONE:
            self.output_brake()

    def _profile_done(self, travelled_sum: int, speed_sum: int) -> bool:
        """The profile step that starts forward and turn: progress = half the travelled sum, the
        speed half the speed sum (clipped to 0..SPEED_LIMIT_Q4), the brake lead half the speed.
        True (and the brake entered) when the profile is done."""
        self.progress_q4 = counts_q4(travelled_sum, COUNTS_FRAC_BITS - 1)
        speed_q4 = clamp(speed_sum, 0, SPEED_LIMIT_Q4 >> (COUNTS_FRAC_BITS - 1)) \
            << (COUNTS_FRAC_BITS - 1)
        self.profile.update(self.progress_q4, speed_q4, speed_q4 >> BRAKE_LEAD_SHIFT)
        if self.profile.phase != PROFILE_DONE:
            return False
        self._enter_brake()
        return True

    def _forward(self, encoder_left, encoder_right, delta_left, delta_right, walls, params):
        travelled = wrap_i32(wrap_i32(encoder_left - self.start_left)
                             + wrap_i32(encoder_right - self.start_right))
        speed_sum = wrap_i32(delta_left + delta_right)
        if self.drive_sign < 0:  # backwards (recentre_init): progress and speed count backwards
            travelled = wrap_i32(-travelled)
            speed_sum = wrap_i32(-speed_sum)
        if self._profile_done(travelled, speed_sum):
            return
        pwm_q10 = self.profile.pwm_q10 if self.drive_sign > 0 else -self.profile.pwm_q10
        error_q4 = wrap_i32(counts_q4(encoder_left - encoder_right, COUNTS_FRAC_BITS)
                            - self.heading_reference_q4)
        correction_q10 = self.pd.update(error_q4, fixed_param(params, "kp_straight"),
                                        fixed_param(params, "kd_straight"))
        side_kp_q10 = fixed_param(params, "side_kp")
        if side_kp_q10 > 0 and self.drive_sign > 0:  # both side walls seen: steer to the middle
            left_q4 = walls.distance_q4(IR_LEFT)
            right_q4 = walls.distance_q4(IR_RIGHT)
            threshold_q4 = walls.side_threshold_q4()
            if left_q4 < threshold_q4 and right_q4 < threshold_q4:
                correction_q10 += (side_kp_q10 * (left_q4 - right_q4)) >> (GAIN_DISTANCE_SHIFT + 1)
        self._output_drive(pwm_q10 - correction_q10, pwm_q10 + correction_q10)

    def _turn(self, encoder_left, encoder_right, delta_left, delta_right, params):
        left_counts = wrap_i32(encoder_left - self.start_left)
        right_counts = wrap_i32(encoder_right - self.start_right)
        turned = wrap_i32(left_counts - right_counts)
        drift_sum = wrap_i32(left_counts + right_counts)
        speed_difference = wrap_i32(delta_left - delta_right)
        if self.turn_sign < 0:
            turned = wrap_i32(-turned)
            speed_difference = wrap_i32(-speed_difference)
        if self._profile_done(turned, speed_difference):
            return
        pwm_q10 = self.profile.pwm_q10
        drift_q4 = counts_q4(drift_sum, COUNTS_FRAC_BITS - 1)
        correction_q10 = self.pd.update(drift_q4, fixed_param(params, "kp_rotation"),
                                        fixed_param(params, "kd_rotation"))
        signed_pwm_q10 = pwm_q10 if self.turn_sign > 0 else -pwm_q10
        self._output_drive(signed_pwm_q10 - correction_q10, -signed_pwm_q10 - correction_q10)

    def _align(self, walls, params):
        front_left_q4 = walls.distance_q4(IR_FRONT_LEFT)
        front_right_q4 = walls.distance_q4(IR_FRONT_RIGHT)
        distance_error_q4 = ((front_left_q4 + front_right_q4) >> 1) - self.align_target_q4
        rotation_error_q4 = front_right_q4 - front_left_q4  # > 0: turned clockwise, rotate left
        if self.align_measure_ticks < ALIGN_MEASURE_TICKS:
            # stand still and sum: one reading's squareness is too noisy to act on
            self.align_distance_error_q4 += distance_error_q4
            self.align_rotation_error_q4 += rotation_error_q4
            self.align_measure_ticks += 1
            self.output_brake()
            if self.align_measure_ticks == ALIGN_MEASURE_TICKS:  # the sums become the means
                self.align_distance_error_q4 >>= ALIGN_MEASURE_SHIFT
                self.align_rotation_error_q4 >>= ALIGN_MEASURE_SHIFT
                mean_distance_q4 = self.align_distance_error_q4 + self.align_target_q4
                if mean_distance_q4 >= walls.front_threshold_q4():
                    self._enter_brake()  # no wall in front: nothing to align on
                    return
                rotation_q4 = self.align_rotation_error_q4
                self.align_squaring = rotation_q4 > ALIGN_SQUARE_MIN_Q4 or \
                    rotation_q4 < -ALIGN_SQUARE_MIN_Q4
            return
        self.align_distance_error_q4 += \
            ((distance_error_q4 - self.align_distance_error_q4) * ALIGN_FILTER_Q10) >> 10
        self.align_rotation_error_q4 += \
            ((rotation_error_q4 - self.align_rotation_error_q4) * ALIGN_FILTER_Q10) >> 10
        distance_q4 = self.align_distance_error_q4
        rotation_q4 = self.align_rotation_error_q4 if self.align_squaring else 0
        self.pd.error_q4 = rotation_q4
        distance_ok = -ALIGN_TOLERANCE_Q4 <= distance_q4 <= ALIGN_TOLERANCE_Q4
        rotation_ok = -ALIGN_TOLERANCE_Q4 <= rotation_q4 <= ALIGN_TOLERANCE_Q4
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
        gain_q10 = fixed_param(params, "align_kp")
        forward_q10 = 0 if distance_ok else _magnitude_floor(
            (gain_q10 * distance_q4) >> GAIN_DISTANCE_SHIFT, ALIGN_MIN_PWM_Q10, ALIGN_MAX_PWM_Q10)
        rotate_q10 = 0 if rotation_ok else _magnitude_floor(
            (gain_q10 * rotation_q4) >> GAIN_DISTANCE_SHIFT, ALIGN_MIN_PWM_Q10, ALIGN_MAX_PWM_Q10)
        self.profile.pwm_q10 = forward_q10
        self._output_drive(forward_q10 - rotate_q10, forward_q10 + rotate_q10)

    def _watch_stall(self, delta_left, delta_right, dt_ms):
        driving = self.pwm_left != 0 or self.pwm_right != 0
        if driving and delta_left == 0 and delta_right == 0:
            self.stall_ms = (self.stall_ms + dt_ms) & 0xFFFF
            if self.stall_ms >= STALL_MS:
                self.stalled = True
                self._enter_brake()
        else:
            self.stall_ms = 0

    def _enter_brake(self) -> None:
        self.stage = STAGE_BRAKE
        self.brake_ticks = 0
        self.still_ticks = 0
        self.profile.pwm_q10 = 0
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
        if self.kind in (MOTION_TURN, MOTION_ALIGN):
            self.distance_reference_q4 = counts_q4(encoder_left + encoder_right,
                                                   COUNTS_FRAC_BITS - 1)
            if self.kind == MOTION_ALIGN and self.align_squaring:
                # the wall, not the encoders, now defines straight ahead
                self.heading_reference_q4 = counts_q4(encoder_left - encoder_right,
                                                      COUNTS_FRAC_BITS)

    def _output_drive(self, left_q10: int, right_q10: int) -> None:
        self.pwm_left = clamp_pwm(left_q10)
        self.pwm_right = clamp_pwm(right_q10)
        self.mode_left = MOTOR_DRIVE
        self.mode_right = MOTOR_DRIVE

    def output_brake(self) -> None:
        self.pwm_left = 0
        self.pwm_right = 0
        self.mode_left = MOTOR_SHORT_BRAKE
        self.mode_right = MOTOR_SHORT_BRAKE
