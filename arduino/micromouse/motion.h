/* motion.h: non-blocking motion (the paper's section M; docs/CONTROLLER.md): a motion is
 * *_init once, then update() every control tick until is_done(). Stages RUN (the profile and the
 * PD drive), BRAKE (SHORT_BRAKE until the wheels stood still for 2 ticks or 25 ticks passed),
 * DONE. Forward, turn in place and ALIGN_FRONT. */
#ifndef MICROMOUSE_MOTION_H
#define MICROMOUSE_MOTION_H

#include <stdint.h>
#include "config.h"
#include "geometry.h"
#include "odometry.h"
#include "pd.h"
#include "profile.h"
#include "tick_io.h"
#include "walls.h"

#define MOTION_NONE 0
#define MOTION_FORWARD 1
#define MOTION_TURN 2
#define MOTION_ALIGN 3
#define MOTION_BRAKE 4

#define STAGE_RUN 0
#define STAGE_BRAKE 1
#define STAGE_DONE 2

struct Motion {
  uint8_t kind;  /* MOTION_* */
  uint8_t stage; /* STAGE_* */
  int8_t turn_sign;       /* +1 clockwise (right), -1 counter-clockwise (left) */
  uint8_t still_ticks, brake_ticks, align_good_ticks;
  uint16_t align_ticks;
  int32_t start_left, start_right; /* encoder counts when the motion started */
  float travelled_counts;
  RobotGeometry geometry;
  TrapezoidProfile profile;
  PdController pd;
  int16_t last_pwm_left, last_pwm_right;

  void reset();
  void forward_init(uint8_t cells, uint8_t max_pwm, const SensorFrame &now);
  /* quarter_turns: +1 right, -1 left, +2 about (clockwise). */
  void turn_init(int8_t quarter_turns, const SensorFrame &now);
  void align_init(const SensorFrame &now);
  void brake_init();
  /* One tick: the actuator outputs for these sensor readings. */
  void update(const SensorFrame &sensors, const Odometry &odometry, const WallSensor &walls,
              uint16_t period_ms, ActuatorFrame &out);
  bool is_done() const { return stage == STAGE_DONE; }
  bool is_active() const { return kind != MOTION_NONE && stage != STAGE_DONE; }
};

#endif /* MICROMOUSE_MOTION_H */
