/* motion.cpp: see motion.h. */
#include "motion.h"
#include "odometry.h"
#include "params.h"
#include "protocol_generated.h"

static int16_t clamp_pwm(float value, float limit) {
  if (value > limit) value = limit;
  if (value < -limit) value = -limit;
  return (int16_t)(value >= 0.0f ? value + 0.5f : value - 0.5f);
}

static void set_drive(ActuatorFrame &out, int16_t left, int16_t right) {
  out.pwm_left = left;
  out.pwm_right = right;
  out.mode_left = MOTOR_MODE_DRIVE;
  out.mode_right = MOTOR_MODE_DRIVE;
}

static void set_brake(ActuatorFrame &out) {
  out.pwm_left = out.pwm_right = 0;
  out.mode_left = out.mode_right = MOTOR_MODE_SHORT_BRAKE;
}

void Motion::reset() {
  kind = MOTION_NONE;
  stage = STAGE_DONE;
  turn_sign = 1;
  still_ticks = brake_ticks = align_good_ticks = 0;
  align_ticks = 0;
  start_left = start_right = 0;
  travelled_counts = 0.0f;
  profile.init(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f);
  pd.reset();
  last_pwm_left = last_pwm_right = 0;
}

static void start_common(Motion &m, uint8_t kind, const SensorFrame &now) {
  m.kind = kind;
  m.stage = STAGE_RUN;
  m.still_ticks = m.brake_ticks = m.align_good_ticks = 0;
  m.align_ticks = 0;
  m.start_left = now.encoder_left;
  m.start_right = now.encoder_right;
  m.travelled_counts = 0.0f;
  m.geometry.load();
  m.pd.reset();
}

void Motion::forward_init(uint8_t cells, uint8_t max_pwm, const SensorFrame &now) {
  start_common(*this, MOTION_FORWARD, now);
  profile.init(geometry.cell_counts * cells, param_value(PARAM_PROFILE_START_PWM), max_pwm,
               param_value(PARAM_PROFILE_ACCEL_PWM), param_value(PARAM_PROFILE_DECEL_PWM),
               param_value(PARAM_PROFILE_DECEL_COUNTS));
}

void Motion::turn_init(int8_t quarter_turns, const SensorFrame &now) {
  start_common(*this, MOTION_TURN, now);
  turn_sign = quarter_turns < 0 ? -1 : 1;
  uint8_t quarters = (uint8_t)(quarter_turns < 0 ? -quarter_turns : quarter_turns);
  profile.init(geometry.quarter_turn_counts * quarters, param_value(PARAM_PROFILE_START_PWM),
               param_value(PARAM_TURN_MAX_PWM), param_value(PARAM_PROFILE_ACCEL_PWM),
               param_value(PARAM_PROFILE_DECEL_PWM), param_value(PARAM_PROFILE_DECEL_COUNTS));
}

void Motion::align_init(const SensorFrame &now) { start_common(*this, MOTION_ALIGN, now); }

void Motion::brake_init() {
  kind = MOTION_BRAKE;
  stage = STAGE_BRAKE;
  still_ticks = brake_ticks = 0;
}

void Motion::update(const SensorFrame &sensors, const Odometry &odometry, const WallSensor &walls,
                    uint16_t period_ms, ActuatorFrame &out) {
  if (kind == MOTION_NONE || stage == STAGE_DONE) {
    set_brake(out);
    return;
  }
  int32_t left = sensors.encoder_left - start_left;
  int32_t right = sensors.encoder_right - start_right;
  int32_t dl = odometry.delta_left_counts, dr = odometry.delta_right_counts;
  if (stage == STAGE_BRAKE) {
    set_brake(out);
    brake_ticks++;
    still_ticks = (dl == 0 && dr == 0) ? (uint8_t)(still_ticks + 1) : 0;
    if (still_ticks >= MOTION_BRAKE_STILL_TICKS || brake_ticks >= MOTION_BRAKE_MAX_TICKS)
      stage = STAGE_DONE;
    return;
  }
  float limit = 255.0f;
  if (kind == MOTION_FORWARD) {
    travelled_counts = 0.5f * (float)(left + right);
    float speed = 0.5f * (float)((dl < 0 ? -dl : dl) + (dr < 0 ? -dr : dr));
    float v = profile.update(travelled_counts, speed, 0.0f);
    if (profile.phase == PROFILE_DONE) {
      stage = STAGE_BRAKE;
      set_brake(out);
      return;
    }
    float correction = pd.update((float)(left - right), param_value(PARAM_KP_STRAIGHT),
                                 param_value(PARAM_KD_STRAIGHT));
    float side_kp = param_value(PARAM_SIDE_KP);
    if (side_kp > 0.0f && (walls.wall_flags & (WALL_LEFT | WALL_RIGHT)) == (WALL_LEFT | WALL_RIGHT))
      correction += side_kp * (walls.distance_mm[IR_RIGHT] - walls.distance_mm[IR_LEFT]) * 0.5f;
    set_drive(out, clamp_pwm(v - correction, limit), clamp_pwm(v + correction, limit));
  } else if (kind == MOTION_TURN) {
    travelled_counts = 0.5f * (float)(turn_sign * left - turn_sign * right);
    float speed = 0.5f * (float)((dl < 0 ? -dl : dl) + (dr < 0 ? -dr : dr));
    float v = profile.update(travelled_counts, speed, 0.0f);
    if (profile.phase == PROFILE_DONE) {
      stage = STAGE_BRAKE;
      set_brake(out);
      return;
    }
    float correction = pd.update((float)(left + right), param_value(PARAM_KP_ROTATION),
                                 param_value(PARAM_KD_ROTATION));
    set_drive(out, clamp_pwm(turn_sign * v - correction, limit),
              clamp_pwm(-turn_sign * v - correction, limit));
  } else { /* MOTION_ALIGN */
    float kp = param_value(PARAM_ALIGN_KP);
    float fl = walls.mean_distance_mm[IR_FRONT_LEFT], fr = walls.mean_distance_mm[IR_FRONT_RIGHT];
    float distance_error = 0.5f * (fl + fr) - param_value(PARAM_ALIGN_FRONT_TARGET_MM);
    float angle_error = fr - fl;
    pd.error = distance_error;
    float turn_limit = param_value(PARAM_TURN_MAX_PWM);
    float forward = kp * distance_error, rotate = kp * angle_error;
    set_drive(out, clamp_pwm(forward - rotate, turn_limit), clamp_pwm(forward + rotate, turn_limit));
    align_ticks++;
    bool good = distance_error < ALIGN_DONE_MM && distance_error > -ALIGN_DONE_MM &&
                angle_error < ALIGN_DONE_MM && angle_error > -ALIGN_DONE_MM;
    align_good_ticks = good ? (uint8_t)(align_good_ticks + 1) : 0;
    if (align_good_ticks >= ALIGN_DONE_TICKS ||
        (uint32_t)align_ticks * period_ms >= ALIGN_TIMEOUT_MS) {
      stage = STAGE_BRAKE;
      set_brake(out);
    }
  }
  last_pwm_left = out.pwm_left;
  last_pwm_right = out.pwm_right;
}
