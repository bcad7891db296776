/* geometry.cpp: see geometry.h. */
#include "geometry.h"
#include "params.h"

uint32_t turn_fraction_q32(uint32_t mm_per_count_q16, uint32_t two_pi_wheel_base_q10) {
  /* 26 bits of quotient in three steps (6, 10, 10) so no dividend passes 32 bits: the divisor is
   * below 2^20 (wheel_base <= 160 mm), so a remainder times 2^10 stays below 2^30 */
  uint32_t d = two_pi_wheel_base_q10;
  uint32_t n = mm_per_count_q16 << 6; /* mm_per_count_q16 < 2^25 */
  uint32_t quotient = n / d, rest = n % d;
  for (uint8_t step = 0; step < 2; step++) {
    if (quotient >= (1UL << 22)) return 0xFFFFFFFFUL; /* a turn or more per count */
    rest <<= 10;
    quotient = (quotient << 10) + rest / d;
    rest %= d;
  }
  return quotient;
}

void RobotGeometry::load() {
  uint16_t now = params_generation();
  if (mm_per_count_q16 != 0 && loaded_generation == now) return; /* 0: never loaded */
  loaded_generation = now;
  int32_t diameter_q10 = param_value(PARAM_WHEEL_DIAMETER_MM);
  uint16_t counts_per_rev = param_whole(PARAM_ENCODER_COUNTS_PER_REV);
  int32_t base_q10 = param_value(PARAM_WHEEL_BASE_MM);
  uint32_t circumference_q10 = ((uint32_t)diameter_q10 * PI_Q13 + (1UL << 12)) >> 13;
  mm_per_count_q16 = (int32_t)((circumference_q10 << 6) / counts_per_rev);
  cell_counts_q4 = (int32_t)(((uint32_t)CELL_MM << 20) / (uint32_t)mm_per_count_q16);
  uint32_t quarter_arc_q10 = ((uint32_t)base_q10 * PI_Q13 + (1UL << 14)) >> 15; /* (pi / 2) * (base / 2) */
  quarter_turn_counts_q4 = (int32_t)((quarter_arc_q10 << 10) / (uint32_t)mm_per_count_q16);
  uint32_t two_pi_base_q10 = ((uint32_t)base_q10 * PI_Q13 + (1UL << 11)) >> 12;
  turn_per_count_q32 = turn_fraction_q32((uint32_t)mm_per_count_q16, two_pi_base_q10);
}
