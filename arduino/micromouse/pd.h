/* pd.h: the PD controller of the paper's section F in integers (mirror of
 * emulator/controller/pd.py): correction = kp * error + kd * (error - previous), the error in
 * Q4 counts held to +-PD_ERROR_LIMIT_Q4, the gains in Q10, the correction in Q10 PWM, the
 * derivative per control tick, the gains passed on every update so they can be tuned live. */
#ifndef MICROMOUSE_PD_H
#define MICROMOUSE_PD_H

#include <stdint.h>

/* 1,024 counts: kp * error + kd * derivative stays inside an int32 for every gain the
 * parameters allow (kp <= 50, kd <= 10, Q10). */
#define PD_ERROR_LIMIT_Q4 ((int32_t)(1L << 14) - 1)

struct PdController {
  int16_t error_q4; /* the last input (TELEMETRY.pd_error), |.| < 2^14 */
  bool primed;      /* the first update after reset() has no derivative term */

  void reset();
  int32_t update(int32_t new_error_q4, int32_t kp_q10, int32_t kd_q10);
};

#endif /* MICROMOUSE_PD_H */
