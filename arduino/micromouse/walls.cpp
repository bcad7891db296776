/* walls.cpp: see walls.h. */
#include "walls.h"
#include "params.h"

float ir_distance_mm(uint16_t raw, float a, float b, float c) {
  float excess = (float)raw - b;
  if (excess <= 0.0f) return IR_FAR_MM;
  float distance = a / excess + c;
  if (distance > IR_FAR_MM) return IR_FAR_MM;
  if (distance < 0.0f) return 0.0f;
  return distance;
}

uint8_t wall_flags_of(const float *distance_mm) {
  float side = param_value(PARAM_WALL_SIDE_THRESHOLD_MM);
  float front = param_value(PARAM_WALL_FRONT_THRESHOLD_MM);
  uint8_t flags = 0;
  if (distance_mm[0] < side) flags |= WALL_LEFT;
  if (0.5f * (distance_mm[1] + distance_mm[2]) < front) flags |= WALL_FRONT;
  if (distance_mm[3] < side) flags |= WALL_RIGHT;
  return flags;
}

void WallSensor::reset() {
  for (uint8_t i = 0; i < 4; i++) distance_mm[i] = mean_distance_mm[i] = IR_FAR_MM;
  history_count = history_next = 0;
  wall_flags = 0;
}

uint8_t WallSensor::update(const uint16_t *ir_raw) {
  for (uint8_t i = 0; i < 4; i++) history_raw[history_next][i] = ir_raw[i];
  history_next = (uint8_t)((history_next + 1) % WALL_AVERAGE_TICKS);
  if (history_count < WALL_AVERAGE_TICKS) history_count++;
  for (uint8_t i = 0; i < 4; i++) {
    uint8_t base = (uint8_t)(PARAM_IR0_CAL_A + 3 * i);
    float a = param_value(base), b = param_value(base + 1), c = param_value(base + 2);
    distance_mm[i] = ir_distance_mm(ir_raw[i], a, b, c);
    uint16_t sum = 0;
    for (uint8_t k = 0; k < history_count; k++) sum = (uint16_t)(sum + history_raw[k][i]);
    mean_distance_mm[i] = ir_distance_mm((uint16_t)((sum + history_count / 2) / history_count), a, b, c);
  }
  wall_flags = wall_flags_of(distance_mm);
  return wall_flags;
}

uint8_t WallSensor::sensed_walls() const { return wall_flags_of(mean_distance_mm); }
