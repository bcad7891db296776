/* pd.h: the PD controller of the paper's section F (mirror of emulator/controller/pd.py):
 * correction = kp * error + kd * (error - previous), the derivative per control tick, the gains
 * passed on every update so they can be tuned live. */
#ifndef MICROMOUSE_PD_H
#define MICROMOUSE_PD_H

/* Python's previous_error is not kept: nothing reads it (4 B of SRAM). */
struct PdController {
  float error;          /* the last input (TELEMETRY.pd_error) */
  bool primed;          /* the first update after reset() has no derivative term */

  void reset();
  float update(float new_error, float kp, float kd);
};

#endif /* MICROMOUSE_PD_H */
