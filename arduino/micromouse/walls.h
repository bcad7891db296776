/* walls.h: IR readings -> distances -> walls (the C++ side of emulator/controller/walls.py,
 * docs/CONTROLLER.md). The conversion is the shared model of docs/PHYSICS.md,
 * distance_mm = a * raw^(-b) + c with the per-sensor parameters ir<N>_cal_a/b/c (raw <= 0: no
 * reflection, 1000 mm; the result clamped to 0..1000). A side wall is nearer than
 * wall_side_threshold_mm; a front wall when the mean of the two front distances is nearer than
 * wall_front_threshold_mm. `flags()` is this tick's verdict, `sensed_walls()` the verdict on the
 * mean distances of the last WALL_AVERAGE_TICKS readings.
 *
 * Differences from Python, for the 8,000-cycle tick (docs/FIRMWARE.md): the ring keeps the raw
 * readings (24 B instead of 48 B of distances) and a distance is computed when it is read, with
 * the parameters in force then (Python converts each reading when it arrives: the two differ
 * only for a calibration changed within the last three ticks); raw^(-b) comes from a table-driven
 * power function (ir_power: two 66-entry tables, quadratic interpolation; within 3e-5 of Python
 * with the test's absolute allowance, about 1,100 cycles) instead of powf (about 4,900 cycles on
 * the AVR). Most ticks read no distance at all; ALIGN_FRONT reads two. */
#ifndef MICROMOUSE_WALLS_H
#define MICROMOUSE_WALLS_H

#include <stdint.h>
#include "tick_io.h"

#define IR_NO_REFLECTION_MM 1000.0f
#define WALL_FLAG_LEFT 1  /* TELEMETRY flags bit0 */
#define WALL_FLAG_FRONT 2 /* bit1 */
#define WALL_FLAG_RIGHT 4 /* bit2 */
#define WALL_AVERAGE_TICKS 3

/* raw^(-b) for raw >= 1 (tables in ir_tables.h). */
float ir_power(uint16_t raw, float b);
float ir_distance_mm(uint16_t raw, float a, float b, float c);
uint8_t wall_flags_from_distances(float left_mm, float front_left_mm, float front_right_mm,
                                  float right_mm, float side_threshold_mm, float front_threshold_mm);

struct WallSensor {
  uint16_t history_raw[WALL_AVERAGE_TICKS][4]; /* the ring, slot = tick */
  uint8_t history_next, history_count;
  uint8_t last_slot; /* this tick's slot */

  void reset();
  /* Record this tick's readings (the conversion happens when a distance is read). */
  void update(const uint16_t *ir_raw);
  float distance_mm(uint8_t sensor) const;      /* this tick */
  float mean_distance_mm(uint8_t sensor) const; /* mean of the ring's distances */
  uint8_t flags() const { return verdict(false); }       /* this tick's readings */
  uint8_t sensed_walls() const { return verdict(true); } /* the averaged readings (SENSE_UPDATE) */
  bool front_wall_seen() const { return sensed_walls() & WALL_FLAG_FRONT; }
  float side_threshold_mm() const;
  float front_threshold_mm() const;

 private:
  /* flags() (this tick's distances) or sensed_walls() (the ring's means): one copy of the
   * conversions and comparisons for both. */
  uint8_t verdict(bool averaged) const;
};

#endif /* MICROMOUSE_WALLS_H */
