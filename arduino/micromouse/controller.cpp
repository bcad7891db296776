/* controller.cpp: the six-state machine (see controller.h; each method is the Python method of
 * the same name without the leading underscore). */
#include "controller.h"
#include "config.h"
#include <stddef.h>
#include <string.h>
#include "params.h"
#include "protocol_generated.h"

#define ALL_SIDE_WALLS (WALL_FLAG_LEFT | WALL_FLAG_FRONT | WALL_FLAG_RIGHT)

/* Python's HEADING_THETA_Q32 (N, E, S, W: a quarter turn, 0, three quarters, a half). */
static uint32_t heading_theta_q32(uint8_t h) {
  static_assert(QUARTER_TURN_Q32 == 1UL << 30, "a heading is h quarter turns clockwise from North");
  return (uint32_t)((1 - (int8_t)h) & 3) << 30; /* N = 1, E = 0, S = 3, W = 2 quarter turns CCW */
}

GoalArea goal_cells_from_params(uint8_t maze_width, uint8_t maze_height) {
  /* goal_x, goal_y, goal_width, goal_height are consecutive parameters, in GoalArea's order: one
   * load in a loop instead of four */
  static_assert(PARAM_GOAL_Y == PARAM_GOAL_X + 1 && PARAM_GOAL_WIDTH == PARAM_GOAL_X + 2 &&
                PARAM_GOAL_HEIGHT == PARAM_GOAL_X + 3, "the goal parameters are not consecutive");
  uint8_t fields[4];
  for (uint8_t i = 0; i < 4; i++) fields[i] = (uint8_t)param_whole((uint8_t)(PARAM_GOAL_X + i)); /* U8 */
  GoalArea goal = {fields[0], fields[1], fields[2], fields[3]};
  if (goal.x >= maze_width || goal.y >= maze_height) {
    goal.width = goal.height = 0;
    return goal;
  }
  if (goal.x + goal.width > maze_width) goal.width = (uint8_t)(maze_width - goal.x);
  if (goal.y + goal.height > maze_height) goal.height = (uint8_t)(maze_height - goal.y);
  return goal;
}

void Controller::mark_visited(uint8_t x, uint8_t y) {
  uint16_t index = (uint16_t)y * width + x;
  visited[index >> 3] |= (uint8_t)(1u << (index & 7));
}

/* (x + 0.5) * CELL_MM = (2x + 1) * CELL_MM / 2 mm, in Q16 */
static_assert(CELL_MM % 2 == 0, "cell_centre_q16 needs an even CELL_MM in mm");
static int32_t cell_centre_q16(uint8_t index) {
  return (int32_t)((2 * (int16_t)index + 1) * (int16_t)(CELL_MM / 2)) << POSE_FRAC_BITS;
}

void Controller::cell_centre_pose(uint8_t x, uint8_t y, uint8_t h) {
  odometry.reset(cell_centre_q16(x), cell_centre_q16(y), heading_theta_q32(h & 3));
}

void Controller::init() {
  /* Python builds a new controller: every field whose initial value there is 0 or False is
   * zero bits here, so one clear sets them all; the members' own inits and
   * the non-zero fields follow. The odometry and the wall sensor are all zeros in Python's
   * constructors too (Odometry.init and WallSensor.reset would store the same zeros again). */
  memset(this, 0, sizeof *this);
  /* maze_width, maze_height, goal_*, control_period_ms and explore_until_proven are U8
   * parameters: param_whole is their value */
  width = (uint8_t)param_whole(PARAM_MAZE_WIDTH);
  height = (uint8_t)param_whole(PARAM_MAZE_HEIGHT);
  GoalArea goal_cells = goal_cells_from_params(width, height);
  geometry.load();
  motion.init();
  navigator.init(width, height, goal_cells);
  /* state IDLE, phase RUN_PHASE_NONE, the start cell (0, 0) facing North: all zero */
  mark_visited(cell_x, cell_y);
  references_stale = true;
  pending_direction = DIRECTION_NONE;
  theta_reset_heading = -1;
  wall_update_cell = -1;
  cell_centre_pose(cell_x, cell_y, heading);
}

/* ---- the control tick ---- */

static_assert(offsetof(Motion, pwm_right) == offsetof(Motion, pwm_left) + offsetof(ActuatorFrame, pwm_right) &&
              offsetof(Motion, mode_left) == offsetof(Motion, pwm_left) + offsetof(ActuatorFrame, mode_left) &&
              offsetof(Motion, mode_right) == offsetof(Motion, pwm_left) + offsetof(ActuatorFrame, mode_right) &&
              sizeof(ActuatorFrame) == 6, "Motion's outputs are not laid out as an ActuatorFrame");

void Controller::tick(const SensorFrame &sensors, ActuatorFrame &out) {
  int32_t dt = ticked ? (int32_t)(sensors.time_ms - time_ms) : 0;
  /* control_period_ms only when it is the answer: the first tick, or dt <= 0 */
  uint16_t dt_ms = dt <= 0 ? param_whole(PARAM_CONTROL_PERIOD_MS) : (dt > 65535 ? 65535 : (uint16_t)dt);
  time_ms = sensors.time_ms;
  ticked = true;
  int32_t left = sensors.encoder_left, right = sensors.encoder_right; /* Python's encoder_left/right */
  if (references_stale) {
    motion.set_references(left, right);
    references_stale = false;
  }
  odometry.update_counts(left, right); /* the pose: after_tick() */
  pose_pending = true;
  pose_dt_ms = dt_ms;
  pose_mm_per_count_q16 = geometry.mm_per_count_q16;
  pose_turn_per_count_q32 = geometry.turn_per_count_q32;
  walls.update(sensors.ir_raw);
  if (estop_latched) motion.output_brake();
  else run_state_machine(left, right, dt_ms);
  /* motion's outputs are an ActuatorFrame's fields in its order: one 6-byte copy */
  memcpy(&out, &motion.pwm_left, sizeof out);
}

/* OUT_OF_LINE_THIS here, in plan() and in start_turn(): the controller's fields through this
 * (config.h; -150 B together, measured) */
OUT_OF_LINE_THIS void Controller::after_tick() {
  if (!pose_pending) return;
  pose_pending = false;
  odometry.update_pose(pose_dt_ms, pose_mm_per_count_q16, pose_turn_per_count_q32);
  if (theta_reset_heading >= 0) { /* _motion_finished after ALIGN_FRONT: square to a real wall */
    odometry.theta_q32 = heading_theta_q32((uint8_t)theta_reset_heading);
    theta_reset_heading = -1;
  }
}

void Controller::run_state_machine(int32_t left, int32_t right, uint16_t dt_ms) {
  if (state == STATE_IDLE) {
    motion.output_brake();
  } else if (state == STATE_SENSE_UPDATE || state == STATE_REACHED_GOAL) {
    motion.output_brake();
    plan_pending = true; /* _sense_update / _reached_goal: plan() */
  } else {
    motion.update(left, right, odometry.delta_left_counts, odometry.delta_right_counts, dt_ms, walls);
    if (state == STATE_EXECUTE_FORWARD) track_cells();
    if (motion.is_done()) motion_finished();
  }
}

OUT_OF_LINE_THIS void Controller::plan() {
  plan_pending = false;
  after_tick(); /* the pose of this tick first, with the geometry it was measured with */
  if (state == STATE_SENSE_UPDATE) sense_update();
  else if (state == STATE_REACHED_GOAL) reached_goal();
}

/* ---- SENSE_UPDATE: at a cell centre, robot stopped ---- */

void Controller::sense_update() {
  Navigator &nav = navigator;
  if (nav.mode == RUN_NONE) {
    state = STATE_IDLE;
    return;
  }
  if (nav.mode == RUN_SPEED) {
    uint8_t cells;
    uint8_t direction = nav.next_speed_move(cell_x, cell_y, heading, &cells);
    if (direction == DIRECTION_NONE) {
      finish_at_goal = true;
      emit(EVENT_KIND_GOAL_REACHED, run_moves, run_duration_ms());
      state = STATE_REACHED_GOAL;
      return;
    }
    dispatch(direction, cells, walls.front_wall_seen());
    return;
  }
  if (return_requested && nav.mode == RUN_STRATEGY) {
    return_requested = false;
    nav.begin_return();
    set_phase(RUN_PHASE_RETURN);
  }
  uint8_t sensed = walls.sensed_walls();
  uint8_t seen_mask = sensed_sides_mask(heading);
  uint8_t walls_mask = 0;
  if (sensed & WALL_FLAG_LEFT) walls_mask |= wall_bit(turn_left(heading));
  if (sensed & WALL_FLAG_FRONT) walls_mask |= wall_bit(heading);
  if (sensed & WALL_FLAG_RIGHT) walls_mask |= wall_bit(turn_right(heading));
  uint8_t x = cell_x, y = cell_y;
  const KnownMap &map = nav.known_map();
  uint8_t before[5]; /* _neighbourhood_bytes */
  for (uint8_t k = 0; k < 5; k++) {
    int16_t coord = neighbourhood_coord(x, y, k);
    if (coord >= 0) before[k] = map.cell_byte((uint8_t)coord);
  }
  uint8_t phase_before = phase;
  uint8_t direction = nav.step(x, y, heading, seen_mask, walls_mask);
  uint8_t changed = 0; /* _report_wall_updates */
  for (uint8_t k = 0; k < 5; k++) {
    int16_t coord = neighbourhood_coord(x, y, k);
    if (coord >= 0 && map.cell_byte((uint8_t)coord) != before[k]) changed |= (uint8_t)(1u << k);
  }
  if (changed) {
    wall_update_cell = (int16_t)((uint16_t)y * width + x);
    wall_update_mask = changed;
  }
  if ((sensed & ALL_SIDE_WALLS) == ALL_SIDE_WALLS &&
      (phase_before == RUN_PHASE_SEARCH || phase_before == RUN_PHASE_EXPLORE))
    emit(EVENT_KIND_DEAD_END, run_moves, 0);
  if (nav.backtracked_now) emit(EVENT_KIND_BACKTRACK, run_moves, 0);
  if (nav.goal_reached_now) emit(EVENT_KIND_GOAL_REACHED, run_moves, run_duration_ms());
  uint8_t new_phase = nav.phase();
  if (nav.outcome == OUTCOME_CONTINUE && new_phase != phase) set_phase(new_phase);
  if (nav.proven_length >= 0) emit(EVENT_KIND_PATH_PROVEN, (uint16_t)nav.proven_length, 0);
  if (nav.outcome == OUTCOME_FINISHED) {
    emit(EVENT_KIND_START_REACHED, run_moves, run_duration_ms());
    finish_run();
    return;
  }
  if (nav.outcome != OUTCOME_CONTINUE) {
    fail_run(nav.fail_reason);
    return;
  }
  if (walls_mask & wall_bit(direction)) {
    fail_run(FAIL_LOST); /* the planner's map disagrees with what is sensed now */
    return;
  }
  if (nav.goal_reached_now) {
    pending_direction = direction;
    state = STATE_REACHED_GOAL;
    return;
  }
  dispatch(direction, 1, sensed & WALL_FLAG_FRONT);
}

int16_t Controller::neighbourhood_coord(uint8_t x, uint8_t y, uint8_t k) const {
  int16_t nx = x, ny = y;
  if (k > 0) {
    nx += dir_dx((uint8_t)(k - 1));
    ny += dir_dy((uint8_t)(k - 1));
    if (!navigator.known_map().in_bounds(nx, ny)) return -1;
  }
  return map_coord((uint8_t)nx, (uint8_t)ny);
}

void Controller::reached_goal() {
  if (finish_at_goal) {
    finish_at_goal = false;
    finish_run();
    return;
  }
  dispatch(pending_direction, 1, walls.front_wall_seen());
}

void Controller::dispatch(uint8_t direction, uint8_t cells, bool front_wall) {
  pending_cells = cells;
  uint8_t delta = (uint8_t)((direction - heading) & 3);
  if (delta == 0) {
    start_forward();
    return;
  }
  pending_turn = delta == 1 ? 1 : (delta == 3 ? -1 : 2);
  if (front_wall) {
    motion.align_init(odometry.encoder_left, odometry.encoder_right);
    state = STATE_ALIGN_FRONT;
  } else {
    start_turn();
  }
}

OUT_OF_LINE_THIS void Controller::start_turn() {
  geometry.load();
  motion.turn_init(pending_turn, odometry.encoder_left, odometry.encoder_right, geometry);
  state = STATE_EXECUTE_TURN;
}

void Controller::start_forward() {
  geometry.load();
  uint8_t max_pwm = (uint8_t)param_whole(navigator.mode == RUN_SPEED ? PARAM_SPEEDRUN_MAX_PWM : PARAM_PROFILE_MAX_PWM);
  motion.forward_init(pending_cells, max_pwm, odometry.encoder_left, odometry.encoder_right, geometry);
  cells_entered = 0;
  state = STATE_EXECUTE_FORWARD;
}

void Controller::track_cells() {
  int32_t cell_counts_q4 = geometry.cell_counts_q4;
  while (cells_entered < pending_cells) {
    uint8_t remaining_cells = (uint8_t)(pending_cells - cells_entered);
    /* the cell boundary: half a cell before the centre of the cell still ahead */
    int32_t boundary_q4 = motion.target_q4 - (((2 * (int32_t)remaining_cells - 1) * cell_counts_q4) >> 1);
    if (motion.progress_q4 < boundary_q4 && !motion.is_done()) return;
    enter_next_cell();
  }
}

/* min(max(index + step, 0), size - 1): one out-of-line copy for both coordinates */
static __attribute__((noinline)) uint8_t clamped_step(uint8_t index, int8_t step, uint8_t size) {
  int16_t moved = (int16_t)index + step;
  if (moved < 0) return 0;
  if (moved >= size) return (uint8_t)(size - 1);
  return (uint8_t)moved;
}

void Controller::enter_next_cell() {
  cells_entered++;
  cell_x = clamped_step(cell_x, dir_dx(heading), width);
  cell_y = clamped_step(cell_y, dir_dy(heading), height);
  mark_visited(cell_x, cell_y);
  run_moves++;
  emit(EVENT_KIND_CELL_ENTERED, run_moves, 0);
}

void Controller::motion_finished() {
  if (motion.stalled) {
    fail_run(FAIL_STUCK);
    return;
  }
  if (state == STATE_ALIGN_FRONT) {
    theta_reset_heading = (int8_t)heading; /* applied after this tick's pose update */
    start_turn();
  } else if (state == STATE_EXECUTE_TURN) {
    heading = (uint8_t)((heading + pending_turn) & 3);
    run_turns++;
    if (pending_cells > 0) start_forward();
    else state = STATE_SENSE_UPDATE;
  } else {
    state = STATE_SENSE_UPDATE;
  }
}

/* ---- runs ---- */

void Controller::begin_run(uint8_t new_phase) {
  estop_latched = false;
  return_requested = finish_at_goal = false;
  run_start_ms = time_ms;
  run_moves = run_turns = 0;
  run_floods_start = navigator.flood_count();
  references_stale = true; /* the robot stands square in a cell centre */
  motion.kind = MOTION_NONE;
  state = STATE_SENSE_UPDATE;
  if (recentre != RECENTRE_NONE) start_recentre(); /* it does not: move there first */
  set_phase(new_phase);
}

/* A stop or an emergency stop in the middle of a move left the robot off the centre of the cell
 * held, or between two headings: how the next run gets back there (issue 20, defect 5). */
OUT_OF_LINE_THIS void Controller::note_interrupted_move() {
  if (!motion.is_active()) return;
  if (state == STATE_EXECUTE_FORWARD) {
    /* the cells still ahead come off the distance reference: the centre of the cell held */
    int32_t cells_ahead = (int32_t)pending_cells - cells_entered;
    motion.distance_reference_q4 = wrap_sub(motion.distance_reference_q4, cells_ahead * geometry.cell_counts_q4);
    recentre = RECENTRE_FORWARD;
  } else if (state == STATE_EXECUTE_TURN) {
    if (2 * motion.progress_q4 >= motion.target_q4) { /* mostly turned: finish it */
      heading = (uint8_t)((heading + pending_turn) & 3);
    } else { /* undo it: the reference goes back to the heading held */
      motion.heading_reference_q4 =
          wrap_sub(motion.heading_reference_q4, 2 * (int32_t)pending_turn * geometry.quarter_turn_counts_q4);
    }
    recentre = RECENTRE_TURN;
  }
}

/* The first move of a run after an interrupted one, from the references kept. */
OUT_OF_LINE_THIS void Controller::start_recentre() {
  references_stale = false;
  pending_cells = cells_entered = 0;
  pending_turn = 0;
  if (recentre == RECENTRE_FORWARD) {
    motion.recentre_init(odometry.encoder_left, odometry.encoder_right);
    state = STATE_EXECUTE_FORWARD;
  } else {
    motion.square_to_reference_init(odometry.encoder_left, odometry.encoder_right);
    state = STATE_EXECUTE_TURN;
  }
  recentre = RECENTRE_NONE;
}

void Controller::finish_run() {
  emit(EVENT_KIND_RUN_FINISHED, run_moves, run_duration_ms());
  end_run(RUN_PHASE_FINISHED);
}

void Controller::fail_run(uint8_t reason) {
  emit(EVENT_KIND_RUN_FAILED, reason, run_duration_ms());
  end_run(RUN_PHASE_FINISHED);
}

void Controller::end_run(uint8_t new_phase) {
  navigator.end_run();
  motion.kind = MOTION_NONE;
  motion.output_brake();
  state = STATE_IDLE;
  return_requested = false;
  set_phase(new_phase);
}

/* ---- commands ---- */

uint8_t Controller::start_explore(uint8_t algorithm, bool has_target, uint8_t target_x, uint8_t target_y,
                                  int16_t *detail) {
  *detail = DETAIL_NONE;
  if (algorithm > ALGORITHM_DFS) { *detail = 1; return RESULT_OUT_OF_RANGE; }
  if (has_target) {
    if (target_x >= width) { *detail = 2; return RESULT_OUT_OF_RANGE; }
    if (target_y >= height) { *detail = 3; return RESULT_OUT_OF_RANGE; }
  }
  if (run_active()) return RESULT_BUSY;
  GoalArea goal_cells = {target_x, target_y, 1, 1};
  if (!has_target) {
    goal_cells = goal_cells_from_params(width, height); /* default_goal_cells: the parameters now */
    if (goal_cells.width == 0) { *detail = 2; return RESULT_OUT_OF_RANGE; } /* Python: ValueError */
  }
  bool explore = param_whole(PARAM_EXPLORE_UNTIL_PROVEN) != 0; /* a whole number: >= 0.5 is != 0 */
  navigator.begin_strategy(algorithm, goal_cells, explore);
  begin_run(RUN_PHASE_SEARCH);
  return RESULT_OK;
}

uint8_t Controller::stop() {
  note_interrupted_move();
  estop_latched = false;
  end_run(RUN_PHASE_NONE);
  return RESULT_OK;
}

uint8_t Controller::estop() {
  note_interrupted_move();
  estop_latched = true;
  navigator.end_run();
  motion.kind = MOTION_NONE;
  motion.output_brake();
  state = STATE_IDLE;
  return_requested = false;
  emit(EVENT_KIND_ESTOP, 0, 0);
  set_phase(RUN_PHASE_ESTOPPED);
  return RESULT_OK;
}

void Controller::failsafe() {
  bool was_moving = run_active();
  stop();
  if (was_moving) emit(EVENT_KIND_FAILSAFE, 0, 0);
}

uint8_t Controller::return_to_start() {
  if (estop_latched) return RESULT_BAD_STATE;
  if (run_active()) {
    if (navigator.mode == RUN_STRATEGY) {
      return_requested = true; /* taken at the next cell centre */
      return RESULT_OK;
    }
    if (navigator.mode == RUN_RETURN) return RESULT_OK;
    return RESULT_BUSY;
  }
  if (cell_x == NAV_START_X && cell_y == NAV_START_Y && recentre == RECENTRE_NONE) {
    emit(EVENT_KIND_START_REACHED, 0, 0); /* (off its centre after a stop: a return run) */
    return RESULT_OK;
  }
  navigator.begin_return();
  begin_run(RUN_PHASE_RETURN);
  return RESULT_OK;
}

uint8_t Controller::speed_run() {
  if (estop_latched) return RESULT_BAD_STATE;
  if (run_active()) return RESULT_BUSY;
  if (!navigator.begin_speed_run(cell_x, cell_y, heading)) return RESULT_BAD_STATE;
  begin_run(RUN_PHASE_SPEED_RUN);
  return RESULT_OK;
}

uint8_t Controller::reset_maze() {
  if (run_active()) return RESULT_BUSY;
  navigator.reset_map();
  for (uint8_t i = 0; i < sizeof visited; i++) visited[i] = 0;
  mark_visited(cell_x, cell_y);
  return RESULT_OK;
}

uint8_t Controller::set_pose(uint8_t x, uint8_t y, uint8_t new_heading, int16_t *detail) {
  *detail = DETAIL_NONE;
  if (x >= width) { *detail = 1; return RESULT_OUT_OF_RANGE; }
  if (y >= height) { *detail = 2; return RESULT_OUT_OF_RANGE; }
  if (new_heading > 3) { *detail = 3; return RESULT_OUT_OF_RANGE; }
  if (run_active()) return RESULT_BUSY;
  cell_x = x;
  cell_y = y;
  heading = new_heading;
  recentre = RECENTRE_NONE; /* placed by hand: square in that centre */
  mark_visited(x, y);
  cell_centre_pose(x, y, heading);
  references_stale = true;
  return RESULT_OK;
}

/* ---- observable state and events ---- */

OUT_OF_LINE_THIS int16_t Controller::pd_error() const {
  return motion.is_active() ? (int16_t)round_shift(motion.pd.error_q4, COUNTS_FRAC_BITS) : 0; /* |error| < 2^14 */
}
OUT_OF_LINE_THIS int16_t Controller::profile_pwm() const {
  return motion.is_active() ? (int16_t)round_shift(motion.profile.pwm_q10, PWM_FRAC_BITS) : 0;
}

/* out of line: five emits pass it (each inline copy is a 32-bit subtraction of two fields) */
__attribute__((noinline)) uint32_t Controller::run_duration_ms() const { return time_ms - run_start_ms; }

void Controller::set_phase(uint8_t new_phase) {
  if (new_phase != phase) {
    phase = new_phase;
    emit(EVENT_KIND_PHASE_CHANGED, 0, 0);
  }
}

/* count: every caller passes a value in 0..65535 (run_moves, a FailReason, a proven length >= 0,
 * 0), so Python's min(max(count, 0), U16_MAX) is the value itself; flood_count() and
 * run_floods_start are uint16_t, so max(floods, 0) is a 16-bit comparison. */
void Controller::emit(uint8_t kind, uint16_t count, uint32_t duration_ms) {
  if (event_count >= EVENT_QUEUE_LENGTH) {
    events_dropped++;
    return;
  }
  uint8_t slot = (uint8_t)(event_head + event_count); /* < 2 x EVENT_QUEUE_LENGTH: no division */
  if (slot >= EVENT_QUEUE_LENGTH) slot = (uint8_t)(slot - EVENT_QUEUE_LENGTH);
  QueuedEvent &e = events[slot];
  uint16_t flood_count = navigator.flood_count();
  e.kind = kind;
  e.phase = phase;
  e.cell_x = cell_x;
  e.cell_y = cell_y;
  e.heading = heading;
  e.time_ms = time_ms;
  e.count = count;
  e.turns = run_turns;
  e.floods = flood_count > run_floods_start ? (uint16_t)(flood_count - run_floods_start) : 0;
  e.duration_ms = duration_ms;
  event_count++;
}

bool Controller::pop_event(QueuedEvent *out) {
  if (!event_count) return false;
  *out = events[event_head];
  event_head = (uint8_t)(event_head + 1 == EVENT_QUEUE_LENGTH ? 0 : event_head + 1);
  event_count--;
  return true;
}
