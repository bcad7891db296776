/* floodfill.cpp: BFS flood fill and the lowest-neighbour move (see floodfill.h). The inner loop
 * is written for the AVR: byte indices and map coordinates (the border walls keep every
 * neighbour inside the maze, so arithmetic modulo 256 is exact), one byte per queue slot, no
 * bounds checks. */
#include "floodfill.h"
#include <string.h>
#include "board.h"
#include "measure.h"

void FloodFill::init(uint8_t *storage) {
  dist = storage;
  flood_count = 0;
  queue_overflows = 0;
  memset(dist, UNREACHABLE_U8, MAZE_MAX_CELLS);
}

#define QUEUE_MASK (FLOOD_QUEUE_CAPACITY - 1)

/* Queue map coordinate `cell`, or, when the queue is full, leave it for the repair pass. head
 * and tail run freely modulo 256 (a multiple of the capacity): tail - head is the count. */
#define ENQUEUE(cell)                                                       \
  if ((uint8_t)(tail - head) < FLOOD_QUEUE_CAPACITY) {                      \
    queue[tail & QUEUE_MASK] = (cell);                                      \
    tail++;                                                                 \
  } else {                                                                  \
    overflowed = true;                                                      \
  }

/* Relax one side of the cell at map coordinate c: a neighbour whose value exceeds current + 1
 * gets it and is queued. The border walls keep every open neighbour inside the maze, so it is
 * c +- 16 or c +- 1 (known_map.h), in the map and in dist alike. */
#define RELAX(side_bit, neighbour_expression)                               \
  if (!(byte & (side_bit))) {                                               \
    uint8_t neighbour = (uint8_t)(neighbour_expression);                    \
    if (d[neighbour] > next_value) {                                        \
      d[neighbour] = next_value;                                            \
      ENQUEUE(neighbour)                                                    \
    }                                                                       \
  }

void FloodFill::flood(const KnownMap &known_map, const GoalArea &goals, bool unknown_is_wall) {
  MEASURE_BEGIN(MEASURE_REGION_FLOOD);
  uint32_t start_cycles = board_cycles();
  flood_count++;
  uint8_t queue[FLOOD_QUEUE_CAPACITY]; /* circular, map coordinates */
  uint8_t *d = dist;
  memset(d, UNREACHABLE_U8, MAZE_MAX_CELLS);
  uint8_t head = 0, tail = 0;
  bool overflowed = false;
  const uint8_t unknown_mask = unknown_is_wall ? 0x0F : 0x00;
  uint8_t x_end = (uint8_t)(goals.x + goals.width), y_end = (uint8_t)(goals.y + goals.height);
  for (uint8_t gy = goals.y; gy < y_end; gy++) {
    for (uint8_t gx = goals.x; gx < x_end; gx++) { /* a rectangle: each cell once, none yet at 0 */
      uint8_t goal = map_coord(gx, gy);
      d[goal] = 0;
      ENQUEUE(goal)
    }
  }
  /* After an overflow, repair passes: each reached cell in turn is queued again (into the then
   * empty queue) and relaxed, with whatever that lowers, until a whole pass overflows nothing
   * (Bellman-Ford on the same graph; one relaxation site for both). That is enough: a side can
   * only become too long when a distance is lowered, and a lowered cell is queued (so its sides
   * are relaxed) unless the queue overflows. */
  bool repairing = false;
  uint8_t repair_x = 0, repair_y = 0;
  for (;;) {
    while (head != tail) {
      uint8_t c = queue[head & QUEUE_MASK];
      head++;
      uint8_t byte = known_map.cell_byte(c);
      byte |= (uint8_t)(~(byte >> 4)) & unknown_mask; /* unknown sides become walls */
      uint8_t next_value = (uint8_t)(d[c] + 1);
      RELAX(1, c + MAP_COORD_NORTH) /* N */
      RELAX(2, c + MAP_COORD_EAST)  /* E */
      RELAX(4, c - MAP_COORD_NORTH) /* S */
      RELAX(8, c - MAP_COORD_EAST)  /* W */
    }
    if (repairing) {
      bool queued = false;
      while (!queued && repair_y < known_map.height) { /* the next reached cell of this pass */
        uint8_t c = map_coord(repair_x, repair_y);
        if (d[c] != UNREACHABLE_U8) {
          queue[tail & QUEUE_MASK] = c; /* the queue is empty here */
          tail++;
          queued = true;
        }
        if (++repair_x == known_map.width) {
          repair_x = 0;
          repair_y++;
        }
      }
      if (queued) continue;
    }
    if (!overflowed) break; /* the BFS, or a whole repair pass, overflowed nothing: done */
    if (!repairing) {
      queue_overflows++;
      repairing = true;
    }
    repair_x = repair_y = 0; /* a (new) pass */
    overflowed = false;
  }
  measure_flood_done(start_cycles);
  MEASURE_END();
}

uint8_t choose_next_direction(const KnownMap &known_map, const uint8_t *dist, uint8_t x, uint8_t y,
                              uint8_t heading, bool unknown_is_wall) {
  uint8_t c = map_coord(x, y);
  uint8_t byte = known_map.cell_byte(c);
  uint8_t best_direction = DIRECTION_NONE;
  uint8_t best_value = dist[c];
  for (uint8_t i = 0; i < 4; i++) {
    /* forward, right, left, back: heading + 0, 1, 3, 2 (i's Gray code) */
    uint8_t d = (uint8_t)((heading + (i ^ (i >> 1))) & 3);
    if (side_is_blocked(byte, d, unknown_is_wall)) continue;
    uint8_t value = dist[(uint8_t)(c + coord_step(d))]; /* an open side leads inside the maze */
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
  while (dist_at(dist, x, y) != 0) {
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
