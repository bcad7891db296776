/* motors.h: the TB6612FNG dual motor driver (motor A = left, motor B = right; pins in config.h):
 * DRIVE forward (IN1 high, IN2 low) or reverse by the PWM sign, SHORT_BRAKE (both high), STOP
 * (coast, both low); STBY high enables the driver. */
#ifndef MICROMOUSE_MOTORS_H
#define MICROMOUSE_MOTORS_H

#include "tick_io.h"

void motors_init();
/* Drive both motors now (safe to call from anywhere; a few microseconds). */
void motors_apply(const ActuatorFrame &out);
void motors_brake();

#endif /* MICROMOUSE_MOTORS_H */
