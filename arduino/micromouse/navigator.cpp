/* navigator.cpp: see navigator.h (methods named as in navigator.py, leading underscore dropped). */
#include "navigator.h"
#include "protocol_generated.h"

/* In flash: a plain const array would be copied to RAM at start-up. */
static const uint8_t STRATEGY_TO_RUN_PHASE[5] PROGMEM = {RUN_PHASE_SEARCH, RUN_PHASE_EXPLORE, RUN_PHASE_RETURN,
                                                 RUN_PHASE_SPEED_RUN, RUN_PHASE_FINISHED};

void Navigator::clear_flags() {
  goal_reached_now = backtracked_now = false;
  proven_length = -1;
  outcome = OUTCOME_CONTINUE;
  fail_reason = FAIL_NONE;
}

void Navigator::init(uint8_t width_cells, uint8_t height_cells, const GoalArea &goals) {
  strategy.init(width_cells, height_cells, NAV_START_X, NAV_START_Y, goals, ALGORITHM_FLOODFILL, true,
                NAV_START_HEADING);
  mode = RUN_NONE;
  explored = false;
  explored_goal_indices = goals;
  home_flood_stale = true;
  clear_flags();
  strategy.flood_dist_taken();
  strategy.flood.flood(strategy.known_map, strategy.goal_cells, false); /* a meaningful flood at boot */
}

void Navigator::begin_strategy(uint8_t algorithm, const GoalArea &goals, bool explore) {
  uint16_t floods = strategy.flood.flood_count; /* Python's new strategy starts at 0, but the */
  strategy.init(strategy.known_map.width, strategy.known_map.height, NAV_START_X, NAV_START_Y, goals, algorithm, explore, NAV_START_HEADING,
                true);
  strategy.flood.flood_count = floods; /* run's flood count is a difference: keep the total */
  mode = RUN_STRATEGY;
  clear_flags();
}

void Navigator::begin_return() {
  mode = RUN_RETURN;
  home_flood_stale = true;
  clear_flags();
}

bool Navigator::begin_speed_run(uint8_t x, uint8_t y, uint8_t heading) {
  if (!explored) return false;
  strategy.flood_dist_taken(); /* the DFS of a stopped run is over */
  speed_flood().flood(strategy.known_map, explored_goal_indices, true);
  home_flood_stale = true; /* the shared array no longer holds the home flood */
  if (speed_run_path(strategy.known_map, speed_flood().dist, x, y, heading, 0, 0) == 0) return false;
  mode = RUN_SPEED;
  clear_flags();
  return true;
}

void Navigator::reset_map() {
  strategy.known_map.reset();
  explored = false;
  strategy.flood_dist_taken();
  strategy.flood.flood(strategy.known_map, strategy.goal_cells, false);
}

uint8_t Navigator::phase() const {
  if (mode == RUN_STRATEGY) return pgm_read_byte(&STRATEGY_TO_RUN_PHASE[strategy.phase]);
  if (mode == RUN_RETURN) return RUN_PHASE_RETURN;
  if (mode == RUN_SPEED) return RUN_PHASE_SPEED_RUN;
  return RUN_PHASE_NONE;
}

uint8_t Navigator::step(uint8_t x, uint8_t y, uint8_t heading, uint8_t seen_mask, uint8_t walls_mask) {
  clear_flags();
  if (mode == RUN_STRATEGY) return strategy_step(x, y, heading, seen_mask, walls_mask);
  if (mode == RUN_RETURN) return return_step(x, y, heading, seen_mask, walls_mask);
  return DIRECTION_NONE;
}

uint8_t Navigator::strategy_step(uint8_t x, uint8_t y, uint8_t heading, uint8_t seen_mask, uint8_t walls_mask) {
  ContestStrategy &s = strategy;
  bool reached_before = s.reached_goal, proven_before = s.proven;
  uint8_t direction = s.step(x, y, heading, seen_mask, walls_mask);
  uint8_t phase_after = s.phase;
  if (s.algorithm == ALGORITHM_DFS && s.dfs.state == DFS_BACKTRACK_TURN) backtracked_now = true;
  if (s.reached_goal && !reached_before) {
    goal_reached_now = true;
    explored = true;
    explored_goal_indices = s.goal_cells;
  }
  if (s.proven && !proven_before) proven_length = shortest_known_path_cells();
  if (phase_after == PHASE_SPEED_RUN || phase_after == PHASE_DONE) {
    bool at_start = x == NAV_START_X && y == NAV_START_Y;
    if (s.reached_goal && at_start) {
      outcome = OUTCOME_FINISHED;
    } else {
      outcome = OUTCOME_FAILED;
      fail_reason = (s.algorithm == ALGORITHM_DFS && !s.reached_goal) ? FAIL_MAZE_EXHAUSTED : FAIL_NO_WAY_HOME;
    }
    return DIRECTION_NONE;
  }
  if (phase_after == PHASE_RETURN && !s.reached_goal) {
    outcome = OUTCOME_FAILED;
    fail_reason = FAIL_GOAL_UNREACHABLE;
    return DIRECTION_NONE;
  }
  if (direction == DIRECTION_NONE) {
    outcome = OUTCOME_FAILED;
    fail_reason = FAIL_GOAL_UNREACHABLE;
  }
  return direction;
}

uint8_t Navigator::return_step(uint8_t x, uint8_t y, uint8_t heading, uint8_t seen_mask, uint8_t walls_mask) {
  KnownMap &map = strategy.known_map;
  if (map.record_walls(x, y, seen_mask, walls_mask) & RECORD_NEW_WALL) home_flood_stale = true;
  if (x == NAV_START_X && y == NAV_START_Y) {
    outcome = OUTCOME_FINISHED;
    return DIRECTION_NONE;
  }
  if (home_flood_stale) {
    GoalArea start = {NAV_START_X, NAV_START_Y, 1, 1};
    strategy.flood_dist_taken(); /* a commanded return ends the strategy's run (and its DFS) */
    home_flood().flood(map, start, false);
    home_flood_stale = false;
  }
  uint8_t direction = choose_next_direction(map, home_flood().dist, x, y, heading, false);
  if (direction == DIRECTION_NONE) {
    outcome = OUTCOME_FAILED;
    fail_reason = FAIL_NO_WAY_HOME;
  }
  return direction;
}

uint8_t Navigator::next_speed_move(uint8_t x, uint8_t y, uint8_t heading, uint8_t *cells) {
  const KnownMap &map = strategy.known_map;
  const uint8_t *dist = strategy.flood.dist;
  *cells = 0;
  if (dist_at(dist, x, y) == 0) return DIRECTION_NONE;
  uint8_t direction = choose_next_direction(map, dist, x, y, heading, true);
  if (direction == DIRECTION_NONE) return DIRECTION_NONE;
  for (;;) {
    (*cells)++;
    x = (uint8_t)(x + dir_dx(direction));
    y = (uint8_t)(y + dir_dy(direction));
    if (dist_at(dist, x, y) == 0) break;
    if (choose_next_direction(map, dist, x, y, direction, true) != direction) break;
  }
  return direction;
}

int16_t Navigator::shortest_known_path_cells() {
  /* Python floods speed_flood (goal, unknown sides closed) here. The strategy's is_proven() has
   * just made that very flood in this step (same map, goal and mode) and kept the start's value;
   * flooding again would overwrite the shared array, which holds the strategy's newer flood
   * (its RETURN to the start) that the next steps still use. So: its value, and the flood counted. */
  speed_flood().flood_count++;
  uint8_t value = strategy.closed_cost;
  return value == UNREACHABLE_U8 ? -1 : value;
}
