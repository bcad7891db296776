/* motion.cpp: see motion.h (each method is the Python method of the same name, without the
 * leading underscore). */
#include "motion.h"
#include "config.h"
#include <math.h>
#include <string.h>
#include "params.h"

/* int(round(value)) with the result saturated to +-limit (limit_bits: the bits of (float)limit);
 * NaN: 0. One integer magnitude test (profile.h: float_bits) instead of two soft-float
 * comparisons; lrint rounds half to even in the default rounding mode (avr-libc always), as
 * Python's round(). */
static __attribute__((noinline)) int16_t round_saturated(float value, int16_t limit, uint32_t limit_bits) {
  uint32_t magnitude = magnitude_bits(value);
  if (magnitude > limit_bits) { /* |value| > limit, or NaN */
    if (magnitude > NAN_MAGNITUDE_BITS_ABOVE) return 0;
    return float_bits(value) >> 31 ? (int16_t)-limit : limit;
  }
  return (int16_t)lrintf(value);
}

int16_t round_to_i16(float value) { return round_saturated(value, 32767, float_bits(32767.0f)); }

int16_t clamp_pwm(float value) { return round_saturated(value, PWM_LIMIT, float_bits((float)PWM_LIMIT)); }

/* |value| clamped to limit and a non-zero |value| raised to floor, the sign kept (Python's
 * _magnitude_floor; limit and floor are positive). The magnitude tests compare bits (profile.h:
 * float_bits): 0 < m < floor as one unsigned test of m - 1 (m = 0 wraps to the largest). */
static __attribute__((noinline)) float magnitude_floor(float value, float floor, float limit) {
  uint32_t magnitude = magnitude_bits(value);
  float result;
  if (magnitude > NAN_MAGNITUDE_BITS_ABOVE) return value; /* NaN: every comparison is false */
  if (magnitude > float_bits(limit)) result = limit;
  else if (magnitude - 1 < float_bits(floor) - 1) result = floor;
  else return value;
  /* value is a non-zero number here: value < 0 is its sign bit */
  return float_bits(value) >> 31 ? -result : result;
}

/* average += ALIGN_FILTER * (sample - average): one out-of-line copy for both errors */
static __attribute__((noinline)) float smoothed(float average, float sample) {
  return average + ALIGN_FILTER * (sample - average);
}

__attribute__((noinline)) float counts_halved(int32_t counts, uint8_t halvings) {
  float value = (float)counts;
  if (counts == 0) return value;
  /* |value| >= 1: lowering the exponent field by <= 2 stays far from the denormals (two constant
   * steps: a variable 32-bit shift would be a loop on the AVR) */
  uint32_t bits = float_bits(value) - (halvings == 2 ? 2UL << 23 : 1UL << 23);
  memcpy(&value, &bits, sizeof value);
  return value;
}

static_assert(BRAKE_LEAD_TICKS == 0.5f, "forward() and turn() form speed * BRAKE_LEAD_TICKS as a halving");

void Motion::init() {
  /* Python's constructor: all but four fields start at 0, 0.0 or False, which are zero bits. */
  memset(this, 0, sizeof *this);
  kind = MOTION_NONE;
  stage = STAGE_DONE;
  profile.phase = PROFILE_DONE; /* TrapezoidProfile(): zeros, phase DONE */
  turn_sign = 1;
  output_brake();
}

void Motion::set_references(int32_t encoder_left, int32_t encoder_right) {
  heading_reference_counts = (float)(encoder_left - encoder_right);
  distance_reference_counts = half_counts(encoder_left + encoder_right);
}

/* out of line: the three *_init start with it (LTO would copy it into each) */
__attribute__((noinline)) void Motion::begin(uint8_t new_kind, int32_t encoder_left, int32_t encoder_right) {
  kind = new_kind;
  stage = STAGE_RUN;
  start_left = encoder_left;
  start_right = encoder_right;
  progress_counts = 0.0f;
  brake_ticks = still_ticks = 0;
  stall_ms = 0;
  elapsed_ms = 0;
  settled_ticks = 0;
  stalled = false;
  pd.reset();
}

void Motion::forward_init(uint8_t cells, float max_pwm, int32_t encoder_left, int32_t encoder_right,
                          const RobotGeometry &geometry) {
  begin(MOTION_FORWARD, encoder_left, encoder_right);
  distance_reference_counts += (float)cells * geometry.cell_counts;
  target_counts = distance_reference_counts - half_counts(encoder_left + encoder_right);
  init_profile(max_pwm);
}

void Motion::init_profile(float max_pwm) {
  profile.init(target_counts, param_value(PARAM_PROFILE_START_PWM), max_pwm,
               param_value(PARAM_PROFILE_ACCEL_PWM), param_value(PARAM_PROFILE_DECEL_PWM),
               param_value(PARAM_PROFILE_DECEL_COUNTS));
}

void Motion::turn_init(int8_t quarter_turns, int32_t encoder_left, int32_t encoder_right,
                       const RobotGeometry &geometry) {
  begin(MOTION_TURN, encoder_left, encoder_right);
  /* 2.0 * quarter_turns and 0.5 * turn_sign are exact small numbers: formed without float ops */
  heading_reference_counts += (float)(2 * quarter_turns) * geometry.quarter_turn_counts;
  turn_sign = quarter_turns > 0 ? 1 : -1;
  float difference_now = (float)(encoder_left - encoder_right);
  target_counts = (turn_sign > 0 ? 0.5f : -0.5f) * (heading_reference_counts - difference_now);
  init_profile(param_value(PARAM_TURN_MAX_PWM));
}

void Motion::align_init(int32_t encoder_left, int32_t encoder_right) {
  begin(MOTION_ALIGN, encoder_left, encoder_right);
  align_measure_ticks = 0;
  align_distance_error_mm = align_rotation_error_mm = 0.0f;
  align_squaring = false;
  align_target_mm = param_value(PARAM_ALIGN_FRONT_TARGET_MM);
  profile.pwm = 0.0f;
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
  if (profile_done((encoder_left - start_left) + (encoder_right - start_right), delta_left + delta_right)) return;
  float pwm = profile.pwm;
  float error = (float)(encoder_left - encoder_right) - heading_reference_counts;
  float correction = pd.update(error, param_value(PARAM_KP_STRAIGHT), param_value(PARAM_KD_STRAIGHT));
  float side_kp = param_value(PARAM_SIDE_KP);
  /* side_kp > 0 from its bits: a parameter is never NaN (param_set and the EEPROM check refuse it),
   * so a positive signed view of the bits is exactly a positive value */
  if ((int32_t)float_bits(side_kp) > 0) { /* _side_error_mm: both side walls seen */
    float left = walls.distance_mm(IR_LEFT), right = walls.distance_mm(IR_RIGHT);
    float threshold = walls.side_threshold_mm();
    /* the threshold parameter is >= 10 mm (> 0) and distances are never NaN: below() is exact */
    if (below(left, threshold) && below(right, threshold)) correction += side_kp * (0.5f * (left - right));
  }
  output_drive(pwm - correction, pwm + correction);
}

/* The profile step that starts forward and turn: progress_counts = 0.5 * travelled_sum, the speed
 * 0.5 * speed_sum clipped at 0 (speed < 0.0 exactly when the sum is < 0), the brake lead
 * speed * BRAKE_LEAD_TICKS = speed_sum / 4 (exact). True (and the brake entered) when the profile
 * is done; otherwise the profile's pwm is what update returned. */
OUT_OF_LINE_THIS bool Motion::profile_done(int32_t travelled_sum, int32_t speed_sum) {
  progress_counts = half_counts(travelled_sum);
  if (speed_sum < 0) speed_sum = 0;
  profile.update(progress_counts, half_counts(speed_sum), counts_halved(speed_sum, 2));
  if (profile.phase != PROFILE_DONE) return false;
  enter_brake();
  return true;
}

void Motion::turn(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right) {
  int32_t left_counts = encoder_left - start_left, right_counts = encoder_right - start_right;
  int32_t turned = left_counts - right_counts;
  int32_t drift_counts = left_counts + right_counts;
  int32_t speed_difference = delta_left - delta_right;
  if (turn_sign < 0) { /* sign * x without a multiplication */
    turned = -turned;
    speed_difference = -speed_difference;
  }
  if (profile_done(turned, speed_difference)) return;
  float pwm = profile.pwm;
  float drift = half_counts(drift_counts);
  float correction = pd.update(drift, param_value(PARAM_KP_ROTATION), param_value(PARAM_KD_ROTATION));
  float signed_pwm = turn_sign > 0 ? pwm : -pwm;
  output_drive(signed_pwm - correction, -signed_pwm - correction);
}

void Motion::align(const WallSensor &walls) {
  float front_left = walls.distance_mm(IR_FRONT_LEFT);
  float front_right = walls.distance_mm(IR_FRONT_RIGHT);
  float distance_error = 0.5f * (front_left + front_right) - align_target_mm;
  float rotation_error = front_right - front_left; /* > 0: turned clockwise, rotate left */
  if (align_measure_ticks < ALIGN_MEASURE_TICKS) {
    align_distance_error_mm += distance_error / ALIGN_MEASURE_TICKS;
    align_rotation_error_mm += rotation_error / ALIGN_MEASURE_TICKS;
    align_measure_ticks++;
    output_brake();
    if (align_measure_ticks == ALIGN_MEASURE_TICKS) {
      float mean_distance_mm = align_distance_error_mm + align_target_mm;
      if (at_most(walls.front_threshold_mm(), mean_distance_mm)) { /* >=; the threshold is >= 10 mm */
        enter_brake(); /* no wall in front: nothing to align on */
        return;
      }
      float rotation_mm = align_rotation_error_mm;
      /* > 5 or < -5, from the bits (profile.h): the distances are clamped to 0..1000 mm, never NaN */
      align_squaring = magnitude_bits(rotation_mm) > float_bits(ALIGN_SQUARE_MIN_MM);
    }
    return;
  }
  align_distance_error_mm = smoothed(align_distance_error_mm, distance_error);
  align_rotation_error_mm = smoothed(align_rotation_error_mm, rotation_error);
  float distance_f = align_distance_error_mm;
  float rotation_f = align_squaring ? align_rotation_error_mm : 0.0f;
  pd.error = rotation_f;
  /* -1.5 <= x <= 1.5, from the bits (profile.h; NaN would be false either way) */
  bool distance_ok = magnitude_bits(distance_f) <= float_bits(ALIGN_TOLERANCE_MM);
  bool rotation_ok = magnitude_bits(rotation_f) <= float_bits(ALIGN_TOLERANCE_MM);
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
  float gain = param_value(PARAM_ALIGN_KP);
  float forward_pwm = distance_ok ? 0.0f : magnitude_floor(gain * distance_f, ALIGN_MIN_PWM, ALIGN_MAX_PWM);
  float rotate = rotation_ok ? 0.0f : magnitude_floor(gain * rotation_f, ALIGN_MIN_PWM, ALIGN_MAX_PWM);
  profile.pwm = forward_pwm;
  output_drive(forward_pwm - rotate, forward_pwm + rotate);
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
  profile.pwm = 0.0f;
  output_brake();
}

void Motion::brake(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right) {
  output_brake();
  brake_ticks++;
  if (delta_left == 0 && delta_right == 0) still_ticks++;
  else still_ticks = 0;
  if (still_ticks >= BRAKE_STILL_TICKS || brake_ticks >= BRAKE_MAX_TICKS) finish(encoder_left, encoder_right);
}

void Motion::finish(int32_t encoder_left, int32_t encoder_right) {
  stage = STAGE_DONE;
  if (kind == MOTION_TURN || kind == MOTION_ALIGN) {
    distance_reference_counts = half_counts(encoder_left + encoder_right);
    if (kind == MOTION_ALIGN && align_squaring) heading_reference_counts = (float)(encoder_left - encoder_right);
  }
}

void Motion::output_drive(float left, float right) {
  pwm_left = clamp_pwm(left);
  pwm_right = clamp_pwm(right);
  mode_left = mode_right = MOTOR_DRIVE;
}

/* out of line: it is the outcome of most branches of the tick (LTO would copy it into each) */
__attribute__((noinline)) void Motion::output_brake() {
  pwm_left = pwm_right = 0;
  mode_left = mode_right = MOTOR_SHORT_BRAKE;
}
