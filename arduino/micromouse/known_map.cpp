/* known_map.cpp: the robot's wall map (see known_map.h). */
#include "known_map.h"

int8_t dir_dx(uint8_t d) { return (d & 1) ? (int8_t)(2 - d) : (int8_t)0; }
int8_t dir_dy(uint8_t d) { return (d & 1) ? (int8_t)0 : (int8_t)(1 - d); }

void KnownMap::init(uint8_t width_cells, uint8_t height_cells) {
  width = width_cells;
  height = height_cells;
  reset();
}

void KnownMap::fill_walls() {
  for (uint8_t i = 0; i < sizeof sides; i++) sides[i] = 0xFF;
}

/* Python's bits of one cell's north and east sides (wall N 1, E 2, known N 16, E 32) as stored:
 * the walls stay, closed = wall or not known. */
static uint8_t stored_sides(uint8_t python_bits) {
  uint8_t walls = (uint8_t)(python_bits & (SIDE_WALL_N | SIDE_WALL_E));
  uint8_t closed = (uint8_t)(((uint8_t)~(python_bits >> 4) | walls) & (SIDE_WALL_N | SIDE_WALL_E));
  return (uint8_t)(walls | (uint8_t)(closed << 4));
}

void KnownMap::reset() {
  fill_walls();
  /* inside: every side unknown (closed, no wall), except the north and east border (walls) */
  for (uint8_t y = 0; y < height; y++) {
    for (uint8_t x = 0; x < width; x++) {
      uint8_t stored = (uint8_t)(SIDE_CLOSED_N | SIDE_CLOSED_E | (y == height - 1 ? SIDE_WALL_N : 0) |
                                 (x == width - 1 ? SIDE_WALL_E : 0));
      write_side_bits(map_coord(x, y), SIDES_OF_EVEN, stored);
    }
  }
}

void KnownMap::load_cells(const uint8_t *bytes) {
  fill_walls();
  for (uint8_t y = 0; y < height; y++) {
    for (uint8_t x = 0; x < width; x++) {
      uint8_t byte = bytes[(uint16_t)y * width + x];
      write_side_bits(map_coord(x, y), SIDES_OF_EVEN, stored_sides(byte)); /* its N and E */
    }
  }
}

OUT_OF_LINE_THIS bool KnownMap::write_side_bits(uint8_t c, uint8_t mask, uint8_t value) {
  uint8_t shift = (uint8_t)((c & 1) ? 2 : 0);
  uint8_t *pair = &sides[MAP_GUARD_BYTES + (c >> 1)];
  uint8_t before = *pair;
  uint8_t after = (uint8_t)((before & ~(mask << shift)) | ((value & mask) << shift));
  *pair = after;
  return after != before;
}

bool KnownMap::set_wall(uint8_t x, uint8_t y, uint8_t d, bool present) {
  /* 8-bit neighbour: a step off the low edge wraps to 255, outside like any x >= width */
  uint8_t nx = (uint8_t)(x + dir_dx(d)), ny = (uint8_t)(y + dir_dy(d));
  if (nx >= width || ny >= height) return false;
  /* The side is stored once, as the north or east side of one of the two cells (known_map.h);
   * Python writes both twins, which change together: the same "changed". */
  uint8_t owner = d < DIR_S ? map_coord(x, y) : map_coord(nx, ny); /* N, E: this cell's own sides */
  uint8_t mask = (d & 1) ? (uint8_t)(SIDE_WALL_E | SIDE_CLOSED_E) : (uint8_t)(SIDE_WALL_N | SIDE_CLOSED_N); /* E, W; N, S */
  /* a wall: both bits; seen open: neither (known, not closed) */
  return write_side_bits(owner, mask, present ? mask : (uint8_t)0);
}

uint8_t KnownMap::record_walls(uint8_t x, uint8_t y, uint8_t seen_mask, uint8_t walls_mask) {
  uint8_t result = 0;
  /* The walls before: writing one side never changes another, so one read serves all four. */
  uint8_t before = cell(x, y);
  uint8_t side = 1; /* wall_bit(d), moved along with d */
  for (uint8_t d = 0; d < 4; d++, side = (uint8_t)(side << 1)) {
    if (!(seen_mask & side)) continue;
    bool present = walls_mask & side;
    if (set_wall(x, y, d, present)) {
      result |= RECORD_CHANGED;
      if (present && !(before & side)) result |= RECORD_NEW_WALL;
    }
  }
  return result;
}

uint16_t KnownMap::known_cell_count() const {
  uint16_t count = 0;
  for (uint8_t y = 0; y < height; y++)
    for (uint8_t x = 0; x < width; x++)
      if (is_cell_known(x, y)) count++;
  return count;
}
