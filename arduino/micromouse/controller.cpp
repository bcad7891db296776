/* controller.cpp: the six-state machine (see controller.h and docs/CONTROLLER.md). */
#include "controller.h"
#include "config.h"
#include "params.h"
#include "protocol_generated.h"

uint8_t run_phase_of(uint8_t strategy_phase) {
  switch (strategy_phase) {
    case PHASE_SEARCH: return RUN_PHASE_SEARCH;
    case PHASE_EXPLORE: return RUN_PHASE_EXPLORE;
    case PHASE_RETURN: return RUN_PHASE_RETURN;
    case PHASE_SPEED_RUN: return RUN_PHASE_SPEED_RUN;
    default: return RUN_PHASE_FINISHED;
  }
}

static void brake_frame(ActuatorFrame &out) {
  out.pwm_left = out.pwm_right = 0;
  out.mode_left = out.mode_right = MOTOR_MODE_SHORT_BRAKE;
}

void Controller::load_maze_params() {
  uint8_t width = (uint8_t)param_value(PARAM_MAZE_WIDTH);
  uint8_t height = (uint8_t)param_value(PARAM_MAZE_HEIGHT);
  GoalArea goal = {(uint8_t)param_value(PARAM_GOAL_X), (uint8_t)param_value(PARAM_GOAL_Y),
                   (uint8_t)param_value(PARAM_GOAL_WIDTH), (uint8_t)param_value(PARAM_GOAL_HEIGHT)};
  strategy.init(width, height, START_CELL_X, START_CELL_Y, goal, ALGORITHM_FLOODFILL,
                param_value(PARAM_EXPLORE_UNTIL_PROVEN) != 0.0f, START_HEADING);
}

void Controller::init() {
  state = ROBOT_STATE_IDLE;
  phase = RUN_PHASE_NONE;
  cell_x = START_CELL_X;
  cell_y = START_CELL_Y;
  heading = START_HEADING;
  estop_latched = false;
  wall_flags = 0;
  load_maze_params();
  motion.reset();
  odometry.init();
  odometry.reset((cell_x + 0.5f) * CELL_MM, (cell_y + 0.5f) * CELL_MM, 1.5707963f);
  walls.reset();
  last_sensors = SensorFrame();
  run_start_ms = 0;
  moves = turns = floods_at_start = 0;
  next_action = ACTION_NONE;
  target_direction = heading;
  forward_cells = 0;
  cells_reported = 0;
  plan_pending = false;
  stop_at_start = false;
  wall_update_cell = -1;
  event_head = event_count = 0;
  events_dropped = 0;
}

void Controller::report(uint8_t kind, uint16_t count) {
  if (event_count >= EVENT_QUEUE_LENGTH) {
    events_dropped++;
    return;
  }
  QueuedEvent &e = events[(uint8_t)((event_head + event_count) % EVENT_QUEUE_LENGTH)];
  e.kind = kind;
  e.phase = phase;
  e.cell_x = cell_x;
  e.cell_y = cell_y;
  e.heading = heading;
  e.count = count;
  e.time_ms = last_sensors.time_ms;
  event_count++;
}

bool Controller::pop_event(QueuedEvent *out) {
  if (!event_count) return false;
  *out = events[event_head];
  event_head = (uint8_t)((event_head + 1) % EVENT_QUEUE_LENGTH);
  event_count--;
  return true;
}

bool Controller::run_active() const {
  return phase == RUN_PHASE_SEARCH || phase == RUN_PHASE_EXPLORE || phase == RUN_PHASE_RETURN ||
         phase == RUN_PHASE_SPEED_RUN;
}

void Controller::brake_now() {
  motion.brake_init();
  next_action = ACTION_NONE;
  plan_pending = false;
}

void Controller::begin_run(uint8_t new_phase) {
  estop_latched = false;
  run_start_ms = last_sensors.time_ms;
  moves = turns = 0;
  floods_at_start = strategy.flood.flood_count;
  next_action = ACTION_NONE;
  stop_at_start = false;
  motion.reset();
  walls.reset(); /* the first SENSE_UPDATE averages readings of this run only */
  state = ROBOT_STATE_SENSE_UPDATE;
  plan_pending = true;
  if (phase != new_phase) {
    phase = new_phase;
    report(EVENT_KIND_PHASE_CHANGED, 0);
  }
}

void Controller::finish_run(bool failed, uint16_t reason) {
  brake_now();
  bool at_goal = strategy.goal_cells.contains(cell_x, cell_y);
  state = at_goal && !failed ? ROBOT_STATE_REACHED_GOAL : ROBOT_STATE_IDLE;
  if (phase != RUN_PHASE_FINISHED) {
    phase = RUN_PHASE_FINISHED;
    report(EVENT_KIND_PHASE_CHANGED, 0);
  }
  if (failed) report(EVENT_KIND_RUN_FAILED, reason);
  report(EVENT_KIND_RUN_FINISHED, moves);
}

uint8_t Controller::start_explore(uint8_t algorithm, uint8_t target_x, uint8_t target_y,
                                  int16_t *detail) {
  *detail = -1;
  if (run_active()) return RESULT_BUSY;
  if (algorithm > ALGORITHM_DFS) { *detail = 1; return RESULT_OUT_OF_RANGE; }
  uint8_t width = (uint8_t)param_value(PARAM_MAZE_WIDTH);
  uint8_t height = (uint8_t)param_value(PARAM_MAZE_HEIGHT);
  GoalArea goal;
  if (target_x == 255 && target_y == 255) {
    goal.x = (uint8_t)param_value(PARAM_GOAL_X);
    goal.y = (uint8_t)param_value(PARAM_GOAL_Y);
    goal.width = (uint8_t)param_value(PARAM_GOAL_WIDTH);
    goal.height = (uint8_t)param_value(PARAM_GOAL_HEIGHT);
    if (goal.x + goal.width > width) { *detail = 2; return RESULT_OUT_OF_RANGE; }
    if (goal.y + goal.height > height) { *detail = 3; return RESULT_OUT_OF_RANGE; }
  } else {
    if (target_x >= width) { *detail = 2; return RESULT_OUT_OF_RANGE; }
    if (target_y >= height) { *detail = 3; return RESULT_OUT_OF_RANGE; }
    goal.x = target_x;
    goal.y = target_y;
    goal.width = goal.height = 1;
  }
  if (cell_x >= width || cell_y >= height) { *detail = 2; return RESULT_BAD_STATE; }
  /* A new run keeps nothing of the last one (RESET_MAZE is implied): the Python controller
   * builds a new ContestStrategy per run. */
  strategy.init(width, height, START_CELL_X, START_CELL_Y, goal, algorithm,
                param_value(PARAM_EXPLORE_UNTIL_PROVEN) != 0.0f, START_HEADING);
  strategy.start_x = cell_x;
  strategy.start_y = cell_y;
  strategy.start_heading = heading;
  begin_run(RUN_PHASE_SEARCH);
  return RESULT_OK;
}

uint8_t Controller::stop() {
  brake_now();
  estop_latched = false;
  state = ROBOT_STATE_IDLE;
  if (phase != RUN_PHASE_NONE && phase != RUN_PHASE_FINISHED) {
    phase = RUN_PHASE_NONE;
    report(EVENT_KIND_PHASE_CHANGED, 0);
  }
  return RESULT_OK;
}

uint8_t Controller::estop() {
  brake_now();
  estop_latched = true;
  state = ROBOT_STATE_IDLE;
  if (phase != RUN_PHASE_ESTOPPED) {
    phase = RUN_PHASE_ESTOPPED;
    report(EVENT_KIND_ESTOP, 0);
  }
  return RESULT_OK;
}

void Controller::failsafe() {
  bool was_latched = phase == RUN_PHASE_ESTOPPED;
  estop();
  if (!was_latched) report(EVENT_KIND_FAILSAFE, 0);
}

uint8_t Controller::return_to_start() {
  if (estop_latched) return RESULT_BAD_STATE;
  if (run_active()) return RESULT_BUSY;
  if (cell_x == strategy.start_x && cell_y == strategy.start_y) return RESULT_OK;
  strategy.enter(PHASE_RETURN);
  begin_run(RUN_PHASE_RETURN);
  stop_at_start = true;
  return RESULT_OK;
}

uint8_t Controller::speed_run() {
  if (estop_latched) return RESULT_BAD_STATE;
  if (run_active()) return RESULT_BUSY;
  if (!strategy.reached_goal) return RESULT_BAD_STATE;
  if (cell_x != strategy.start_x || cell_y != strategy.start_y) return RESULT_BAD_STATE;
  strategy.begin_speed_run();
  if (strategy.phase != PHASE_SPEED_RUN || strategy.speed_run_length == 0) return RESULT_FAILED;
  begin_run(RUN_PHASE_SPEED_RUN);
  return RESULT_OK;
}

uint8_t Controller::reset_maze() {
  if (run_active()) return RESULT_BUSY;
  load_maze_params();
  return RESULT_OK;
}

uint8_t Controller::set_pose(uint8_t x, uint8_t y, uint8_t new_heading, int16_t *detail) {
  *detail = -1;
  if (run_active()) return RESULT_BUSY;
  if (x >= (uint8_t)param_value(PARAM_MAZE_WIDTH)) { *detail = 1; return RESULT_OUT_OF_RANGE; }
  if (y >= (uint8_t)param_value(PARAM_MAZE_HEIGHT)) { *detail = 2; return RESULT_OUT_OF_RANGE; }
  if (new_heading > 3) { *detail = 3; return RESULT_OUT_OF_RANGE; }
  cell_x = x;
  cell_y = y;
  heading = new_heading;
  /* N = pi/2, E = 0, S = -pi/2, W = pi (theta 0 = East, counter-clockwise) */
  float theta_rad = new_heading == 3 ? 3.1415927f : 1.5707963f * (float)(1 - (int8_t)new_heading);
  odometry.reset((x + 0.5f) * CELL_MM, (y + 0.5f) * CELL_MM, theta_rad);
  return RESULT_OK;
}

/* Speed run: how many cells the straight ahead lasts (the first one included). */
uint8_t Controller::merged_straight_cells() const {
  const KnownMap &map = strategy.known_map;
  uint8_t x = cell_x, y = cell_y, n = 0;
  for (;;) {
    uint8_t d = choose_next_direction(map, strategy.flood.dist, x, y, target_direction, true);
    if (d != target_direction || n == 255) break;
    n++;
    x = (uint8_t)(x + dir_dx(d));
    y = (uint8_t)(y + dir_dy(d));
    if (strategy.flood.dist[(uint16_t)y * map.width + x] == 0) break;
  }
  return n ? n : 1;
}

void Controller::start_action(const SensorFrame &now) {
  if (next_action == ACTION_ALIGN) {
    motion.align_init(now);
    state = ROBOT_STATE_ALIGN_FRONT;
    next_action = ACTION_TURN;
  } else if (next_action == ACTION_TURN) {
    uint8_t relative = (uint8_t)((target_direction - heading) & 3);
    motion.turn_init(relative == 3 ? -1 : (int8_t)relative, now);
    state = ROBOT_STATE_EXECUTE_TURN;
    next_action = ACTION_FORWARD;
  } else if (next_action == ACTION_FORWARD) {
    uint8_t max_pwm = (uint8_t)param_value(phase == RUN_PHASE_SPEED_RUN ? PARAM_SPEEDRUN_MAX_PWM
                                                                        : PARAM_PROFILE_MAX_PWM);
    motion.forward_init(forward_cells, max_pwm, now);
    cells_reported = 0;
    state = ROBOT_STATE_EXECUTE_FORWARD;
    next_action = ACTION_NONE;
  }
}

void Controller::tick(const SensorFrame &sensors, ActuatorFrame &out) {
  last_sensors = sensors;
  odometry.update(sensors.encoder_left, sensors.encoder_right,
                  (uint16_t)param_value(PARAM_CONTROL_PERIOD_MS), motion.geometry.mm_per_count,
                  motion.geometry.wheel_base_mm);
  wall_flags = walls.update(sensors.ir_raw);
  uint16_t period_ms = (uint16_t)param_value(PARAM_CONTROL_PERIOD_MS);
  switch (state) {
    case ROBOT_STATE_ALIGN_FRONT:
    case ROBOT_STATE_EXECUTE_TURN:
    case ROBOT_STATE_EXECUTE_FORWARD:
      motion.update(sensors, odometry, walls, period_ms, out);
      if (state == ROBOT_STATE_EXECUTE_FORWARD && forward_cells > 1) {
        /* each cell centre passed on a multi-cell straight: CELL_ENTERED */
        while (cells_reported + 1 < forward_cells &&
               motion.travelled_counts >= motion.geometry.cell_counts * (cells_reported + 1)) {
          cells_reported++;
          cell_x = (uint8_t)(cell_x + dir_dx(heading));
          cell_y = (uint8_t)(cell_y + dir_dy(heading));
          moves++;
          report(EVENT_KIND_CELL_ENTERED, moves);
        }
      }
      if (motion.is_done()) {
        if (state == ROBOT_STATE_EXECUTE_TURN) {
          heading = target_direction;
          start_action(sensors);
        } else if (state == ROBOT_STATE_ALIGN_FRONT) {
          start_action(sensors);
        } else {
          while (cells_reported < forward_cells) {
            cells_reported++;
            cell_x = (uint8_t)(cell_x + dir_dx(heading));
            cell_y = (uint8_t)(cell_y + dir_dy(heading));
            moves++;
            report(EVENT_KIND_CELL_ENTERED, moves);
          }
          state = ROBOT_STATE_SENSE_UPDATE;
          plan_pending = true;
        }
      }
      break;
    case ROBOT_STATE_REACHED_GOAL:
      brake_frame(out);
      if (next_action != ACTION_NONE) start_action(sensors); /* one tick at the goal, then on */
      break;
    case ROBOT_STATE_SENSE_UPDATE:
      brake_frame(out);
      plan_pending = true;
      break;
    default: /* IDLE */
      if (motion.kind == MOTION_BRAKE && !motion.is_done()) motion.update(sensors, odometry, walls, period_ms, out);
      else brake_frame(out);
      break;
  }
  if (estop_latched) brake_frame(out);
}

void Controller::sync_phase() {
  uint8_t reported = run_phase_of(strategy.phase);
  if (reported != phase && reported != RUN_PHASE_FINISHED) {
    if (phase == RUN_PHASE_RETURN && cell_x == strategy.start_x && cell_y == strategy.start_y)
      report(EVENT_KIND_START_REACHED, moves);
    phase = reported;
    report(EVENT_KIND_PHASE_CHANGED, 0);
  }
}

void Controller::plan() {
  plan_pending = false;
  if (state != ROBOT_STATE_SENSE_UPDATE || !run_active()) return;
  bool was_reached = strategy.reached_goal;
  bool was_proven = strategy.proven;
  uint8_t phase_before = strategy.phase;
  uint8_t direction;
  if (strategy.phase == PHASE_SPEED_RUN) {
    direction = strategy.next_direction(cell_x, cell_y, heading); /* senses nothing new */
  } else {
    uint8_t sensed = walls.sensed_walls();
    uint8_t walls_mask = 0;
    if (sensed & WALL_LEFT) walls_mask |= wall_bit(turn_left(heading));
    if (sensed & WALL_FRONT) walls_mask |= wall_bit(heading);
    if (sensed & WALL_RIGHT) walls_mask |= wall_bit(turn_right(heading));
    uint16_t index = (uint16_t)cell_y * strategy.width + cell_x;
    uint8_t before = strategy.known_map.cells[index];
    direction = strategy.step(cell_x, cell_y, heading, sensed_sides_mask(heading), walls_mask);
    if (strategy.known_map.cells[index] != before) wall_update_cell = (int16_t)index;
    if (sensed == (WALL_LEFT | WALL_FRONT | WALL_RIGHT) &&
        !(cell_x == strategy.start_x && cell_y == strategy.start_y))
      report(EVENT_KIND_DEAD_END, moves);
    if (strategy.algorithm == ALGORITHM_DFS && strategy.dfs.state == DFS_BACKTRACK_TURN &&
        phase_before == PHASE_SEARCH)
      report(EVENT_KIND_BACKTRACK, moves);
  }
  if (strategy.reached_goal && !was_reached) report(EVENT_KIND_GOAL_REACHED, moves);
  if (strategy.proven && !was_proven) {
    uint16_t start = (uint16_t)strategy.start_y * strategy.width + strategy.start_x;
    report(EVENT_KIND_PATH_PROVEN, strategy.flood.dist[start]);
  }
  bool left_return_at_start = phase_before == PHASE_RETURN && strategy.phase != PHASE_RETURN &&
                              cell_x == strategy.start_x && cell_y == strategy.start_y;
  sync_phase();
  if (left_return_at_start && stop_at_start) {
    report(EVENT_KIND_START_REACHED, moves);
    stop_at_start = false;
    finish_run(false, 0);
    state = ROBOT_STATE_IDLE;
    return;
  }
  if (direction == DIRECTION_NONE) {
    bool failed = !strategy.reached_goal;
    uint16_t reason = (strategy.algorithm == ALGORITHM_DFS && strategy.dfs.state == DFS_FAILED)
                          ? RUN_FAILED_EXHAUSTED : RUN_FAILED_UNREACHABLE;
    finish_run(failed, reason);
    return;
  }
  target_direction = direction;
  uint8_t relative = (uint8_t)((direction - heading) & 3);
  forward_cells = strategy.phase == PHASE_SPEED_RUN ? merged_straight_cells() : 1;
  if (relative == 0) next_action = ACTION_FORWARD;
  else {
    turns++;
    next_action = (walls.sensed_walls() & WALL_FRONT) ? ACTION_ALIGN : ACTION_TURN;
    if (strategy.phase == PHASE_SPEED_RUN) next_action = ACTION_TURN;
  }
  if (strategy.reached_goal && !was_reached) {
    state = ROBOT_STATE_REACHED_GOAL; /* one tick at the goal; the next tick starts the action */
    return;
  }
  start_action(last_sensors);
}
