/* floodfill.h: flood fill (the paper's section E; mirror of emulator/planners/floodfill.py):
 * BFS distances to a goal area over the known map. Distances are u8, 255 = unreachable (mazes up
 * to 16x16).
 *
 * The design (docs/PLANNERS.md, "The firmware's flood"): every goal cell is a source at 0 (only
 * the rectangle's edge cells are queued); each cell enters the queue once, when it is first
 * reached, so a queue of MAZE_MAX_CELLS one-byte slots (on the stack during the flood) never
 * overflows, for every goal area (no repair pass); the sides are read from the stored map
 * (known_map.h: one bit test per side in either mode, no bounds checks). On the AVR the BFS
 * loop is assembly: a full 16x16 flood of the unknown maze costs about 17,000 cycles
 * (docs/FIRMWARE.md).
 *
 * The distances are indexed by map coordinate, y * 16 + x (known_map.h), not Python's
 * y * width + x: the flood then walks one index for the map and the distances alike
 * (dist_at(); readers of Python's layout convert, as ContestStrategy::flood_distance does). */
#ifndef MICROMOUSE_FLOODFILL_H
#define MICROMOUSE_FLOODFILL_H

#include <stdint.h>
#include "known_map.h"

#define UNREACHABLE_U8 255

/* Python's width, height and cell_count are not kept: the map passed to flood() has them. */
class FloodFill {
 public:
  uint16_t flood_count;     /* how many times flood() ran */
  /* The distances live in the owner's storage (MAZE_MAX_CELLS bytes): the navigator's three
   * floods (strategy, home, speed run) share one array, as only one is in use at a time
   * (docs/FIRMWARE.md). The BFS queue is a local array of flood() (on the stack). */
  uint8_t *dist;

  void init(uint8_t *storage);
  /* BFS from every cell of `goals` (a rectangle of at least one cell) through sides that are not
   * blocked: known walls, and with unknown_is_wall also unknown sides. Marked as measured
   * region 2 (measure.h). */
  void flood(const KnownMap &known_map, const GoalArea &goals, bool unknown_is_wall);
  uint8_t distance(uint8_t x, uint8_t y) const { return dist[map_coord(x, y)]; }
};

/* Called after every flood, outside its measured region, with the board clock (board_cycles())
 * at the flood's start, when set. The app sets it: it keeps the flood's cycles for DIAGNOSTICS,
 * and in NORMAL mode a control tick that fell due meanwhile runs there, so the planning on
 * entering a cell, which may flood several times, spreads over ticks instead of delaying them.
 * A hook the app registers rather than a call into the app: the planner never names the app. */
extern void (*flood_finished)(uint32_t start_cycles);

/* The distance of (x, y) in a flood's array (indexed by map coordinate). */
static inline uint8_t dist_at(const uint8_t *dist, uint8_t x, uint8_t y) { return dist[map_coord(x, y)]; }

/* A side blocks the flood when it is a known wall, or unknown while unknown counts as wall. */
static inline bool side_is_blocked(uint8_t cell_byte, uint8_t d, bool unknown_is_wall) {
  if (cell_byte & wall_bit(d)) return true;
  return unknown_is_wall && !(cell_byte & known_bit(d));
}

/* The open side of (x, y) leading to the strictly lowest distance, or DIRECTION_NONE. Ties go to
 * the first in the order forward, right, left, back (relative to heading). */
uint8_t choose_next_direction(const KnownMap &known_map, const uint8_t *dist, uint8_t x, uint8_t y,
                              uint8_t heading, bool unknown_is_wall);

/* The directions from (x, y) down `dist` (a flood with unknown sides closed) over known-open
 * sides until distance 0, written to out (at most capacity; out = 0: only counted); returns how
 * many, 0 when no known path exists (Python: speed_run_path). */
uint16_t speed_run_path(const KnownMap &known_map, const uint8_t *dist, uint8_t x, uint8_t y,
                        uint8_t heading, uint8_t *out, uint16_t capacity);

#endif /* MICROMOUSE_FLOODFILL_H */
