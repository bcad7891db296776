/* known_map.h: the maze as the robot knows it, one byte per cell (mirror of
 * emulator/planners/known_map.py, docs/PLANNERS.md): walls in the low nibble (N=1 E=2 S=4 W=8),
 * "known" bits in the high nibble (16 << side). Every side is written into both cells that share
 * it; the outer border is known and closed and can never be opened, so the flood needs no bounds
 * checks. */
#ifndef MICROMOUSE_KNOWN_MAP_H
#define MICROMOUSE_KNOWN_MAP_H

#include <stdint.h>
#include "config.h"

#define DIR_N 0
#define DIR_E 1
#define DIR_S 2
#define DIR_W 3
#define DIRECTION_NONE 4 /* "no move": the planner has finished its phase or cannot go on */
#define ALL_KNOWN 0xF0

static inline uint8_t wall_bit(uint8_t d) { return (uint8_t)(1u << d); }
static inline uint8_t known_bit(uint8_t d) { return (uint8_t)(16u << d); }
static inline uint8_t turn_right(uint8_t d) { return (uint8_t)((d + 1) & 3); }
static inline uint8_t turn_left(uint8_t d) { return (uint8_t)((d + 3) & 3); }
static inline uint8_t opposite(uint8_t d) { return (uint8_t)((d + 2) & 3); }
static inline int8_t dir_dx(uint8_t d) { return d == DIR_E ? 1 : (d == DIR_W ? -1 : 0); }
static inline int8_t dir_dy(uint8_t d) { return d == DIR_N ? 1 : (d == DIR_S ? -1 : 0); }

/* The absolute sides a robot facing `heading` sees in one cell: left, front and right. */
static inline uint8_t sensed_sides_mask(uint8_t heading) {
  return (uint8_t)(wall_bit(turn_left(heading)) | wall_bit(heading) | wall_bit(turn_right(heading)));
}

/* A rectangle of goal cells (the schema's goal area, or one target cell). The Python planners
 * take a list of cell indices; the goal area is always such a rectangle. */
struct GoalArea {
  uint8_t x, y, width, height;
  bool contains(uint8_t cx, uint8_t cy) const {
    return cx >= x && cx < x + width && cy >= y && cy < y + height;
  }
};

/* Record result bits of KnownMap::record_walls (Python returns the pair (changed, new_wall)). */
#define RECORD_CHANGED 1
#define RECORD_NEW_WALL 2

class KnownMap {
 public:
  uint8_t width;
  uint8_t height;
  uint8_t cells[MAZE_MAX_CELLS];

  void init(uint8_t width_cells, uint8_t height_cells);
  /* Forget everything except the outer border (known, closed). */
  void reset();
  bool in_bounds(int16_t x, int16_t y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  uint8_t index(uint8_t x, uint8_t y) const { return (uint8_t)(y * width + x); }
  /* True when side d is known closed (unknown sides read as open). */
  bool has_wall(uint8_t x, uint8_t y, uint8_t d) const { return cells[index(x, y)] & wall_bit(d); }
  bool is_known(uint8_t x, uint8_t y, uint8_t d) const { return cells[index(x, y)] & known_bit(d); }
  /* True when all four sides of the cell have been seen. */
  bool is_cell_known(uint8_t x, uint8_t y) const { return (cells[index(x, y)] & ALL_KNOWN) == ALL_KNOWN; }
  /* Record side d of (x, y) and its twin in the neighbour; true if anything changed. A border
   * side stays closed whatever is reported. */
  bool set_wall(uint8_t x, uint8_t y, uint8_t d, bool present);
  /* Record what the robot saw in (x, y): RECORD_CHANGED | RECORD_NEW_WALL bits. */
  uint8_t record_walls(uint8_t x, uint8_t y, uint8_t seen_mask, uint8_t walls_mask);
  uint16_t known_cell_count() const;

 private:
  bool write_side(uint8_t cell_index, uint8_t d, bool present);
};

#endif /* MICROMOUSE_KNOWN_MAP_H */
