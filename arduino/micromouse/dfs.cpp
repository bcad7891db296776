/* dfs.cpp: DFS backtracking explorer (see dfs.h). */
#include "dfs.h"
#include <string.h>

OUT_OF_LINE_THIS void DfsExplorer::init(KnownMap *map, const GoalArea &goals, uint8_t *storage_bytes) {
  known_map = map;
  goal_cells = goals;
  storage = storage_bytes;
  if (storage) memset(storage, 0, DFS_STORAGE_BYTES); /* none: a flood-fill strategy's unused DFS */
  depth = 0;
  reached_target = false;
  state = DFS_INIT;
}

/* The visited bits are indexed by map coordinate (y * 16 + x, known_map.h), not Python's
 * y * width + x: 256 bits hold any maze up to 16x16 and the index needs no multiplication.
 * Which cell has which bit is invisible outside (only is_visited reads them). */
bool DfsExplorer::is_visited(uint8_t x, uint8_t y) const { return visited_at(map_coord(x, y)); }

bool DfsExplorer::visited_at(uint8_t coord) const {
  return visited()[coord >> 3] & (uint8_t)(1u << (coord & 7));
}

void DfsExplorer::mark_visited(uint8_t x, uint8_t y) {
  uint8_t coord = map_coord(x, y);
  visited()[coord >> 3] |= (uint8_t)(1u << (coord & 7));
}

void DfsExplorer::push(uint8_t x, uint8_t y, uint8_t heading) {
  (void)x; /* the cell is implied by the start and the directions (dfs.h) */
  (void)y;
  if (depth >= DFS_STACK_BYTES * 4) return; /* the storage is full: cannot happen, each push enters an unvisited cell */
  uint8_t shift = (uint8_t)((depth & 3) * 2);
  uint8_t *slot = &stack_heading()[depth >> 2];
  *slot = (uint8_t)((*slot & ~(3u << shift)) | ((heading & 3u) << shift));
  depth++;
}

uint8_t DfsExplorer::heading_at(uint16_t entry) const {
  return (uint8_t)((stack_heading()[entry >> 2] >> ((entry & 3) * 2)) & 3);
}

uint8_t DfsExplorer::pop_direction() {
  depth--;
  return opposite(heading_at(depth));
}

uint8_t DfsExplorer::step(uint8_t x, uint8_t y, uint8_t heading, uint8_t seen_mask, uint8_t walls_mask) {
  known_map->record_walls(x, y, seen_mask, walls_mask);
  return next_direction(x, y, heading);
}

uint8_t DfsExplorer::next_direction(uint8_t x, uint8_t y, uint8_t heading) {
  if (state == DFS_DONE || state == DFS_FAILED) return DIRECTION_NONE;
  if (reached_target) return return_step();
  mark_visited(x, y);
  state = DFS_TARGET_CHECK;
  if (goal_cells.contains(x, y)) {
    reached_target = true;
    state = DFS_RETURN_INIT;
    return return_step();
  }
  state = DFS_SELECT_DIRECTION;
  uint8_t direction = select_direction(x, y, heading);
  if (direction != DIRECTION_NONE) {
    push(x, y, direction);
    state = DFS_TURN;
    return direction;
  }
  state = DFS_BACKTRACK_SELECT;
  if (depth == 0) {
    state = DFS_FAILED;
    return DIRECTION_NONE;
  }
  state = DFS_BACKTRACK_TURN;
  return pop_direction();
}

uint8_t DfsExplorer::select_direction(uint8_t x, uint8_t y, uint8_t heading) const {
  uint8_t c = map_coord(x, y);
  uint8_t byte = known_map->cell_byte(c);
  uint8_t d = turn_left(heading);
  uint8_t sides = depth == 0 ? 4 : 3; /* left, forward, right; back only while the stack is empty */
  for (uint8_t i = 0; i < sides; i++, d = turn_right(d)) {
    if (!(byte & known_bit(d)) || (byte & wall_bit(d))) continue;
    if (!visited_at((uint8_t)(c + coord_step(d)))) return d; /* a known open side leads inside */
  }
  return DIRECTION_NONE;
}

uint8_t DfsExplorer::return_step() {
  if (depth == 0) {
    state = DFS_DONE;
    return DIRECTION_NONE;
  }
  state = DFS_RETURN_TURN;
  return pop_direction();
}
