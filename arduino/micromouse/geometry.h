/* geometry.h: wheel and encoder geometry from the board parameters (mirror of
 * emulator/controller/geometry.py): mm per count, counts per cell and per quarter turn. Loaded
 * when a motion starts, so parameters may change between motions. */
#ifndef MICROMOUSE_GEOMETRY_H
#define MICROMOUSE_GEOMETRY_H

#define CELL_MM 180.0f /* classic maze cell pitch (docs/CONVENTIONS.md) */

struct RobotGeometry {
  /* mm_per_count and wheel_base_mm first and adjacent: the controller copies the pair (the
   * odometry's geometry) as one run */
  float mm_per_count;
  float wheel_base_mm;
  float cell_counts;         /* encoder counts per cell */
  float quarter_turn_counts; /* counts each wheel travels in a 90-degree turn in place */

  /* From the parameters wheel_diameter_mm, encoder_counts_per_rev, wheel_base_mm. */
  void load();
};

#endif /* MICROMOUSE_GEOMETRY_H */
