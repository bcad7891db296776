/* strategy.cpp: search, explore until proven, return, speed run (see strategy.h). Each private
 * function mirrors the Python method of the same name with the leading underscore dropped
 * (_explore -> explore_step, _return -> return_step, _speed_run -> speed_run_step: `explore`
 * and `return` are taken). */
#include "strategy.h"

void ContestStrategy::init(uint8_t width_cells, uint8_t height_cells, uint8_t start_x_cell,
                           uint8_t start_y_cell, const GoalArea &goals, uint8_t algorithm_id,
                           bool explore_until_proven, uint8_t start_heading_dir, bool keep_map) {
  if (!keep_map) known_map.init(width_cells, height_cells);
  flood.init(flood_dist);
  start_x = start_x_cell;
  start_y = start_y_cell;
  start_heading = start_heading_dir;
  goal_cells = goals;
  algorithm = algorithm_id;
  explore = explore_until_proven;
  dfs_in_flood_dist = algorithm_id == ALGORITHM_DFS;
  if (dfs_in_flood_dist) dfs.init(&known_map, goal_cells, flood_dist);
  else dfs.init(&known_map, goal_cells, 0); /* never used (Python: dfs is None) */
  phase = PHASE_SEARCH;
  reached_goal = false;
  proven = false;
  closed_cost = UNREACHABLE_U8;
  for (uint8_t i = 0; i < 4; i++) flood_counts[i] = 0;
  flood_stale = true;
  explore_target = -1;
  speed_run_length = 0;
}

GoalArea ContestStrategy::single_cell(uint8_t coord) const {
  GoalArea area = {(uint8_t)(coord & 15), (uint8_t)(coord >> 4), 1, 1}; /* map_coord's inverse */
  return area;
}

uint8_t ContestStrategy::follow_flood(const GoalArea &targets, uint8_t x, uint8_t y, uint8_t heading,
                                      uint8_t phase_if_stuck) {
  if (flood_stale) {
    flood_to(targets, false);
    flood_stale = false;
  }
  uint8_t direction = choose_next_direction(known_map, flood.dist, x, y, heading, false);
  if (direction == DIRECTION_NONE) enter(phase_if_stuck);
  return direction;
}

uint8_t ContestStrategy::step(uint8_t x, uint8_t y, uint8_t heading, uint8_t seen_mask, uint8_t walls_mask) {
  uint8_t recorded = known_map.record_walls(x, y, seen_mask, walls_mask);
  if (recorded & RECORD_NEW_WALL) flood_stale = true;
  if ((recorded & RECORD_CHANGED) && phase == PHASE_EXPLORE) explore_target = -1;
  return next_direction(x, y, heading);
}

uint8_t ContestStrategy::next_direction(uint8_t x, uint8_t y, uint8_t heading) {
  for (;;) { /* a call may pass through several phases before it yields a move */
    uint8_t direction;
    if (phase == PHASE_SEARCH) direction = search(x, y, heading);
    else if (phase == PHASE_EXPLORE) direction = explore_step(x, y, heading);
    else if (phase == PHASE_RETURN) direction = return_step(x, y, heading);
    else if (phase == PHASE_SPEED_RUN) direction = speed_run_step(x, y, heading);
    else return DIRECTION_NONE;
    if (direction != DIRECTION_NONE) return direction;
  }
}

void ContestStrategy::flood_to(const GoalArea &targets, bool unknown_is_wall) {
  flood_dist_taken();
  flood.flood(known_map, targets, unknown_is_wall);
  flood_counts[phase < 3 ? phase : 3]++;
}

void ContestStrategy::enter(uint8_t new_phase) {
  phase = new_phase;
  flood_stale = true;
  explore_target = -1;
}

OUT_OF_LINE_THIS void ContestStrategy::after_goal() {
  reached_goal = true;
  enter(explore ? PHASE_EXPLORE : PHASE_RETURN);
}

OUT_OF_LINE_THIS uint8_t ContestStrategy::search(uint8_t x, uint8_t y, uint8_t heading) {
  if (algorithm == ALGORITHM_DFS) {
    uint8_t direction = dfs.next_direction(x, y, heading);
    if (dfs.reached_target) {
      after_goal();
      return explore ? DIRECTION_NONE : direction;
    }
    if (direction == DIRECTION_NONE) enter(PHASE_DONE); /* DFS exhausted the maze */
    return direction;
  }
  if (goal_cells.contains(x, y)) {
    after_goal();
    return DIRECTION_NONE;
  }
  return follow_flood(goal_cells, x, y, heading, PHASE_RETURN); /* stuck: known walls cut every way to the goal */
}

int16_t ContestStrategy::find_explore_target() {
  flood_to(goal_cells, false);
  uint8_t x = start_x, y = start_y, heading = start_heading;
  uint16_t cell_count = (uint16_t)known_map.width * known_map.height; /* Python: flood.cell_count */
  for (uint16_t i = 0; i < cell_count; i++) {
    if (!known_map.is_cell_known(x, y)) return map_coord(x, y);
    if (dist_at(flood.dist, x, y) == 0) return -1;
    heading = choose_next_direction(known_map, flood.dist, x, y, heading, false);
    if (heading == DIRECTION_NONE) return -1;
    x = (uint8_t)(x + dir_dx(heading));
    y = (uint8_t)(y + dir_dy(heading));
  }
  return -1;
}

bool ContestStrategy::is_proven() {
  flood_to(goal_cells, false);
  uint8_t open_cost = dist_at(flood.dist, start_x, start_y);
  flood_to(goal_cells, true);
  closed_cost = dist_at(flood.dist, start_x, start_y);
  return closed_cost == open_cost;
}

uint8_t ContestStrategy::explore_step(uint8_t x, uint8_t y, uint8_t heading) {
  if (explore_target < 0) {
    explore_target = find_explore_target();
    if (explore_target < 0) {
      proven = is_proven();
      enter(PHASE_RETURN);
      return DIRECTION_NONE;
    }
    if (explore_target == map_coord(x, y)) { /* the caller did not report every side */
      enter(PHASE_RETURN);
      return DIRECTION_NONE;
    }
    flood_stale = true;
  }
  if (explore_target == map_coord(x, y)) {
    explore_target = -1; /* arrived (the cell is now known): choose the next target */
    return DIRECTION_NONE;
  }
  /* stuck: cannot happen on a consistent map */
  return follow_flood(single_cell((uint8_t)explore_target), x, y, heading, PHASE_RETURN);
}

uint8_t ContestStrategy::return_step(uint8_t x, uint8_t y, uint8_t heading) {
  if (x == start_x && y == start_y) {
    begin_speed_run();
    return DIRECTION_NONE;
  }
  if (algorithm == ALGORITHM_DFS && !explore && dfs.state != DFS_DONE)
    return dfs.next_direction(x, y, heading);
  GoalArea start = {start_x, start_y, 1, 1};
  return follow_flood(start, x, y, heading, PHASE_DONE);
}

void ContestStrategy::begin_speed_run() {
  if (!reached_goal) {
    enter(PHASE_DONE);
    return;
  }
  enter(PHASE_SPEED_RUN);
  if (explore) flood_to(goal_cells, true);
  else proven = is_proven(); /* without exploration the known path may still be the shortest */
  flood_stale = false;
  speed_run_length = speed_run_path(known_map, flood.dist, start_x, start_y, start_heading, 0, 0);
}

uint8_t ContestStrategy::speed_run_step(uint8_t x, uint8_t y, uint8_t heading) {
  if (dist_at(flood.dist, x, y) == 0) {
    enter(PHASE_DONE);
    return DIRECTION_NONE;
  }
  uint8_t direction = choose_next_direction(known_map, flood.dist, x, y, heading, true);
  if (direction == DIRECTION_NONE) enter(PHASE_DONE);
  return direction;
}
