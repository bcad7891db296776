/* floodfill.cpp: BFS flood fill and the lowest-neighbour move (see floodfill.h). The inner loop
 * is written for the AVR: byte indices and map coordinates (the border walls keep every
 * neighbour inside the maze, so arithmetic modulo 256 is exact), one byte per queue slot, no
 * bounds checks. */
#include "floodfill.h"
#include <string.h>
#include "measure.h"

void FloodFill::init(uint8_t width_cells, uint8_t height_cells, uint8_t *storage) {
  dist = storage;
  width = width_cells;
  height = height_cells;
  cell_count = (uint16_t)width_cells * height_cells;
  flood_count = 0;
  queue_overflows = 0;
  memset(dist, UNREACHABLE_U8, MAZE_MAX_CELLS);
}

#define QUEUE_MASK (FLOOD_QUEUE_CAPACITY - 1)

/* Relax one side of `current`: a neighbour whose value exceeds current + 1 gets it and is queued
 * (or, when the queue is full, left for the repair pass). The queue holds map coordinates
 * (known_map.h: a neighbour is +-1 or +-16 away); `index` is the dist index (y * width + x) of
 * the cell being relaxed from. */
#define RELAX(side_bit, neighbour_index_expression, neighbour_coord_expression) \
  if (!(byte & (side_bit))) {                                               \
    uint8_t neighbour = (uint8_t)(neighbour_index_expression);              \
    if (d[neighbour] > next_value) {                                        \
      d[neighbour] = next_value;                                            \
      if (count < FLOOD_QUEUE_CAPACITY) {                                   \
        queue[tail] = (uint8_t)(neighbour_coord_expression);                \
        tail = (uint8_t)((tail + 1) & QUEUE_MASK);                          \
        count++;                                                            \
      } else {                                                              \
        overflowed = true;                                                  \
      }                                                                     \
    }                                                                       \
  }

/* The four sides of the cell at map coordinate `c` and dist index `index`. */
#define RELAX_ALL()                                                         \
  RELAX(1, index + w, c + MAP_COORD_NORTH) /* N */                          \
  RELAX(2, index + 1, c + MAP_COORD_EAST)  /* E */                          \
  RELAX(4, index - w, c - MAP_COORD_NORTH) /* S */                          \
  RELAX(8, index - 1, c - MAP_COORD_EAST)  /* W */

void FloodFill::flood(const KnownMap &known_map, const GoalArea &goals, bool unknown_is_wall) {
  MEASURE_BEGIN(MEASURE_REGION_FLOOD);
  flood_count++;
  uint8_t queue[FLOOD_QUEUE_CAPACITY]; /* circular, map coordinates */
  uint8_t *d = dist;
  const uint8_t w = width;
  memset(d, UNREACHABLE_U8, cell_count);
  uint8_t head = 0, tail = 0, count = 0;
  bool overflowed = false;
  const uint8_t unknown_mask = unknown_is_wall ? 0x0F : 0x00;
  for (uint8_t gy = goals.y; gy < goals.y + goals.height; gy++) {
    for (uint8_t gx = goals.x; gx < goals.x + goals.width; gx++) {
      uint8_t goal = (uint8_t)(gy * w + gx);
      if (d[goal] != 0) {
        d[goal] = 0;
        if (count < FLOOD_QUEUE_CAPACITY) {
          queue[tail] = map_coord(gx, gy);
          tail = (uint8_t)((tail + 1) & QUEUE_MASK);
          count++;
        } else {
          overflowed = true;
        }
      }
    }
  }
  bool counted_overflow = false;
  for (;;) {
    while (count) {
      uint8_t c = queue[head];
      head = (uint8_t)((head + 1) & QUEUE_MASK);
      count--;
      uint8_t index = (uint8_t)((c >> 4) * w + (c & 15));
      uint8_t byte = known_map.cell_byte(c);
      byte |= (uint8_t)(~(byte >> 4)) & unknown_mask; /* unknown sides become walls */
      uint8_t next_value = (uint8_t)(d[index] + 1);
      RELAX_ALL()
    }
    if (!overflowed) break;
    /* Repair pass: relax every reached cell again; stops when a pass changes nothing. */
    if (!counted_overflow) {
      queue_overflows++;
      counted_overflow = true;
    }
    overflowed = false;
    uint8_t index = 0;
    for (uint8_t y = 0; y < height; y++) {
      for (uint8_t x = 0; x < w; x++, index++) {
        if (d[index] == UNREACHABLE_U8) continue;
        uint8_t c = map_coord(x, y);
        uint8_t byte = known_map.cell_byte(c);
        byte |= (uint8_t)(~(byte >> 4)) & unknown_mask;
        uint8_t next_value = (uint8_t)(d[index] + 1);
        RELAX_ALL()
      }
    }
    if (!count && !overflowed) break;
  }
  MEASURE_END();
}

uint8_t choose_next_direction(const KnownMap &known_map, const uint8_t *dist, uint8_t x, uint8_t y,
                              uint8_t heading, bool unknown_is_wall) {
  uint8_t width = known_map.width;
  uint16_t index = (uint16_t)y * width + x;
  uint8_t byte = known_map.cell(x, y);
  uint8_t best_direction = DIRECTION_NONE;
  uint8_t best_value = dist[index];
  const uint8_t order[4] = {heading, turn_right(heading), turn_left(heading), opposite(heading)};
  for (uint8_t i = 0; i < 4; i++) {
    uint8_t d = order[i];
    if (side_is_blocked(byte, d, unknown_is_wall)) continue;
    uint8_t value = dist[(uint16_t)(y + dir_dy(d)) * width + x + dir_dx(d)];
    if (value < best_value) {
      best_value = value;
      best_direction = d;
    }
  }
  return best_direction;
}

uint16_t speed_run_path(const KnownMap &known_map, const uint8_t *dist, uint8_t x, uint8_t y,
                        uint8_t heading, uint8_t *out, uint16_t capacity) {
  uint16_t length = 0;
  uint8_t width = known_map.width;
  while (dist[(uint16_t)y * width + x] != 0) {
    heading = choose_next_direction(known_map, dist, x, y, heading, true);
    if (heading == DIRECTION_NONE) return 0;
    if (out) {
      if (length >= capacity) return 0;
      out[length] = heading;
    }
    length++;
    x = (uint8_t)(x + dir_dx(heading));
    y = (uint8_t)(y + dir_dy(heading));
  }
  return length;
}
