/* odometry.cpp: see odometry.h. */
#include "odometry.h"
#include "config.h"
#include <math.h>
#include <string.h>

#define TWO_PI_F 6.2831853f
#define PI_F 3.14159265f

float wrap_angle_rad(float angle_rad) {
  while (angle_rad > PI_F) angle_rad -= TWO_PI_F;
  while (angle_rad < -PI_F) angle_rad += TWO_PI_F;
  return angle_rad;
}

void Odometry::init() {
  memset(this, 0, sizeof *this); /* Python's constructor: every field 0, 0.0 or False (zero bits) */
}

void Odometry::reset(float x, float y, float theta) {
  x_mm = x;
  y_mm = y;
  theta_rad = theta;
}

/* OUT_OF_LINE_THIS (config.h): four int32 fields through this (-18 B) */
OUT_OF_LINE_THIS void Odometry::update_counts(int32_t left, int32_t right) {
  if (!primed) {
    encoder_left = left;
    encoder_right = right;
    primed = true;
  }
  // modular differences: a counter that wraps (or a wild HIL value) must not overflow int32_t
  delta_left_counts = (int32_t)((uint32_t)left - (uint32_t)encoder_left);
  delta_right_counts = (int32_t)((uint32_t)right - (uint32_t)encoder_right);
  encoder_left = left;
  encoder_right = right;
}

void Odometry::update_pose(uint16_t dt_ms, float mm_per_count, float wheel_base_mm) {
  float left_mm = (float)delta_left_counts * mm_per_count;
  float right_mm = (float)delta_right_counts * mm_per_count;
  if (dt_ms > 0) {
    speed_left_mm_s = left_mm * 1000.0f / dt_ms;
    speed_right_mm_s = right_mm * 1000.0f / dt_ms;
  }
  if (delta_left_counts == 0 && delta_right_counts == 0) return;
  float dtheta = (right_mm - left_mm) / wheel_base_mm;
  float mid_theta = theta_rad + 0.5f * dtheta;
  float distance_mm = 0.5f * (left_mm + right_mm);
  x_mm += distance_mm * cosf(mid_theta);
  y_mm += distance_mm * sinf(mid_theta);
  theta_rad = wrap_angle_rad(theta_rad + dtheta);
}

void Odometry::update(int32_t left, int32_t right, uint16_t dt_ms, float mm_per_count, float wheel_base_mm) {
  update_counts(left, right);
  update_pose(dt_ms, mm_per_count, wheel_base_mm);
}
