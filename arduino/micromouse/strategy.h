/* strategy.h: the contest strategy, one cell at a time (mirror of
 * emulator/planners/strategy.py, docs/PLANNERS.md): SEARCH (flood fill or DFS to the goal),
 * EXPLORE until the shortest path is proven, RETURN to the start, SPEED_RUN over known cells.
 * The firmware has one instance; it owns the known map, the flood and the DFS explorer. */
#ifndef MICROMOUSE_STRATEGY_H
#define MICROMOUSE_STRATEGY_H

#include <stdint.h>
#include "dfs.h"
#include "floodfill.h"
#include "known_map.h"

#define ALGORITHM_FLOODFILL 0
#define ALGORITHM_DFS 1

enum Phase { PHASE_SEARCH = 0, PHASE_EXPLORE = 1, PHASE_RETURN = 2, PHASE_SPEED_RUN = 3, PHASE_DONE = 4 };

class ContestStrategy {
 public:
  KnownMap known_map;
  FloodFill flood;
  /* flood.dist (and the navigator's other floods); with ALGORITHM_DFS, until the first flood,
   * also the DFS stack and visited bits (dfs_in_flood_dist): a DFS search floods nothing, and
   * once anything floods the DFS is over (after its target, its return, or the run). */
  uint8_t flood_dist[MAZE_MAX_CELLS];
  DfsExplorer dfs; /* used when algorithm == ALGORITHM_DFS (Python: dfs is None otherwise) */
  bool dfs_in_flood_dist; /* flood_dist holds the DFS's storage: the distances read as 255 */
  uint8_t start_x, start_y, start_heading;
  GoalArea goal_cells;
  uint8_t algorithm;
  bool explore;
  uint8_t phase; /* Phase */
  bool reached_goal;
  bool proven;
  uint8_t closed_cost; /* is_proven(): the start's distance with unknown sides closed */
  uint16_t flood_counts[4]; /* per phase SEARCH..SPEED_RUN */
  bool flood_stale;         /* the flood must be redone before it is used */
  /* Python: a cell index (y * width + x); here the map coordinate (y * 16 + x, known_map.h), which
   * needs no multiplication or division and is only compared and turned back into a cell. */
  int16_t explore_target;   /* -1 = none chosen */
  /* Python keeps speed_run_directions (a list); the firmware keeps its length only and
   * recomputes the directions with speed_run_path() when it needs them. */
  uint16_t speed_run_length;

  void init(uint8_t width_cells, uint8_t height_cells, uint8_t start_x_cell, uint8_t start_y_cell,
            const GoalArea &goals, uint8_t algorithm_id, bool explore_until_proven,
            uint8_t start_heading_dir, bool keep_map = false);
  /* keep_map: the known map stays as it is (the navigator's begin_strategy keeps the walls
   * learned so far; Python copies them into the new strategy's map). */
  /* The one entry point: record the sensed walls, then the next direction (or DIRECTION_NONE). */
  uint8_t step(uint8_t x, uint8_t y, uint8_t heading, uint8_t seen_mask, uint8_t walls_mask);
  uint8_t next_direction(uint8_t x, uint8_t y, uint8_t heading);
  /* Python's flood.dist[cell]: all unreachable while the DFS borrows the array (its flood has
   * not run since the strategy began, as in Python). */
  uint8_t flood_distance(uint16_t cell) const {
    if (dfs_in_flood_dist) return UNREACHABLE_U8;
    uint8_t width = known_map.width; /* Python's width (not kept twice) */
    return dist_at(flood_dist, (uint8_t)(cell % width), (uint8_t)(cell / width)); /* cell: y * width + x */
  }
  /* A flood is about to overwrite flood_dist: the DFS's storage is given up. */
  void flood_dist_taken() { dfs_in_flood_dist = false; }
  /* The first cell on the optimistic shortest path from the start that is not fully known
   * (its map coordinate; Python: cell index), or -1 when the path is known end to end. */
  int16_t find_explore_target();
  /* Cost with unknown sides closed equals cost with them open (leaves the closed flood). */
  bool is_proven();
  /* Python _begin_speed_run; public so the firmware's SPEED_RUN command can start one. */
  void begin_speed_run();
  /* Python _enter. */
  __attribute__((noinline)) void enter(uint8_t new_phase); /* one copy: LTO inlined it into each caller */

 private:
  void flood_to(const GoalArea &targets, bool unknown_is_wall);
  void after_goal();
  uint8_t search(uint8_t x, uint8_t y, uint8_t heading);
  uint8_t explore_step(uint8_t x, uint8_t y, uint8_t heading);
  uint8_t return_step(uint8_t x, uint8_t y, uint8_t heading);
  uint8_t speed_run_step(uint8_t x, uint8_t y, uint8_t heading);
  GoalArea single_cell(uint8_t coord) const;
  /* The common tail of search, explore and return (Python repeats it in each): flood to
   * `targets` when stale, then the lowest open neighbour; none: enter phase_if_stuck. */
  uint8_t follow_flood(const GoalArea &targets, uint8_t x, uint8_t y, uint8_t heading, uint8_t phase_if_stuck);
};

#endif /* MICROMOUSE_STRATEGY_H */
