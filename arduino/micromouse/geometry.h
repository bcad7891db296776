/* geometry.h: wheel and encoder geometry from the board parameters, in integers (mirror of
 * emulator/controller/geometry.py): mm per count (Q16), counts per cell and per quarter turn
 * (Q4), the heading change per count of wheel difference (2^-32 turns). Loaded when a motion
 * starts, so parameters may change between motions; computed again only when a parameter
 * changed since (params_generation: the result is the same, the divisions are saved). */
#ifndef MICROMOUSE_GEOMETRY_H
#define MICROMOUSE_GEOMETRY_H

#include <stdint.h>

#define CELL_MM 180 /* classic maze cell pitch (docs/CONVENTIONS.md) */
#define PI_Q13 25736UL /* round(pi * 2^13) */

struct RobotGeometry {
  int32_t mm_per_count_q16;
  int32_t cell_counts_q4;         /* encoder counts per cell */
  int32_t quarter_turn_counts_q4; /* counts each wheel travels in a 90-degree turn in place */
  uint32_t turn_per_count_q32;    /* heading change per count of (right - left) */
  uint16_t loaded_generation; /* params_generation() of the values above */

  void load();
};

/* floor(mm_per_count_q16 * 2^26 / two_pi_wheel_base_q10), at most 2^32 - 1 (long division). */
uint32_t turn_fraction_q32(uint32_t mm_per_count_q16, uint32_t two_pi_wheel_base_q10);

#endif /* MICROMOUSE_GEOMETRY_H */
