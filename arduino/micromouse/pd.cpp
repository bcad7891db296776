/* pd.cpp: see pd.h. */
#include "pd.h"
#include "config.h"
#include "fixed_point.h"

/* kp (Q10) * error (Q4) is Q14; the correction is Q10 PWM */
#define PD_CORRECTION_SHIFT (GAIN_FRAC_BITS + COUNTS_FRAC_BITS - PWM_FRAC_BITS)

void PdController::reset() {
  error_q4 = 0;
  primed = false;
}

/* out of line: forward and turn both call it; its fields through this (OUT_OF_LINE_THIS) */
OUT_OF_LINE_THIS int32_t PdController::update(int32_t new_error_q4, int32_t kp_q10, int32_t kd_q10) {
  new_error_q4 = clamp_i32(new_error_q4, -PD_ERROR_LIMIT_Q4, PD_ERROR_LIMIT_Q4);
  int32_t derivative_q4 = primed ? new_error_q4 - error_q4 : 0;
  error_q4 = (int16_t)new_error_q4;
  primed = true;
  return (kp_q10 * new_error_q4 + kd_q10 * derivative_q4) >> PD_CORRECTION_SHIFT;
}
