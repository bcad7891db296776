/* walls.h: IR readings -> distances -> walls (the C++ side of emulator/controller/walls.py,
 * docs/CONTROLLER.md). The distance model of docs/PHYSICS.md (emulator/physics/ir_model.py
 * raw_to_distance_mm): distance_mm = a * raw^(-b) + c with the per-sensor calibration parameters
 * ir<N>_cal_a/b/c; raw 0 (no reflection) and anything beyond reads IR_FAR_MM, below 0 reads 0. A side wall is nearer than
 * wall_side_threshold_mm; a front wall when the mean of the two front distances is nearer than
 * wall_front_threshold_mm. */
#ifndef MICROMOUSE_WALLS_H
#define MICROMOUSE_WALLS_H

#include <stdint.h>

#define IR_FAR_MM 1000.0f /* no reflection (Python NO_REFLECTION_DISTANCE_MM) */
#define WALL_LEFT 1      /* TELEMETRY flags bit0 */
#define WALL_FRONT 2     /* bit1 */
#define WALL_RIGHT 4     /* bit2 */
#define WALL_AVERAGE_TICKS 3

/* raw^(-b) for raw >= 1, table-driven (ir_tables.h), relative error below 2e-5. */
float ir_power(uint16_t raw, float b);
float ir_distance_mm(uint16_t raw, float a, float b, float c);

struct WallSensor {
  float distance_mm[4];      /* this tick */
  float mean_distance_mm[4]; /* of the mean reading of the last WALL_AVERAGE_TICKS ticks */
  uint16_t history_raw[WALL_AVERAGE_TICKS][4]; /* readings, not distances: half the SRAM */
  uint8_t history_count, history_next;
  uint8_t wall_flags; /* as sensed this tick */

  void reset();
  /* Convert this tick's readings; returns the wall flags of this tick. */
  uint8_t update(const uint16_t *ir_raw);
  /* Wall flags of the averaged distances (what SENSE_UPDATE records). */
  uint8_t sensed_walls() const;
};

uint8_t wall_flags_of(const float *distance_mm);

#endif /* MICROMOUSE_WALLS_H */
