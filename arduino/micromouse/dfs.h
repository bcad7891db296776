/* dfs.h: DFS backtracking (the paper's sections J, K, L, N; mirror of emulator/planners/dfs.py),
 * driven one cell at a time. Priority Left, Forward, Right; a move is taken only through a side
 * seen open into a cell not yet visited. Each forward move pushes the direction taken; a dead end
 * pops the top entry and moves back; after the target the return pops the whole stack.
 *
 * Memory (docs/FIRMWARE.md): the Python stack keeps parallel arrays stack_x, stack_y and
 * stack_heading, but only stack_heading is ever read (the cells follow from the start and the
 * directions), so the firmware keeps stack_heading alone, packed 2 bits per entry: 64 bytes for
 * 256 entries instead of 768. The stack and the visited bits (96 B) live in storage lent by the
 * owner: the strategy lends its flood distances, which a DFS search never uses (strategy.h). */
#ifndef MICROMOUSE_DFS_H
#define MICROMOUSE_DFS_H

#include <stdint.h>
#include "known_map.h"

enum DfsState {
  DFS_INIT = 0,
  DFS_SELECT_DIRECTION = 1,
  DFS_TURN = 2,
  DFS_MOVE = 3,
  DFS_TARGET_CHECK = 4,
  DFS_BACKTRACK_SELECT = 5,
  DFS_BACKTRACK_TURN = 6,
  DFS_BACKTRACK_MOVE = 7,
  DFS_RETURN_INIT = 8,
  DFS_RETURN_TURN = 9,
  DFS_RETURN_MOVE = 10,
  DFS_DONE = 11,   /* back at the start after reaching a target */
  DFS_FAILED = 12, /* every reachable cell explored, no target found */
};

#define DFS_STACK_BYTES (MAZE_MAX_CELLS / 4)   /* stack_heading, 2 bits per entry */
#define DFS_VISITED_BYTES (MAZE_MAX_CELLS / 8) /* visited, 1 bit per cell */
#define DFS_STORAGE_BYTES (DFS_STACK_BYTES + DFS_VISITED_BYTES)

class DfsExplorer {
 public:
  /* Python's width and capacity are not kept (the visited bits go by map coordinate, the stack
   * by its storage), nor max_depth (written, never read). */
  KnownMap *known_map;
  GoalArea goal_cells;
  /* DFS_STORAGE_BYTES: stack_heading (2 bits per entry), then the visited bits */
  uint8_t *storage;
  uint16_t depth;
  bool reached_target;
  uint8_t state; /* DfsState */

  void init(KnownMap *map, const GoalArea &goals, uint8_t *storage_bytes);
  bool is_visited(uint8_t x, uint8_t y) const;
  void mark_visited(uint8_t x, uint8_t y);
  void push(uint8_t x, uint8_t y, uint8_t heading);
  uint8_t heading_at(uint16_t entry) const;
  /* Pop the top entry; the direction that leads back into its cell. */
  __attribute__((noinline)) uint8_t pop_direction(); /* one copy: LTO inlined it into each caller */
  /* Record the walls sensed in (x, y), then decide: a direction or DIRECTION_NONE. */
  uint8_t step(uint8_t x, uint8_t y, uint8_t heading, uint8_t seen_mask, uint8_t walls_mask);
  uint8_t next_direction(uint8_t x, uint8_t y, uint8_t heading);
  /* Left, Forward, Right: the first side seen open into an unvisited cell. */
  uint8_t select_direction(uint8_t x, uint8_t y, uint8_t heading) const;

 private:
  uint8_t *stack_heading() const { return storage; }
  uint8_t *visited() const { return storage + DFS_STACK_BYTES; }
  bool visited_at(uint8_t coord) const; /* by map coordinate (dfs.cpp) */
  uint8_t return_step();
};

#endif /* MICROMOUSE_DFS_H */
