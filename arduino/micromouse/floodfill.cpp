/* floodfill.cpp: BFS flood fill and the lowest-neighbour move (see floodfill.h).
 *
 * The flood (docs/PLANNERS.md, "The firmware's flood"): a queue BFS over the stored map
 * (known_map.h: each side once, a "wall" and a "closed" bit; a guard row and walls around the
 * maze, so no bounds checks). Sources: every goal cell at distance 0; only the cells on the
 * rectangle's edge are queued (an inner goal cell's neighbours are goal cells, already at 0).
 * Each cell enters the queue once, when it is first reached, so MAZE_MAX_CELLS one-byte slots
 * (on the stack during the flood) never overflow: no repair pass, no wrapping.
 *
 * The BFS loop exists twice, with the same steps: in C++ (every build but the AVR: the native
 * test build, which the differential tests compare with Python) and in AVR assembly (the
 * firmware: about 70 cycles per cell against about 100 for what avr-gcc makes of the C++, whose
 * four live pointers do not fit the AVR's three pointer registers). The AVR build is compared
 * with Python by the replays and HIL runs under simavr (docs/FIRMWARE.md). */
#include "floodfill.h"
#include <string.h>
#include "board.h"
#include "measure.h"

void (*flood_finished)(uint32_t start_cycles);

static void fill_unreached(uint8_t *d);

OUT_OF_LINE_THIS void FloodFill::init(uint8_t *storage) {
  dist = storage;
  flood_count = 0;
  fill_unreached(dist);
}

/* The BFS proper: queue[0 .. *tail) holds the sources; each dequeued cell c relaxes its open
 * sides, a neighbour not reached yet getting d[c] + 1 and joining the queue. Per cell three
 * stored bytes (known_map.h): its own (N, E), the one 8 back (the cell below: its N is our S)
 * and, for an even cell, the one before (the odd cell to the left: its E is our W; an odd
 * cell's W is the even cell's E in its own byte). With unknown_is_wall the "closed" nibble is
 * read (a nibble swap), else the "wall" nibble. */
#if defined(__AVR__)

/* One side: skip when blocked (bit `bit` of `byte` set) or when the neighbour, at displacement
 * `offset` from Y (= d + c - 16), is already reached; else its distance becomes next and its
 * map coordinate c + step goes to the queue (X). Label 3 is local to each use. */
#define BFS_RELAX(byte, bit, offset, step)                                             \
  "  sbrc %[" byte "], " #bit "\n"                                                     \
  "  rjmp 3f\n"                                                                        \
  "  ldd __tmp_reg__, Y+" #offset "\n"                                                 \
  "  inc __tmp_reg__\n" /* 255 (unreached) + 1 = 0 */                                  \
  "  brne 3f\n"                                                                        \
  "  std Y+" #offset ", %[next]\n"                                                     \
  "  mov %[t], %[c]\n"                                                                 \
  "  subi %[t], lo8(-(" #step "))\n"                                                   \
  "  st X+, %[t]\n"                                                                    \
  "3:\n"

/* The loop: the side bits are those of the "wall" nibble, or, with unknown_is_wall, of the
 * "closed" nibble swapped into its place (one swap per byte read). Numeric labels are local:
 * 1 the loop, 9 its end. */
#define BFS_LOOP                                                                       \
  "1:\n"                                                                               \
  "  cp %A[head], r26\n" /* head == tail (X): done */                                  \
  "  cpc %B[head], r27\n"                                                              \
  "  brne 2f\n"                                                                        \
  "  rjmp 9f\n"                                                                        \
  "2:\n"                                                                               \
  "  movw r30, %[head]\n" /* c = *head++ */                                            \
  "  ld %[c], Z+\n"                                                                    \
  "  movw %[head], r30\n"                                                              \
  "  mov %[t], %[c]\n" /* Z = sides + c / 2: [0] the pair below, [7] left, [8] own */  \
  "  lsr %[t]\n"                                                                       \
  "  movw r30, %[sides]\n"                                                             \
  "  add r30, %[t]\n"                                                                  \
  "  adc r31, __zero_reg__\n"                                                          \
  "  ldd %[own], Z+8\n"                                                                \
  "  ld %[below], Z\n"                                                                 \
  "  sbrc %[closed], 0\n"                                                              \
  "  swap %[own]\n"                                                                    \
  "  sbrc %[closed], 0\n"                                                              \
  "  swap %[below]\n"                                                                  \
  "  movw r28, %[below_d]\n" /* Y = d + c - 16 */                                      \
  "  add r28, %[c]\n"                                                                  \
  "  adc r29, __zero_reg__\n"                                                          \
  "  ldd %[next], Y+16\n"                                                              \
  "  inc %[next]\n"                                                                    \
  "  sbrc %[c], 0\n"                                                                   \
  "  rjmp 5f\n"                                                                        \
  /* even cell: W = left's bit 3 (the byte in t, tested before t is reused), N own.0,  \
   * E own.1, S below.0 (the order of the sides does not change the distances) */     \
  "  ldd %[t], Z+7\n"                                                                  \
  "  sbrc %[closed], 0\n"                                                              \
  "  swap %[t]\n"                                                                      \
  BFS_RELAX("t", 3, 15, -1)                                                   \
  BFS_RELAX("own", 0, 32, 16)                                                 \
  BFS_RELAX("own", 1, 17, 1)                                                  \
  BFS_RELAX("below", 0, 0, -16)                                               \
  "  rjmp 1b\n"                                                                        \
  /* odd cell: N own.2, E own.3, S below.2, W own.1 (the even cell's E) */             \
  "5:\n"                                                                               \
  BFS_RELAX("own", 2, 32, 16)                                                 \
  BFS_RELAX("own", 3, 17, 1)                                                  \
  BFS_RELAX("below", 2, 0, -16)                                               \
  BFS_RELAX("own", 1, 15, -1)                                                 \
  "  rjmp 1b\n"                                                                        \
  "9:\n"

static __attribute__((noinline)) void breadth_first(const uint8_t *sides, uint8_t *d, const uint8_t *head,
                                                     uint8_t *tail, bool unknown_is_wall) {
  uint8_t *below_d = (uint8_t *)((uintptr_t)d - MAP_COORD_NORTH); /* Y's base: S at 0, N at 32 */
  uint8_t c, own, below, next, t;
  /* Y is the compiler's frame pointer when a function needs a frame: this one needs none (its
   * operands are registers), so Y can be named as clobbered; the pin-level and replay runs
   * under simavr would crash at once otherwise. */
  __asm__ __volatile__(
      BFS_LOOP
      : [head] "+r"(head), [tail] "+x"(tail), [c] "=&r"(c), [own] "=&r"(own), [below] "=&r"(below),
        [next] "=&r"(next), [t] "=&d"(t)
      : [sides] "r"(sides), [below_d] "r"(below_d), [closed] "r"(unknown_is_wall)
      : "r28", "r29", "r30", "r31", "memory");
}

/* Distances: every cell unreached (255), four stores per turn. */
static void fill_unreached(uint8_t *d) {
  uint8_t turns = MAZE_MAX_CELLS / 4, value = UNREACHABLE_U8;
  __asm__ __volatile__(
      "1:\n"
      "  st Z+, %[value]\n"
      "  st Z+, %[value]\n"
      "  st Z+, %[value]\n"
      "  st Z+, %[value]\n"
      "  dec %[turns]\n"
      "  brne 1b\n"
      : [d] "+z"(d), [turns] "+r"(turns)
      : [value] "r"(value)
      : "memory");
}

#else

static void breadth_first(const uint8_t *sides, uint8_t *d, const uint8_t *head, uint8_t *tail,
                          bool unknown_is_wall) {
  while (head != tail) {
    uint8_t c = *head++;
    const uint8_t *stored = sides + (c >> 1);
    uint8_t own = stored[MAP_GUARD_BYTES], below = stored[0], left = stored[MAP_GUARD_BYTES - 1];
    if (unknown_is_wall) { /* the nibble swap */
      own = (uint8_t)(own >> 4 | own << 4);
      below = (uint8_t)(below >> 4 | below << 4);
      left = (uint8_t)(left >> 4 | left << 4);
    }
    bool open[4]; /* N, E, S, W */
    if (c & 1) {
      open[0] = !(own & 4);
      open[1] = !(own & 8);
      open[2] = !(below & 4);
      open[3] = !(own & 2);
    } else {
      open[0] = !(own & 1);
      open[1] = !(own & 2);
      open[2] = !(below & 1);
      open[3] = !(left & 8);
    }
    uint8_t next = (uint8_t)(d[c] + 1);
    for (uint8_t side = 0; side < 4; side++) {
      uint8_t neighbour = (uint8_t)(c + coord_step(side)); /* inside whenever the side is open */
      if (open[side] && d[neighbour] == UNREACHABLE_U8) {
        d[neighbour] = next;
        *tail++ = neighbour;
      }
    }
  }
}

static void fill_unreached(uint8_t *d) { memset(d, UNREACHABLE_U8, MAZE_MAX_CELLS); }

#endif

void FloodFill::flood(const KnownMap &known_map, const GoalArea &goals, bool unknown_is_wall) {
  MEASURE_BEGIN(MEASURE_REGION_FLOOD);
  uint32_t start_cycles = board_cycles();
  flood_count++;
  uint8_t queue[MAZE_MAX_CELLS];
  uint8_t *tail = queue;
  uint8_t *d = dist;
  fill_unreached(d);
  /* every goal cell at 0, row by row; only the rectangle's edge cells are queued (each once):
   * an inner goal cell's neighbours are goal cells, already at 0. An empty goal (the
   * parameters' goal outside a smaller maze) leaves every cell unreachable, as in Python. */
  uint8_t row_start = map_coord(goals.x, goals.y);
  uint8_t last_row = (uint8_t)(goals.height - 1), last_column = (uint8_t)(goals.width - 1);
  for (uint8_t row = 0; row < goals.height; row++, row_start = (uint8_t)(row_start + MAP_COORD_NORTH)) {
    bool edge_row = row == 0 || row == last_row;
    for (uint8_t column = 0; column < goals.width; column++) {
      uint8_t cell = (uint8_t)(row_start + column);
      d[cell] = 0;
      if (edge_row || column == 0 || column == last_column) *tail++ = cell;
    }
  }
  breadth_first(known_map.sides, d, queue, tail, unknown_is_wall);
  MEASURE_END();
  if (flood_finished) flood_finished(start_cycles);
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
