/* odometry.h: dead reckoning from the wheel encoders (mirror of emulator/controller/odometry.py):
 * the pose in the world frame of docs/CONVENTIONS.md (mm, theta 0 = East, CCW positive) by the
 * midpoint rule, and the wheel speeds.
 *
 * The firmware splits Python's update() in two: update_counts() (the deltas the motion needs,
 * inside the control tick) and update_pose() (pose and speeds, the sine and cosine: about 4,000
 * cycles), which the caller runs right after the tick, before anything reads the pose.
 * update() runs both, as Python does. */
#ifndef MICROMOUSE_ODOMETRY_H
#define MICROMOUSE_ODOMETRY_H

#include <stdint.h>

float wrap_angle_rad(float angle_rad);

struct Odometry {
  float x_mm, y_mm, theta_rad;
  int32_t encoder_left, encoder_right;
  int32_t delta_left_counts, delta_right_counts; /* counts of the last update */
  float speed_left_mm_s, speed_right_mm_s;
  bool primed; /* the first update only records the encoders */

  void init();
  /* Put the estimate at a pose; the encoders are re-read at the next update. */
  void reset(float x, float y, float theta);
  void update(int32_t left, int32_t right, uint16_t dt_ms, float mm_per_count, float wheel_base_mm);
  void update_counts(int32_t left, int32_t right);
  void update_pose(uint16_t dt_ms, float mm_per_count, float wheel_base_mm);
};

#endif /* MICROMOUSE_ODOMETRY_H */
