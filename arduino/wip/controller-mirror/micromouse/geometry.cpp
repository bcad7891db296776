/* geometry.cpp: see geometry.h. */
#include "geometry.h"
#include <math.h>
#include "params.h"

void RobotGeometry::load() {
  float wheel_circumference_mm = (float)M_PI * param_value(PARAM_WHEEL_DIAMETER_MM);
  mm_per_count = wheel_circumference_mm / param_value(PARAM_ENCODER_COUNTS_PER_REV);
  wheel_base_mm = param_value(PARAM_WHEEL_BASE_MM);
  cell_counts = CELL_MM / mm_per_count;
  float quarter_arc_mm = ((float)M_PI / 2.0f) * (wheel_base_mm / 2.0f);
  quarter_turn_counts = quarter_arc_mm / mm_per_count;
}
