/* known_map.cpp: the robot's wall map (see known_map.h). */
#include "known_map.h"

void KnownMap::init(uint8_t width_cells, uint8_t height_cells) {
  width = width_cells;
  height = height_cells;
  reset();
}

void KnownMap::reset() {
  uint16_t count = (uint16_t)width * height;
  for (uint16_t i = 0; i < count; i++) cells[i] = 0;
  for (uint8_t x = 0; x < width; x++) {
    cells[x] |= wall_bit(DIR_S) | known_bit(DIR_S);
    cells[(uint16_t)(height - 1) * width + x] |= wall_bit(DIR_N) | known_bit(DIR_N);
  }
  for (uint8_t y = 0; y < height; y++) {
    cells[(uint16_t)y * width] |= wall_bit(DIR_W) | known_bit(DIR_W);
    cells[(uint16_t)y * width + width - 1] |= wall_bit(DIR_E) | known_bit(DIR_E);
  }
}

bool KnownMap::write_side(uint8_t cell_index, uint8_t d, bool present) {
  uint8_t before = cells[cell_index];
  uint8_t after = (uint8_t)(before | known_bit(d));
  after = present ? (uint8_t)(after | wall_bit(d)) : (uint8_t)(after & ~wall_bit(d));
  cells[cell_index] = after;
  return after != before;
}

bool KnownMap::set_wall(uint8_t x, uint8_t y, uint8_t d, bool present) {
  int16_t nx = (int16_t)x + dir_dx(d), ny = (int16_t)y + dir_dy(d);
  if (!in_bounds(nx, ny)) return false;
  bool changed = write_side(index(x, y), d, present);
  changed |= write_side(index((uint8_t)nx, (uint8_t)ny), opposite(d), present);
  return changed;
}

uint8_t KnownMap::record_walls(uint8_t x, uint8_t y, uint8_t seen_mask, uint8_t walls_mask) {
  uint8_t result = 0;
  for (uint8_t d = 0; d < 4; d++) {
    if (!(seen_mask & wall_bit(d))) continue;
    bool present = walls_mask & wall_bit(d);
    bool was_wall = has_wall(x, y, d);
    if (set_wall(x, y, d, present)) {
      result |= RECORD_CHANGED;
      if (present && !was_wall) result |= RECORD_NEW_WALL;
    }
  }
  return result;
}

uint16_t KnownMap::known_cell_count() const {
  uint16_t count = 0, total = (uint16_t)width * height;
  for (uint16_t i = 0; i < total; i++)
    if ((cells[i] & ALL_KNOWN) == ALL_KNOWN) count++;
  return count;
}
