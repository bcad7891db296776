/* profile.h: the trapezoidal speed profile of the paper's section G in integers, PWM in Q10 per
 * control tick and counts in Q4 (mirror of emulator/controller/profile.py and its notes in
 * docs/CONTROLLER.md): start at start_pwm, add accel_pwm per tick up to max_pwm, from
 * decel_counts before the target (or earlier, when the measured speed needs longer to slow
 * down) subtract decel_pwm per tick down to a floor of start_pwm; PROFILE_DONE brake_lead
 * counts before the target. */
#ifndef MICROMOUSE_PROFILE_H
#define MICROMOUSE_PROFILE_H

#include <stdint.h>

#define PROFILE_ACCEL 0
#define PROFILE_CRUISE 1
#define PROFILE_DECEL 2
#define PROFILE_DONE 3

/* Motor lag margin: the wheels keep the old speed for about this many ticks. */
#define PROFILE_LAG_TICKS 2
/* The deceleration's length in ticks (Q4) is held to this, so its product with a speed
 * (< 2^15 in Q4) stays inside 32 bits. */
#define STOPPING_TICKS_LIMIT_Q4 0xFFFFUL

/* Counts (Q4) travelled while the speed falls from pwm to floor_pwm at decel_pwm per tick,
 * assuming speed proportional to PWM, plus the motor lag (speed_q4 >= 0, decel_pwm_q10 > 0). */
int32_t stopping_counts_q4(int32_t pwm_q10, int32_t floor_pwm_q10, int32_t decel_pwm_q10, int32_t speed_q4);

struct TrapezoidProfile {
  int32_t total_q4;
  int32_t start_pwm_q10;
  int32_t max_pwm_q10;
  int32_t accel_pwm_q10;
  int32_t decel_pwm_q10;
  int32_t decel_counts_q4;
  int32_t pwm_q10;
  uint8_t phase;

  void init(int32_t total, int32_t start, int32_t max, int32_t accel, int32_t decel, int32_t decel_at);
  /* The PWM (Q10) for this tick, given the counts travelled since init and the current speed
   * (Q4 counts per tick, >= 0). Returns 0 once the target (minus the brake lead) is reached. */
  int32_t update(int32_t travelled_q4, int32_t speed_q4, int32_t brake_lead_q4);
};

#endif /* MICROMOUSE_PROFILE_H */
