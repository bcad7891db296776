/* profile.h: the trapezoidal speed profile of the paper's section G, in PWM per control tick
 * (mirror of emulator/controller/profile.py and its notes in docs/CONTROLLER.md): start at
 * start_pwm, add accel_pwm per tick up to max_pwm, from decel_counts before the target (or
 * earlier, when the measured speed needs longer to slow down) subtract decel_pwm per tick down
 * to a floor of start_pwm; PROFILE_DONE brake_lead_counts before the target. */
#ifndef MICROMOUSE_PROFILE_H
#define MICROMOUSE_PROFILE_H

#include <stdint.h>
#include <string.h>

/* The IEEE-754 bits of a float (a copy, no conversion). For numbers that are not NaN, the sign
 * is the top bit, and magnitudes compare as the unsigned integers of their bits (|x| <= |y|
 * exactly when bits(|x|) <= bits(|y|)): a 32-bit integer comparison instead of a soft-float call.
 * NaN's magnitude bits are above 0x7F800000 (infinity). */
static inline uint32_t float_bits(float value) {
  uint32_t bits;
  memcpy(&bits, &value, sizeof bits);
  return bits;
}
static inline uint32_t magnitude_bits(float value) { return float_bits(value) & 0x7FFFFFFFUL; }
#define NAN_MAGNITUDE_BITS_ABOVE 0x7F800000UL
/* value <= bound, for a bound >= +0.0 (sign bit clear) and neither NaN: the signed views of the
 * bits order every non-negative float as the float, and put every negative one (-0.0 included)
 * below them. value < bound the same way when value is not -0.0 or the bound is > 0. Both are
 * also exact for any value (not NaN) when the other operand is the one known > 0. */
static inline bool at_most(float value, float nonnegative_bound) {
  return (int32_t)float_bits(value) <= (int32_t)float_bits(nonnegative_bound);
}
static inline bool below(float value, float nonnegative_bound) {
  return (int32_t)float_bits(value) < (int32_t)float_bits(nonnegative_bound);
}

#define PROFILE_ACCEL 0
#define PROFILE_CRUISE 1
#define PROFILE_DECEL 2
#define PROFILE_DONE 3

/* Motor lag margin: the wheels keep the old speed for about this many ticks. */
#define PROFILE_LAG_TICKS 2.0f

/* The profile's comparisons are at_most/below: every bound they test against is >= +0.0 (the
 * PWM parameters, decel_counts and the brake lead are, the speed is >= 0, the PWM stays >= 0
 * but after a decel step, where it is compared with the start PWM and is never -0.0 because
 * decel_pwm > 0), and nothing is NaN. */

/* Counts travelled while the speed falls from pwm to floor_pwm at decel_pwm per tick, assuming
 * speed proportional to PWM, plus the motor lag. */
float stopping_counts(float pwm, float floor_pwm, float decel_pwm, float speed_counts_per_tick);

struct TrapezoidProfile {
  float total_counts;
  float start_pwm;
  float max_pwm;
  float accel_pwm;
  float decel_pwm;
  float decel_counts;
  /* Python's brake_lead_counts (the last update's brake_lead) is not kept: nothing reads it (4 B
   * of SRAM). */
  float pwm;
  unsigned char phase;

  void init(float total, float start, float max, float accel, float decel, float decel_at_counts);
  /* The PWM for this tick, given the counts travelled since init and the current speed (counts
   * per tick, >= 0). Returns 0 once the target (minus the brake lead) is reached. */
  float update(float travelled_counts, float speed_counts_per_tick, float brake_lead = 0.0f);
};

#endif /* MICROMOUSE_PROFILE_H */
