/* motion.h: non-blocking motion (the paper's section M; mirror of emulator/controller/motion.py,
 * same names): a motion is *_init once, then update() every control tick until is_done().
 * Stages RUN (the profile and the PD drive), BRAKE (SHORT_BRAKE until the wheels stood still for
 * BRAKE_STILL_TICKS or BRAKE_MAX_TICKS passed), DONE. Forward, turn in place, ALIGN_FRONT, brake.
 * The references carry each motion's residual error into the next (docs/CONTROLLER.md):
 * heading_reference_counts (the encoder difference the robot should have) and
 * distance_reference_counts (the mean count where the current straight should end). */
#ifndef MICROMOUSE_MOTION_H
#define MICROMOUSE_MOTION_H

#include <stdint.h>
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

#define BRAKE_LEAD_TICKS 0.5f /* forward/turn form speed * 0.5 exactly as counts_halved(.., 2) */
#define BRAKE_STILL_TICKS 2
#define BRAKE_MAX_TICKS 25
#define STALL_MS 1000

#define ALIGN_MEASURE_TICKS 8
#define ALIGN_SQUARE_MIN_MM 5.0f
#define ALIGN_TOLERANCE_MM 1.5f
#define ALIGN_SETTLE_TICKS 3
#define ALIGN_TIMEOUT_MS 1500
#define ALIGN_MAX_PWM 50.0f
#define ALIGN_MIN_PWM 22.0f
#define ALIGN_FILTER 0.35f

/* int(round(value)) (round half to even, as Python), saturated to +-32767. */
int16_t round_to_i16(float value);
/* int(round(value)) clamped to +-PWM_LIMIT (round half to even, as Python). */
int16_t clamp_pwm(float value);

/* counts * 0.5^halvings (halvings 1 or 2) as f32, for sums and differences of encoder counts:
 * the same f32 as 0.5f * (float)counts (exact below 2^24 counts), with the halving done in the
 * exponent field instead of a soft-float multiplication. half_counts: Python's 0.5 * (a + b). */
float counts_halved(int32_t counts, uint8_t halvings);
static inline float half_counts(int32_t counts) { return counts_halved(counts, 1); }

struct Motion {
  uint8_t kind;  /* MOTION_* */
  uint8_t stage; /* STAGE_* */
  TrapezoidProfile profile;
  PdController pd;
  float heading_reference_counts;
  float distance_reference_counts;
  int32_t start_left, start_right;
  float target_counts;   /* forward: mean counts to travel; turn: arc counts per wheel */
  float progress_counts;
  int8_t turn_sign;      /* +1 clockwise (right), -1 counter-clockwise (left) */
  uint8_t brake_ticks, still_ticks, settled_ticks, align_measure_ticks;
  uint16_t stall_ms;
  uint32_t elapsed_ms;
  bool stalled;
  bool align_squaring;
  float align_distance_error_mm, align_rotation_error_mm, align_target_mm;
  int16_t pwm_left, pwm_right;
  uint8_t mode_left, mode_right;

  void init(); /* Python's constructor */
  void set_references(int32_t encoder_left, int32_t encoder_right);
  void forward_init(uint8_t cells, float max_pwm, int32_t encoder_left, int32_t encoder_right,
                    const RobotGeometry &geometry);
  /* quarter_turns: +1 right, -1 left, +2 about (clockwise). */
  void turn_init(int8_t quarter_turns, int32_t encoder_left, int32_t encoder_right,
                 const RobotGeometry &geometry);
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
  void init_profile(float max_pwm);
  void forward(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right,
               const WallSensor &walls);
  bool profile_done(int32_t travelled_sum, int32_t speed_sum);
  void turn(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right);
  void align(const WallSensor &walls);
  void watch_stall(int32_t delta_left, int32_t delta_right, uint16_t dt_ms);
  void enter_brake();
  void brake(int32_t encoder_left, int32_t encoder_right, int32_t delta_left, int32_t delta_right);
  void finish(int32_t encoder_left, int32_t encoder_right);
  void output_drive(float left, float right);
};

#endif /* MICROMOUSE_MOTION_H */
