/* known_map.h: the maze as the robot knows it (mirror of emulator/planners/known_map.py,
 * docs/PLANNERS.md). Readers see Python's cell byte: walls in the low nibble (N=1 E=2 S=4 W=8),
 * "known" bits in the high nibble (16 << side); the outer border is known and closed and can
 * never be opened, so the flood needs no bounds checks.
 *
 * Difference from Python, for SRAM and for the flood (docs/FIRMWARE.md): Python writes every side
 * into both cells that share it (one byte per cell, 256 B); the firmware stores each side once,
 * 4 bits per cell (128 B): a cell keeps its north and east sides, its south side is the north
 * side of the cell below and its west side the east side of the cell to the left. Cells are
 * addressed by a map coordinate, y * 16 + x (MAZE_MAX_WIDTH), so finding a neighbour needs no
 * division. Byte c / 2 of the rows holds the even cell c & ~1 in bits 0, 1, 4, 5 and the odd cell
 * in bits 2, 3, 6, 7; per side two bits: "wall" (bit 0 N, 1 E) and "closed" (bit 4 N, 5 E), which
 * is set when the side is a wall or still unknown. So the low nibble is what blocks a flood that
 * takes unknown sides as open and the high nibble what blocks one that takes them as closed: the
 * flood reads a side with one bit test in either mode (Python's byte: known = !closed | wall).
 * A guard row of 8 bytes before row 0 and the sides of the cells outside a smaller maze are
 * walls, as is the border: the south side of row 0 and the west side of column 0 read as walls
 * from the guard row (the west side of (0, y) is the east side of (15, y - 1): a wall), so the
 * flood needs no bounds checks. cell_byte() rebuilds Python's byte with masks and one shift per
 * part (the cell below has the same parity: its north bits move to the south ones; the cell to
 * the left the other). */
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
/* E (1) and W (3) move in x by 2 - d, N (0) and S (2) in y by 1 - d: a bit test and a
 * subtraction (d in 0..3). */
/* Out of line, one copy (known_map.cpp): as static inlines LTO kept a copy per file. */
__attribute__((noinline)) int8_t dir_dx(uint8_t d);
__attribute__((noinline)) int8_t dir_dy(uint8_t d);

/* The absolute sides a robot facing `heading` sees in one cell: left, front and right. */
static inline uint8_t sensed_sides_mask(uint8_t heading) {
  return (uint8_t)(wall_bit(turn_left(heading)) | wall_bit(heading) | wall_bit(turn_right(heading)));
}

/* A rectangle of goal cells (the schema's goal area, or one target cell). The Python planners
 * take a list of cell indices; the goal area is always such a rectangle. */
struct GoalArea {
  uint8_t x, y, width, height;
  /* x <= cx < x + width as one unsigned comparison (cx - x wraps above width when cx < x; the
   * rectangle lies inside the 16x16 maze, so x + width <= 256) */
  bool contains(uint8_t cx, uint8_t cy) const {
    return (uint8_t)(cx - x) < width && (uint8_t)(cy - y) < height;
  }
};

/* Record result bits of KnownMap::record_walls (Python returns the pair (changed, new_wall)). */
#define RECORD_CHANGED 1
#define RECORD_NEW_WALL 2

/* A cell's stored sides, as the even cell of a byte holds them (the odd cell: << 2). */
#define SIDE_WALL_N 0x01
#define SIDE_WALL_E 0x02
#define SIDE_CLOSED_N 0x10 /* wall or unknown */
#define SIDE_CLOSED_E 0x20
#define SIDES_OF_EVEN 0x33
#define MAP_GUARD_BYTES 8 /* the guard row before row 0: one row of 16 cells */

/* Map coordinate of (x, y): its row stride is MAZE_MAX_WIDTH (16) whatever the maze's width. */
static inline uint8_t map_coord(uint8_t x, uint8_t y) {
  uint8_t row = (uint8_t)(y << 4); /* narrowed before the OR: avr-gcc then swaps a nibble, no 16-bit shift */
  return (uint8_t)(row | x);
}
#define MAP_COORD_NORTH 16 /* coordinate step to the neighbour on side N (S: minus) */
#define MAP_COORD_EAST 1   /* ... on side E (W: minus) */
/* The coordinate step to the neighbour on side d, modulo 256 (add it as uint8_t). */
static inline uint8_t coord_step(uint8_t d) {
  uint8_t step = (d & 1) ? MAP_COORD_EAST : MAP_COORD_NORTH;
  return (d & 2) ? (uint8_t)(0u - step) : step;
}

class KnownMap {
 public:
  uint8_t width;
  uint8_t height;
  /* The guard row (MAP_GUARD_BYTES, all walls), then the rows: the sides of coordinates c and
   * c + 1 (c even) in byte MAP_GUARD_BYTES + c / 2. */
  uint8_t sides[MAP_GUARD_BYTES + MAZE_MAX_CELLS / 2];

  void init(uint8_t width_cells, uint8_t height_cells);
  /* Forget everything except the outer border (known, closed). */
  void reset();
  bool in_bounds(int16_t x, int16_t y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  /* Python's cell byte of map coordinate c (see the file comment). Inline: the flood's inner
   * loop; about 20 instructions. */
  uint8_t cell_byte(uint8_t c) const {
    const uint8_t *pair = &sides[MAP_GUARD_BYTES + (c >> 1)];
    uint8_t own = pair[0], below = pair[-MAP_GUARD_BYTES];
    uint8_t stored; /* the four sides as stored: wall bits N E S W, closed bits above them */
    if (c & 1) stored = (uint8_t)(((own & 0xCC) >> 2) | ((own & 0x22) << 2) | (below & 0x44)); /* W = the even cell's E */
    else stored = (uint8_t)((own & 0x33) | (pair[-1] & 0x88) | ((below & 0x11) << 2)); /* W = the odd cell's E */
    /* Python's byte: the walls, and known = not closed, or a wall */
    uint8_t walls = (uint8_t)(stored & 0x0F);
    return (uint8_t)(walls | (uint8_t)(walls << 4) | (uint8_t)(~stored & 0xF0));
  }
  uint8_t cell(uint8_t x, uint8_t y) const { return cell_byte(map_coord(x, y)); }
  /* The byte of cell index y * width + x (Python's cells[index]: the protocol's MAP and WALLS). */
  uint8_t cell_at_index(uint16_t cell_index) const {
    return cell((uint8_t)(cell_index % width), (uint8_t)(cell_index / width));
  }
  /* Load Python-layout cell bytes (width * height, both twins of every side consistent, as
   * KnownMap.set_wall writes them): each cell's north and east sides are taken. */
  void load_cells(const uint8_t *bytes);
  /* True when side d is known closed (unknown sides read as open). */
  bool has_wall(uint8_t x, uint8_t y, uint8_t d) const { return cell(x, y) & wall_bit(d); }
  bool is_known(uint8_t x, uint8_t y, uint8_t d) const { return cell(x, y) & known_bit(d); }
  /* True when all four sides of the cell have been seen. */
  bool is_cell_known(uint8_t x, uint8_t y) const { return (cell(x, y) & ALL_KNOWN) == ALL_KNOWN; }
  /* Record side d of (x, y) and its twin in the neighbour; true if anything changed. A border
   * side stays closed whatever is reported. */
  bool set_wall(uint8_t x, uint8_t y, uint8_t d, bool present);
  /* Record what the robot saw in (x, y): RECORD_CHANGED | RECORD_NEW_WALL bits. */
  uint8_t record_walls(uint8_t x, uint8_t y, uint8_t seen_mask, uint8_t walls_mask);
  uint16_t known_cell_count() const;

 private:
  /* Write the stored bits of `mask` (SIDE_*, as for an even cell) of coordinate c to `value`;
   * true if they changed. */
  bool write_side_bits(uint8_t c, uint8_t mask, uint8_t value);
  /* Every side a wall: the guard row, the cells outside the maze and (until they are set) the
   * cells inside. */
  void fill_walls();
};

#endif /* MICROMOUSE_KNOWN_MAP_H */
