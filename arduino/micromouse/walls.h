/* walls.h: IR readings -> distances -> walls, in integers (the C++ side of
 * emulator/controller/walls.py and ir_conversion.py, docs/CONTROLLER.md). The conversion is the
 * shared model of docs/PHYSICS.md, distance = a * raw^(-b) + c with the per-sensor parameters
 * ir<N>_cal_a/b/c (a, c in Q4 mm, b in Q12), the result in Q4 mm (raw 0: no reflection,
 * 1000 mm; clamped to 0..1000 mm); raw^(-b) from the log2/exp2 tables of ir_tables.h. A side
 * wall is nearer than wall_side_threshold_mm; a front wall when the mean of the two front
 * distances is nearer than wall_front_threshold_mm. `flags()` is this tick's verdict,
 * `sensed_walls()` the verdict on the mean distances of the last WALL_AVERAGE_TICKS readings.
 * The ring keeps the raw readings; a distance is converted when it is read, with the
 * parameters in force then (Python does the same). Most ticks read no distance at all;
 * ALIGN_FRONT reads two. */
#ifndef MICROMOUSE_WALLS_H
#define MICROMOUSE_WALLS_H

#include <stdint.h>
#include "tick_io.h"

#define IR_NO_REFLECTION_Q4 (1000 << 4)
#define WALL_FLAG_LEFT 1  /* TELEMETRY flags bit0 */
#define WALL_FLAG_FRONT 2 /* bit1 */
#define WALL_FLAG_RIGHT 4 /* bit2 */
#define WALL_AVERAGE_TICKS 3

/* 65536 * f(u / 65536) for u in [0, 65536), f(x) = x + the table's departure (ir_tables.h). */
uint32_t table_q16(const int16_t *table, uint16_t u);
/* a * raw^(-b) + c in Q4 mm, clamped to 0..1000 mm (a >= 0, c in Q4 mm, b in Q12). */
int16_t ir_distance_q4(uint16_t raw, int32_t a_q4, int32_t b_q12, int32_t c_q4);
uint8_t wall_flags_from_distances(int16_t left_q4, int16_t front_left_q4, int16_t front_right_q4,
                                  int16_t right_q4, int16_t side_threshold_q4, int16_t front_threshold_q4);

struct WallSensor {
  uint16_t history_raw[WALL_AVERAGE_TICKS][4]; /* the ring, slot = tick */
  uint8_t history_next, history_count;
  uint8_t last_slot; /* this tick's slot */

  void reset();
  /* Record this tick's readings (the conversion happens when a distance is read). */
  void update(const uint16_t *ir_raw);
  int16_t distance_q4(uint8_t sensor) const;      /* this tick */
  int16_t mean_distance_q4(uint8_t sensor) const; /* mean of the ring's distances */
  uint8_t flags() const { return verdict(false); }       /* this tick's readings */
  uint8_t sensed_walls() const { return verdict(true); } /* the averaged readings (SENSE_UPDATE) */
  bool front_wall_seen() const { return sensed_walls() & WALL_FLAG_FRONT; }
  int16_t side_threshold_q4() const;
  int16_t front_threshold_q4() const;

 private:
  /* flags() (this tick's distances) or sensed_walls() (the ring's means): one copy of the
   * conversions and comparisons for both. */
  uint8_t verdict(bool averaged) const;
};

#endif /* MICROMOUSE_WALLS_H */
