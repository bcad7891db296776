/* walls.cpp: see walls.h. ir_distance_q4: raw = 2^e * m (m in [1, 2)); log2(m) from
 * IR_LOG2_DEV_Q18; y = b * log2(raw) in Q16 = n + f; 2^-y = 2^-(n + 1) * 2^(1 - f) with
 * 2^(1 - f) from IR_EXP2_DEV_Q18; a * 2^-y as two 16 x 16 -> 32-bit products. */
#include "walls.h"
#include "ir_tables.h"
#include "fixed_point.h"
#include "params.h"

#ifndef pgm_read_word
#define pgm_read_word(address) (*(const uint16_t *)(address))
#endif

/* 65536 * f(u / 65536) for u in [0, 65536), f(x) = x + the table's departure (ir_tables.h),
 * rounded: Newton's forward quadratic through the nodes i, i + 1, i + 2 of u's interval i,
 * g = g0 + s * d1 - s * (1 - s) / 2 * d2 with s the position in the interval, in units of 2^-34
 * (Q18 * Q16; g0 * 2^16 is a multiplication because a left shift of a negative value is undefined): |g0| <= 22,563 and |d1| <= 1,768 (gen_ir_tables.py) keep it inside an int32. The
 * scales make every shift but two a whole number of bytes (free on the AVR; a shift loop costs
 * some 6 cycles per bit of a 32-bit value), and no product is wider than 16 x 16 -> 32 bits. */
uint32_t table_q16(const int16_t *table, uint16_t u) {
  uint8_t i = (uint8_t)(u >> 10);      /* the interval, of IR_TABLE_INTERVALS */
  uint16_t s_q16 = (uint16_t)(u << 6); /* the position in it, Q16 */
  int16_t g0 = (int16_t)pgm_read_word(&table[i]);
  int16_t g1 = (int16_t)pgm_read_word(&table[i + 1]);
  int16_t g2 = (int16_t)pgm_read_word(&table[i + 2]);
  int16_t d1 = (int16_t)(g1 - g0);
  int16_t d2 = (int16_t)((int32_t)g2 - 2 * (int32_t)g1 + g0); /* a second difference: small, but 2 * g1 is not */
  /* s (1 - s), Q16, from s to 8 bits (one 8 x 8 multiply; the product's term is at most 90 / 8
   * of Q18, so the truncation costs below 0.05 of the result's last bit) */
  uint8_t s_q8 = (uint8_t)(s_q16 >> 8);
  uint16_t spread_q16 = (uint16_t)((uint16_t)s_q8 * (uint8_t)~s_q8);
  int32_t departure_q34 = (int32_t)g0 * 65536L + (int32_t)d1 * s_q16 - (((int32_t)d2 * spread_q16) >> 1);
  int16_t departure_q16 = (int16_t)((int16_t)((departure_q34 + (1L << 17)) >> 16) >> 2); /* rounded */
  return (uint32_t)((int32_t)u + departure_q16);
}

int16_t ir_distance_q4(uint16_t raw, int32_t a_q4, int32_t b_q12, int32_t c_q4) {
  if (raw == 0) return IR_NO_REFLECTION_Q4;
  uint8_t e = 15;
  uint16_t m = raw;
  if (!(m & 0xFF00u)) { /* normalise: m = raw * 2^(15 - e) in [2^15, 2^16), a whole byte first */
    m = (uint16_t)(m << 8);
    e = 7;
  }
  while (!(m & 0x8000u)) {
    m = (uint16_t)(m << 1);
    e--;
  }
  uint32_t log2_q16 = ((uint32_t)e << 16) + table_q16(IR_LOG2_DEV_Q18, (uint16_t)(m << 1));
  /* Q12 * Q12 = Q24 (b <= 5: below 2^31), to Q16 rounded */
  uint32_t y_q16 = ((uint32_t)b_q12 * (log2_q16 >> 4) + (1UL << 7)) >> 8;
  uint16_t n = (uint16_t)(y_q16 >> 16);
  uint16_t f = (uint16_t)y_q16;
  /* 2^(1 - f) in Q15 (f = 0: 2^-n = 2 * 2^-(n + 1)) */
  uint32_t mantissa_q15 = f == 0 ? 65536UL : (65536UL + table_q16(IR_EXP2_DEV_Q18, (uint16_t)(0u - f))) >> 1;
  int32_t power_term_q4 = 0;
  if (n < 32) {
    /* floor(a * mantissa / 2^(16 + n)) with a < 2^28: a's two halves times the mantissa (<= 2^16) */
    uint32_t a = (uint32_t)a_q4;
    uint32_t high = (a >> 16) * mantissa_q15;
    uint32_t low = (a & 0xFFFFUL) * mantissa_q15;
    power_term_q4 = (int32_t)((high + (low >> 16)) >> n);
  }
  int32_t distance_q4 = power_term_q4 + c_q4;
  return (int16_t)clamp_i32(distance_q4, 0, IR_NO_REFLECTION_Q4);
}

uint8_t wall_flags_from_distances(int16_t left_q4, int16_t front_left_q4, int16_t front_right_q4,
                                  int16_t right_q4, int16_t side_threshold_q4, int16_t front_threshold_q4) {
  uint8_t flags = 0;
  if (left_q4 < side_threshold_q4) flags |= WALL_FLAG_LEFT;
  if ((int16_t)((front_left_q4 + front_right_q4) >> 1) < front_threshold_q4) flags |= WALL_FLAG_FRONT;
  if (right_q4 < side_threshold_q4) flags |= WALL_FLAG_RIGHT;
  return flags;
}

void WallSensor::reset() {
  for (uint8_t k = 0; k < WALL_AVERAGE_TICKS; k++)
    for (uint8_t i = 0; i < 4; i++) history_raw[k][i] = 0;
  history_next = history_count = last_slot = 0;
}

void WallSensor::update(const uint16_t *ir_raw) {
  last_slot = history_next;
  if (history_count < WALL_AVERAGE_TICKS) history_count++;
  for (uint8_t i = 0; i < 4; i++) history_raw[last_slot][i] = ir_raw[i];
  history_next = (uint8_t)(last_slot + 1 == WALL_AVERAGE_TICKS ? 0 : last_slot + 1);
}

static int16_t convert(uint16_t raw, uint8_t sensor) {
  uint8_t base = (uint8_t)(PARAM_IR0_CAL_A + 3 * sensor);
  return ir_distance_q4(raw, param_value(base), param_value((uint8_t)(base + 1)), param_value((uint8_t)(base + 2)));
}

int16_t WallSensor::distance_q4(uint8_t sensor) const {
  if (history_count == 0) return 0; /* Python: zeros before the first update */
  return convert(history_raw[last_slot][sensor], sensor);
}

int16_t WallSensor::mean_distance_q4(uint8_t sensor) const {
  if (history_count == 0) return 0;
  uint16_t total = 0; /* 3 x 16,000 at most */
  for (uint8_t k = 0; k < history_count; k++) total = (uint16_t)(total + (uint16_t)convert(history_raw[k][sensor], sensor));
  return (int16_t)(total / history_count);
}

int16_t WallSensor::side_threshold_q4() const { return (int16_t)param_value(PARAM_WALL_SIDE_THRESHOLD_MM); }
int16_t WallSensor::front_threshold_q4() const { return (int16_t)param_value(PARAM_WALL_FRONT_THRESHOLD_MM); }

uint8_t WallSensor::verdict(bool averaged) const {
  if (history_count == 0) return 0; /* Python: distances and thresholds 0 before the first update */
  int16_t distances_q4[4];
  for (uint8_t i = 0; i < 4; i++) distances_q4[i] = averaged ? mean_distance_q4(i) : distance_q4(i);
  return wall_flags_from_distances(distances_q4[0], distances_q4[1], distances_q4[2], distances_q4[3],
                                   side_threshold_q4(), front_threshold_q4());
}
