/* pd.cpp: see pd.h. */
#include "pd.h"
#include "config.h"

void PdController::reset() {
  error = 0.0f;
  primed = false;
}

/* out of line: forward and turn both call it (LTO would otherwise copy it into each); its fields
 * through this (OUT_OF_LINE_THIS, config.h) */
OUT_OF_LINE_THIS float PdController::update(float new_error, float kp, float kd) {
  float derivative = primed ? new_error - error : 0.0f;
  error = new_error;
  primed = true;
  return kp * new_error + kd * derivative;
}
