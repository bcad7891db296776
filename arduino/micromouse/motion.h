/* motion.h: non-blocking motion (the paper's section M; mirror of emulator/controller/motion.py,
 * same names): a motion is *_init once, then update() every control tick until is_done().
 * Stages RUN (the profile and the PD drive), BRAKE (SHORT_BRAKE until the wheels stood still for
 * BRAKE_STILL_TICKS or BRAKE_MAX_TICKS passed), DONE. Forward, turn in place, ALIGN_FRONT, brake.
 * The references carry each motion's residual error into the next (docs/CONTROLLER.md):
 * heading_reference_q4 (the encoder difference the robot should have) and
 * distance_reference_q4 (the mean count where the current straight should end), Q4 counts.
 * PWM is Q10 until the output (clamp_pwm), ALIGN_FRONT's distances Q4 mm. */
#ifndef MICROMOUSE_MOTION_H
#define MICROMOUSE_MOTION_H

#include <stdint.h>
#include "fixed_point.h"
#include "geometry.h"
#include "pd.h"
#include "profile.h"
#include "walls.h"

#define MOTOR_DRIVE 0
#define MOTOR_SHORT_BRAKE 1
#define MOTOR_STOP 2
#define PWM_LIMIT 255

#define MOTION_NONE 0
#define MOTION_FORWARD 1
#define MOTION_TURN 2
#define MOTION_ALIGN 3
#define MOTION_BRAKE 4

#define STAGE_RUN 0
#define STAGE_BRAKE 1
#define STAGE_DONE 2

#define BRAKE_LEAD_SHIFT 1 /* brake half a tick of travel before the target: speed >> 1 */
#define BRAKE_STILL_TICKS 2
#define BRAKE_MAX_TICKS 25
#define STALL_MS 1000

#define ALIGN_MEASURE_TICKS 8
#define ALIGN_MEASURE_SHIFT 3 /* log2(ALIGN_MEASURE_TICKS) */
#define ALIGN_SQUARE_MIN_Q4 (5 << 4)
#define ALIGN_TOLERANCE_Q4 24 /* 1.5 mm */
#define ALIGN_SETTLE_TICKS 3
#define ALIGN_TIMEOUT_MS 1500
#define ALIGN_MAX_PWM_Q10 (50L << PWM_FRAC_BITS)
#define ALIGN_MIN_PWM_Q10 (22L << PWM_FRAC_BITS)
#define ALIGN_FILTER_Q10 358 /* 0.35 */
/* gain (Q10) * distance (Q4) is Q14; a PWM is Q10 */
#define GAIN_DISTANCE_SHIFT (GAIN_FRAC_BITS + DISTANCE_FRAC_BITS - PWM_FRAC_BITS)
/* The profile's speed input is held to this (2,048 counts per tick). */
#define SPEED_LIMIT_Q4 ((int32_t)(1L << 15) - 1)

/* A Q10 PWM as the motor's whole PWM: rounded (halves to even), clamped to +-PWM_LIMIT. */
int16_t clamp_pwm(int32_t value_q10);
/* A sum of encoder counts times 2^shift (the Q4 of counts, or of half their sum), wrapping. */
static inline int32_t counts_q4(int32_t counts_sum, uint8_t shift) { return wrap_shl(counts_sum, shift); }

struct Motion {
  uint8_t kind;  /* MOTION_* */
  uint8_t stage; /* STAGE_* */
  TrapezoidProfile profile;
  PdController pd;
  int32_t heading_reference_q4;
  int32_t distance_reference_q4;
  int32_t start_left, start_right;
  int32_t target_q4;     /* forward: mean counts to travel; turn: arc counts per wheel */
  int32_t progress_q4;
  union { /* one byte: each is read only by its own kind of motion, after its *_init set it */
    int8_t turn_sign;    /* +1 clockwise (right), -1 counter-clockwise (left) */
    int8_t drive_sign;   /* forward: +1 ahead, -1 backwards (recentre_init only) */
  };
  union { /* one byte (pays for Controller::recentre): ALIGN_FRONT counts its settled ticks in
           * its RUN stage, the BRAKE stage its ticks, and enter_brake zeroes it between them */
    uint8_t brake_ticks;
    uint8_t settled_ticks;
  };
  uint8_t still_ticks, align_measure_ticks;
  uint16_t stall_ms;
  uint32_t elapsed_ms;
  bool stalled;
  bool align_squaring;
  int32_t align_distance_error_q4, align_rotation_error_q4; /* sums while measuring, then means */
  int16_t align_target_q4;
  int16_t pwm_left, pwm_right;
  uint8_t mode_left, mode_right;

  void init(); /* Python's constructor */
  void set_references(int32_t encoder_left, int32_t encoder_right);
  void forward_init(uint8_t cells, uint8_t max_pwm, int32_t encoder_left, int32_t encoder_right,
                    const RobotGeometry &geometry);
  /* quarter_turns: +1 right, -1 left, +2 about (clockwise). */
  void turn_init(int8_t quarter_turns, int32_t encoder_left, int32_t encoder_right,
                 const RobotGeometry &geometry);
  /* after a stop mid-move (Controller::note_interrupted_move): drive straight, ahead or
   * backwards, to the distance reference; turn in place to the heading reference */
  void recentre_init(int32_t encoder_left, int32_t encoder_right);
  void square_to_reference_init(int32_t encoder_left, int32_t encoder_right);
  void align_init(int32_t encoder_left, int32_t encoder_right);
  void brake_init(int32_t encoder_left, int32_t encoder_right);
  bool is_done() const { return stage == STAGE_DONE; }
  bool is_active() const { return kind != MOTION_NONE && stage != STAGE_DONE; }
  void update(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right,
              uint16_t dt_ms, const WallSensor &walls);
  void output_brake();

 private:
  void begin(uint8_t new_kind, int32_t encoder_left, int32_t encoder_right);
  /* profile.init over target_counts with the profile parameters (forward_init, turn_init) */
  void init_profile(uint8_t max_pwm);
  void forward(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right,
               const WallSensor &walls);
  bool profile_done(int32_t travelled_sum, int32_t speed_sum);
  void turn(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right);
  void align(const WallSensor &walls);
  void watch_stall(int32_t delta_left, int32_t delta_right, uint16_t dt_ms);
  void enter_brake();
  void brake(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right);
  void finish(int32_t encoder_left, int32_t encoder_right);
  void output_drive(int32_t left_q10, int32_t right_q10);
};

#endif /* MICROMOUSE_MOTION_H */
