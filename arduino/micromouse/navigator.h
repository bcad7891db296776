/* navigator.h: planning glue between the state machine and the planners (mirror of
 * emulator/controller/navigator.py, same names). A run (begin_strategy) is driven by the
 * ContestStrategy; a commanded return (begin_return) follows a flood from the start cell; a
 * speed run (begin_speed_run) follows a flood over known-open sides, one straight (equal
 * directions merged) per move. step() is called at each cell centre; what happened is left in
 * flags for the controller to turn into events. The learned walls survive from run to run until
 * reset_map().
 *
 * Differences from Python, for SRAM (docs/FIRMWARE.md): the three floods (strategy, home, speed)
 * are the strategy's one FloodFill (Python: three FloodFill objects with their arrays; only one
 * is in use at a time, and shortest_known_path_cells, run right after the strategy's own closed
 * flood, writes the same values): home_flood and speed_flood are that flood, and flood_count()
 * is its count (Python sums three counts; only the sum is read); width, height and goal_indices
 * are the strategy's (always equal; Python keeps copies); phase_changed_now (written, never
 * read) is not kept; the speed run's moves are not stored (Python: two arrays of width x height):
 * next_speed_move() walks the speed flood from the robot's cell, which gives the same straights
 * because the robot is where the path says. */
#ifndef MICROMOUSE_NAVIGATOR_H
#define MICROMOUSE_NAVIGATOR_H

#include <stdint.h>
#include "strategy.h"

#define RUN_NONE 0
#define RUN_STRATEGY 1 /* search / explore / return of start_explore */
#define RUN_RETURN 2   /* return_to_start */
#define RUN_SPEED 3    /* speed_run */

#define OUTCOME_CONTINUE 0
#define OUTCOME_FINISHED 1
#define OUTCOME_FAILED 2

#define FAIL_NONE 0
#define FAIL_GOAL_UNREACHABLE 1
#define FAIL_MAZE_EXHAUSTED 2
#define FAIL_NO_WAY_HOME 3
#define FAIL_STUCK 4
#define FAIL_LOST 5

#define NAV_START_X 0
#define NAV_START_Y 0
#define NAV_START_HEADING 0

class Navigator {
 public:
  ContestStrategy strategy; /* its goal_cells: Python's goal_indices */
  uint8_t mode;
  bool explored;
  GoalArea explored_goal_indices; /* Python: a list of cell indices; always a rectangle */
  bool home_flood_stale;
  /* flags of the last step */
  bool goal_reached_now, backtracked_now;
  int16_t proven_length;
  uint8_t outcome, fail_reason;

  void init(uint8_t width_cells, uint8_t height_cells, const GoalArea &goals);
  void begin_strategy(uint8_t algorithm, const GoalArea &goals, bool explore);
  void begin_return();
  bool begin_speed_run(uint8_t x, uint8_t y, uint8_t heading);
  void end_run() { mode = RUN_NONE; }
  void reset_map();
  uint8_t phase() const;
  uint8_t step(uint8_t x, uint8_t y, uint8_t heading, uint8_t seen_mask, uint8_t walls_mask);
  /* The next straight of the speed run from (x, y, heading): its direction (DIRECTION_NONE at
   * the goal) and *cells. */
  uint8_t next_speed_move(uint8_t x, uint8_t y, uint8_t heading, uint8_t *cells);
  int16_t shortest_known_path_cells();
  /* The distance of `cell` in the flood the shared array holds (Python: flood_distances()[cell]). */
  uint8_t flood_distance(uint16_t cell) const { return strategy.flood_distance(cell); }
  uint16_t flood_count() const { return strategy.flood.flood_count; }
  KnownMap &known_map() { return strategy.known_map; }
  const KnownMap &known_map() const { return strategy.known_map; }

 private:
  /* Python's home_flood and speed_flood (see above). */
  FloodFill &home_flood() { return strategy.flood; }
  FloodFill &speed_flood() { return strategy.flood; }
  __attribute__((noinline)) void clear_flags(); /* one copy: LTO inlined it into each caller */
  uint8_t strategy_step(uint8_t x, uint8_t y, uint8_t heading, uint8_t seen_mask, uint8_t walls_mask);
  uint8_t return_step(uint8_t x, uint8_t y, uint8_t heading, uint8_t seen_mask, uint8_t walls_mask);
};

#endif /* MICROMOUSE_NAVIGATOR_H */
