/* motion.cpp: see motion.h (each method is the Python method of the same name, without the
 * leading underscore; the same integer operations in the same order). */
#include "motion.h"
#include "config.h"
#include <string.h>
#include "params.h"

int16_t clamp_pwm(int32_t value_q10) {
  return (int16_t)clamp_i32(round_half_even_shift(value_q10, PWM_FRAC_BITS), -PWM_LIMIT, PWM_LIMIT);
}

/* |value| clamped to limit and a non-zero |value| raised to floor, the sign kept (Python's
 * _magnitude_floor; limit and floor are positive). */
static __attribute__((noinline)) int32_t magnitude_floor(int32_t value, int32_t floor, int32_t limit) {
  if (value > limit) return limit;
  if (value < -limit) return -limit;
  if (value > 0 && value < floor) return floor;
  if (value < 0 && value > -floor) return -floor;
  return value;
}

/* average += ALIGN_FILTER * (sample - average): one out-of-line copy for both errors */
static __attribute__((noinline)) int32_t smoothed(int32_t average_q4, int32_t sample_q4) {
  return average_q4 + (((sample_q4 - average_q4) * ALIGN_FILTER_Q10) >> 10);
}

void Motion::init() {
  /* Python's constructor: all but four fields start at 0 or False, which are zero bits. */
  memset(this, 0, sizeof *this);
  kind = MOTION_NONE;
  stage = STAGE_DONE;
  profile.phase = PROFILE_DONE; /* TrapezoidProfile(): zeros, phase DONE */
  turn_sign = 1;
  output_brake();
}

void Motion::set_references(int32_t encoder_left, int32_t encoder_right) {
  heading_reference_q4 = counts_q4(wrap_sub(encoder_left, encoder_right), COUNTS_FRAC_BITS);
  distance_reference_q4 = counts_q4(wrap_add(encoder_left, encoder_right), COUNTS_FRAC_BITS - 1);
}

/* out of line: the three *_init start with it (LTO would copy it into each) */
__attribute__((noinline)) void Motion::begin(uint8_t new_kind, int32_t encoder_left, int32_t encoder_right) {
  kind = new_kind;
  stage = STAGE_RUN;
  start_left = encoder_left;
  start_right = encoder_right;
  progress_q4 = 0;
  brake_ticks = still_ticks = 0;
  stall_ms = 0;
  elapsed_ms = 0;
  settled_ticks = 0;
  stalled = false;
  pd.reset();
}

void Motion::forward_init(uint8_t cells, uint8_t max_pwm, int32_t encoder_left, int32_t encoder_right,
                          const RobotGeometry &geometry) {
  begin(MOTION_FORWARD, encoder_left, encoder_right);
  drive_sign = 1;
  distance_reference_q4 = wrap_add(distance_reference_q4, (int32_t)cells * geometry.cell_counts_q4);
  target_q4 = wrap_sub(distance_reference_q4, counts_q4(wrap_add(encoder_left, encoder_right), COUNTS_FRAC_BITS - 1));
  init_profile(max_pwm);
}

void Motion::init_profile(uint8_t max_pwm) {
  profile.init(target_q4, (int32_t)param_whole(PARAM_PROFILE_START_PWM) << PWM_FRAC_BITS,
               (int32_t)max_pwm << PWM_FRAC_BITS, param_value(PARAM_PROFILE_ACCEL_PWM),
               param_value(PARAM_PROFILE_DECEL_PWM),
               (int32_t)param_whole(PARAM_PROFILE_DECEL_COUNTS) << COUNTS_FRAC_BITS);
}

void Motion::turn_init(int8_t quarter_turns, int32_t encoder_left, int32_t encoder_right,
                       const RobotGeometry &geometry) {
  begin(MOTION_TURN, encoder_left, encoder_right);
  heading_reference_q4 = wrap_add(heading_reference_q4, 2 * (int32_t)quarter_turns * geometry.quarter_turn_counts_q4);
  turn_sign = quarter_turns > 0 ? 1 : -1;
  int32_t difference_now_q4 = counts_q4(wrap_sub(encoder_left, encoder_right), COUNTS_FRAC_BITS);
  int32_t still_to_turn_q4 = wrap_sub(heading_reference_q4, difference_now_q4);
  if (turn_sign < 0) still_to_turn_q4 = wrap_neg(still_to_turn_q4);
  target_q4 = still_to_turn_q4 >> 1;
  init_profile((uint8_t)param_whole(PARAM_TURN_MAX_PWM));
}

void Motion::recentre_init(int32_t encoder_left, int32_t encoder_right) {
  begin(MOTION_FORWARD, encoder_left, encoder_right);
  int32_t error_q4 = wrap_sub(distance_reference_q4, counts_q4(wrap_add(encoder_left, encoder_right), COUNTS_FRAC_BITS - 1));
  drive_sign = error_q4 >= 0 ? 1 : -1;
  target_q4 = error_q4 >= 0 ? error_q4 : wrap_neg(error_q4);
  init_profile((uint8_t)param_whole(PARAM_PROFILE_START_PWM));
}

void Motion::square_to_reference_init(int32_t encoder_left, int32_t encoder_right) {
  begin(MOTION_TURN, encoder_left, encoder_right);
  int32_t error_q4 = wrap_sub(heading_reference_q4, counts_q4(wrap_sub(encoder_left, encoder_right), COUNTS_FRAC_BITS));
  turn_sign = error_q4 >= 0 ? 1 : -1;
  if (turn_sign < 0) error_q4 = wrap_neg(error_q4);
  target_q4 = error_q4 >> 1;
  init_profile((uint8_t)param_whole(PARAM_TURN_MAX_PWM));
}

void Motion::align_init(int32_t encoder_left, int32_t encoder_right) {
  begin(MOTION_ALIGN, encoder_left, encoder_right);
  align_measure_ticks = 0;
  align_distance_error_q4 = align_rotation_error_q4 = 0;
  align_squaring = false;
  align_target_q4 = (int16_t)param_value(PARAM_ALIGN_FRONT_TARGET_MM);
  profile.pwm_q10 = 0;
  profile.phase = PROFILE_DONE;
}

void Motion::brake_init(int32_t encoder_left, int32_t encoder_right) {
  begin(MOTION_BRAKE, encoder_left, encoder_right);
  enter_brake();
}

void Motion::update(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right,
                    uint16_t dt_ms, const WallSensor &walls) {
  elapsed_ms += dt_ms;
  if (stage == STAGE_RUN) {
    if (kind == MOTION_FORWARD) forward(encoder_left, encoder_right, delta_left, delta_right, walls);
    else if (kind == MOTION_TURN) turn(encoder_left, encoder_right, delta_left, delta_right);
    else if (kind == MOTION_ALIGN) align(walls);
    else enter_brake();
    if (stage == STAGE_RUN) watch_stall(delta_left, delta_right, dt_ms);
  }
  if (stage == STAGE_BRAKE) brake(encoder_left, encoder_right, delta_left, delta_right);
  if (stage == STAGE_DONE) output_brake();
}

void Motion::forward(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right,
                     const WallSensor &walls) {
  int32_t travelled = wrap_add(wrap_sub(encoder_left, start_left), wrap_sub(encoder_right, start_right));
  int32_t speed_sum = wrap_add(delta_left, delta_right);
  if (drive_sign < 0) { /* backwards (recentre_init): progress and speed count backwards */
    travelled = wrap_neg(travelled);
    speed_sum = wrap_neg(speed_sum);
  }
  if (profile_done(travelled, speed_sum)) return;
  int32_t pwm_q10 = drive_sign > 0 ? profile.pwm_q10 : -profile.pwm_q10;
  int32_t error_q4 = wrap_sub(counts_q4(wrap_sub(encoder_left, encoder_right), COUNTS_FRAC_BITS), heading_reference_q4);
  int32_t correction_q10 = pd.update(error_q4, param_value(PARAM_KP_STRAIGHT), param_value(PARAM_KD_STRAIGHT));
  int32_t side_kp_q10 = param_value(PARAM_SIDE_KP);
  if (side_kp_q10 > 0 && drive_sign > 0) { /* both side walls seen: steer to the middle */
    int16_t left_q4 = walls.distance_q4(IR_LEFT), right_q4 = walls.distance_q4(IR_RIGHT);
    int16_t threshold_q4 = walls.side_threshold_q4();
    if (left_q4 < threshold_q4 && right_q4 < threshold_q4)
      correction_q10 += (side_kp_q10 * (int32_t)(left_q4 - right_q4)) >> (GAIN_DISTANCE_SHIFT + 1);
  }
  output_drive(pwm_q10 - correction_q10, pwm_q10 + correction_q10);
}

/* The profile step that starts forward and turn: progress = half the travelled sum, the speed
 * half the speed sum clipped to 0..SPEED_LIMIT_Q4, the brake lead half the speed. True (and the
 * brake entered) when the profile is done. */
OUT_OF_LINE_THIS bool Motion::profile_done(int32_t travelled_sum, int32_t speed_sum) {
  progress_q4 = counts_q4(travelled_sum, COUNTS_FRAC_BITS - 1);
  int32_t speed_q4 = clamp_i32(speed_sum, 0, SPEED_LIMIT_Q4 >> (COUNTS_FRAC_BITS - 1)) << (COUNTS_FRAC_BITS - 1);
  profile.update(progress_q4, speed_q4, speed_q4 >> BRAKE_LEAD_SHIFT);
  if (profile.phase != PROFILE_DONE) return false;
  enter_brake();
  return true;
}

void Motion::turn(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right) {
  int32_t left_counts = wrap_sub(encoder_left, start_left), right_counts = wrap_sub(encoder_right, start_right);
  int32_t turned = wrap_sub(left_counts, right_counts);
  int32_t drift_sum = wrap_add(left_counts, right_counts);
  int32_t speed_difference = wrap_sub(delta_left, delta_right);
  if (turn_sign < 0) {
    turned = wrap_neg(turned);
    speed_difference = wrap_neg(speed_difference);
  }
  if (profile_done(turned, speed_difference)) return;
  int32_t pwm_q10 = profile.pwm_q10;
  int32_t drift_q4 = counts_q4(drift_sum, COUNTS_FRAC_BITS - 1);
  int32_t correction_q10 = pd.update(drift_q4, param_value(PARAM_KP_ROTATION), param_value(PARAM_KD_ROTATION));
  int32_t signed_pwm_q10 = turn_sign > 0 ? pwm_q10 : -pwm_q10;
  output_drive(signed_pwm_q10 - correction_q10, -signed_pwm_q10 - correction_q10);
}

void Motion::align(const WallSensor &walls) {
  int16_t front_left_q4 = walls.distance_q4(IR_FRONT_LEFT);
  int16_t front_right_q4 = walls.distance_q4(IR_FRONT_RIGHT);
  int32_t distance_error_q4 = (((int32_t)front_left_q4 + front_right_q4) >> 1) - align_target_q4;
  int32_t rotation_error_q4 = (int32_t)front_right_q4 - front_left_q4; /* > 0: turned clockwise, rotate left */
  if (align_measure_ticks < ALIGN_MEASURE_TICKS) {
    align_distance_error_q4 += distance_error_q4;
    align_rotation_error_q4 += rotation_error_q4;
    align_measure_ticks++;
    output_brake();
    if (align_measure_ticks == ALIGN_MEASURE_TICKS) { /* the sums become the means */
      align_distance_error_q4 >>= ALIGN_MEASURE_SHIFT;
      align_rotation_error_q4 >>= ALIGN_MEASURE_SHIFT;
      int32_t mean_distance_q4 = align_distance_error_q4 + align_target_q4;
      if (mean_distance_q4 >= walls.front_threshold_q4()) {
        enter_brake(); /* no wall in front: nothing to align on */
        return;
      }
      int32_t rotation_q4 = align_rotation_error_q4;
      align_squaring = rotation_q4 > ALIGN_SQUARE_MIN_Q4 || rotation_q4 < -ALIGN_SQUARE_MIN_Q4;
    }
    return;
  }
  align_distance_error_q4 = smoothed(align_distance_error_q4, distance_error_q4);
  align_rotation_error_q4 = smoothed(align_rotation_error_q4, rotation_error_q4);
  int32_t distance_q4 = align_distance_error_q4;
  int32_t rotation_q4 = align_squaring ? align_rotation_error_q4 : 0;
  pd.error_q4 = (int16_t)rotation_q4; /* a filtered difference of two distances: |.| <= 16,000 */
  bool distance_ok = distance_q4 >= -ALIGN_TOLERANCE_Q4 && distance_q4 <= ALIGN_TOLERANCE_Q4;
  bool rotation_ok = rotation_q4 >= -ALIGN_TOLERANCE_Q4 && rotation_q4 <= ALIGN_TOLERANCE_Q4;
  if (distance_ok && rotation_ok) {
    settled_ticks++;
    if (settled_ticks >= ALIGN_SETTLE_TICKS) {
      enter_brake();
      return;
    }
    output_brake();
    return;
  }
  settled_ticks = 0;
  if (elapsed_ms >= ALIGN_TIMEOUT_MS) {
    enter_brake();
    return;
  }
  int32_t gain_q10 = param_value(PARAM_ALIGN_KP);
  int32_t forward_q10 =
      distance_ok ? 0 : magnitude_floor((gain_q10 * distance_q4) >> GAIN_DISTANCE_SHIFT, ALIGN_MIN_PWM_Q10, ALIGN_MAX_PWM_Q10);
  int32_t rotate_q10 =
      rotation_ok ? 0 : magnitude_floor((gain_q10 * rotation_q4) >> GAIN_DISTANCE_SHIFT, ALIGN_MIN_PWM_Q10, ALIGN_MAX_PWM_Q10);
  profile.pwm_q10 = forward_q10;
  output_drive(forward_q10 - rotate_q10, forward_q10 + rotate_q10);
}

void Motion::watch_stall(int32_t delta_left, int32_t delta_right, uint16_t dt_ms) {
  bool driving = pwm_left != 0 || pwm_right != 0;
  if (driving && delta_left == 0 && delta_right == 0) {
    stall_ms = (uint16_t)(stall_ms + dt_ms);
    if (stall_ms >= STALL_MS) {
      stalled = true;
      enter_brake();
    }
  } else {
    stall_ms = 0;
  }
}

void Motion::enter_brake() {
  stage = STAGE_BRAKE;
  brake_ticks = still_ticks = 0;
  profile.pwm_q10 = 0;
  output_brake();
}

void Motion::brake(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right) {
  output_brake();
  brake_ticks++;
  if (delta_left == 0 && delta_right == 0) still_ticks++;
  else still_ticks = 0;
  if (still_ticks >= BRAKE_STILL_TICKS || brake_ticks >= BRAKE_MAX_TICKS) finish(encoder_left, encoder_right);
}

OUT_OF_LINE_THIS void Motion::finish(int32_t encoder_left, int32_t encoder_right) {
  stage = STAGE_DONE;
  if (kind == MOTION_TURN || kind == MOTION_ALIGN) {
    distance_reference_q4 = counts_q4(wrap_add(encoder_left, encoder_right), COUNTS_FRAC_BITS - 1);
    if (kind == MOTION_ALIGN && align_squaring)
      heading_reference_q4 = counts_q4(wrap_sub(encoder_left, encoder_right), COUNTS_FRAC_BITS);
  }
}

void Motion::output_drive(int32_t left_q10, int32_t right_q10) {
  pwm_left = clamp_pwm(left_q10);
  pwm_right = clamp_pwm(right_q10);
  mode_left = mode_right = MOTOR_DRIVE;
}

/* out of line: it is the outcome of most branches of the tick (LTO would copy it into each) */
__attribute__((noinline)) void Motion::output_brake() {
  pwm_left = pwm_right = 0;
  mode_left = mode_right = MOTOR_SHORT_BRAKE;
}
