/* profile.cpp: see profile.h. */
#include "profile.h"
#include "config.h"

float stopping_counts(float pwm, float floor_pwm, float decel_pwm, float speed_counts_per_tick) {
  /* speed > 0.0 from its bits (a speed is never NaN: a positive signed view of the bits is a
   * positive number); the lag term of both returns formed once (0 when the speed is not positive) */
  bool moving = (int32_t)float_bits(speed_counts_per_tick) > 0;
  float lag_counts = moving ? speed_counts_per_tick * PROFILE_LAG_TICKS : 0.0f;
  if (at_most(pwm, floor_pwm) || !moving) return lag_counts;
  float ticks = (pwm - floor_pwm) / decel_pwm;
  float mean_speed = speed_counts_per_tick * (pwm + floor_pwm) / (pwm + pwm); /* 2 * pwm, exact */
  return ticks * mean_speed + lag_counts;
}

void TrapezoidProfile::init(float total, float start, float max, float accel, float decel,
                            float decel_at_counts) {
  total_counts = total;
  start_pwm = below(start, max) ? start : max;
  max_pwm = max;
  accel_pwm = accel;
  decel_pwm = decel;
  decel_counts = decel_at_counts;
  pwm = start_pwm;
  phase = (int32_t)float_bits(total) > 0 ? PROFILE_ACCEL : PROFILE_DONE; /* total > 0.0 (never NaN) */
  if (phase == PROFILE_DONE) pwm = 0.0f;
}

/* OUT_OF_LINE_THIS (config.h): its fields through this (-80 B) */
OUT_OF_LINE_THIS float TrapezoidProfile::update(float travelled_counts, float speed_counts_per_tick, float brake_lead) {
  if (phase == PROFILE_DONE) return 0.0f;
  float remaining = total_counts - travelled_counts;
  if (at_most(remaining, brake_lead)) {
    phase = PROFILE_DONE;
    pwm = 0.0f;
    return 0.0f;
  }
  /* stopping_counts (two divisions) only when the paper's decel point has not decided it */
  if (phase != PROFILE_DECEL &&
      (at_most(remaining, decel_counts) ||
       at_most(remaining, stopping_counts(pwm, start_pwm, decel_pwm, speed_counts_per_tick) + brake_lead)))
    phase = PROFILE_DECEL;
  if (phase == PROFILE_ACCEL) {
    pwm += accel_pwm;
    if (at_most(max_pwm, pwm)) { /* pwm >= max_pwm */
      pwm = max_pwm;
      phase = PROFILE_CRUISE;
    }
  } else if (phase == PROFILE_DECEL) {
    pwm -= decel_pwm;
    if (below(pwm, start_pwm)) pwm = start_pwm;
  }
  return pwm;
}
