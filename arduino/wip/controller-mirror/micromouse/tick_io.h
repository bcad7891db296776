/* tick_io.h: the robot's inputs and outputs per control tick (docs/CONVENTIONS.md, the HIL
 * boundary): the same structs whether the sensors are real (NORMAL mode) or come from
 * HIL_SENSOR frames, and whether the actuators drive the TB6612FNG or go out in HIL_ACTUATOR. */
#ifndef MICROMOUSE_TICK_IO_H
#define MICROMOUSE_TICK_IO_H

#include <stdint.h>

#define IR_LEFT 0
#define IR_FRONT_LEFT 1
#define IR_FRONT_RIGHT 2
#define IR_RIGHT 3

struct SensorFrame {
  uint32_t time_ms;
  uint16_t ir_raw[4]; /* emitter-on minus emitter-off ADC counts, 0..1023, larger = nearer */
  int32_t encoder_left, encoder_right; /* cumulative counts, forward positive */
  uint16_t battery_mv;
};

struct ActuatorFrame {
  int16_t pwm_left, pwm_right; /* -255..255, the sign is the direction */
  uint8_t mode_left, mode_right; /* MotorMode: DRIVE, SHORT_BRAKE, STOP */
};

#endif /* MICROMOUSE_TICK_IO_H */
