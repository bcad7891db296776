/* controller.h: the paper's six-state machine (docs/CONTROLLER.md; the C++ side of
 * emulator/controller/controller.py): it orchestrates the contest strategy (planning) and the
 * non-blocking motion (execution), one control tick at a time, and reports events.
 *
 * The firmware splits the Python tick in two so the measured tick stays short: tick() does the
 * per-tick work (odometry, walls, motion, state transitions) and plan() runs the planner when a
 * SENSE_UPDATE asks for it (the robot stands still then; the flood is not part of a tick).
 * The caller runs plan() right after tick() whenever needs_plan() is true, in the same control
 * period (in HIL mode before the HIL_ACTUATOR answer), so the sequence of decisions is exactly
 * the one of a single tick function. */
#ifndef MICROMOUSE_CONTROLLER_H
#define MICROMOUSE_CONTROLLER_H

#include <stdint.h>
#include "motion.h"
#include "odometry.h"
#include "strategy.h"
#include "tick_io.h"
#include "walls.h"

#define EVENT_QUEUE_LENGTH 3

/* One queued EVENT (turns, floods and duration are filled in when it is sent). */
struct QueuedEvent {
  uint8_t kind, phase, cell_x, cell_y, heading;
  uint16_t count;
  uint32_t time_ms;
};

#define ACTION_NONE 0
#define ACTION_ALIGN 1
#define ACTION_TURN 2
#define ACTION_FORWARD 3

#define RUN_FAILED_UNREACHABLE 1 /* RUN_FAILED count: the goal cannot be reached */
#define RUN_FAILED_EXHAUSTED 2   /* DFS explored every reachable cell without the goal */

class Controller {
 public:
  uint8_t state; /* RobotState */
  uint8_t phase; /* RunPhase */
  uint8_t cell_x, cell_y, heading;
  bool estop_latched;
  uint8_t wall_flags; /* as sensed this tick (TELEMETRY flags bits 0-2) */
  ContestStrategy strategy;
  Motion motion;
  Odometry odometry;
  WallSensor walls;
  SensorFrame last_sensors;
  /* run statistics (EVENT RUN_FINISHED) */
  uint32_t run_start_ms;
  uint16_t moves, turns, floods_at_start;
  /* the action chain a SENSE_UPDATE decided: [align] -> [turn] -> forward */
  uint8_t next_action;
  uint8_t target_direction;
  uint8_t forward_cells;
  uint8_t cells_reported; /* CELL_ENTERED events sent for the current forward motion */
  bool plan_pending;
  bool stop_at_start; /* RETURN_TO_START: end the run when the start is reached */
  int16_t wall_update_cell; /* cell whose map byte changed in the last SENSE_UPDATE, -1 none */
  QueuedEvent events[EVENT_QUEUE_LENGTH];
  uint8_t event_head, event_count;
  uint16_t events_dropped;

  void init();
  /* One control tick. */
  void tick(const SensorFrame &sensors, ActuatorFrame &out);
  bool needs_plan() const { return plan_pending; }
  /* The planning half of a SENSE_UPDATE tick (see the file comment). */
  void plan();

  /* Commands: a Result (protocol_generated.h); *detail = the COMMAND field index or -1. */
  uint8_t start_explore(uint8_t algorithm, uint8_t target_x, uint8_t target_y, int16_t *detail);
  uint8_t stop();
  uint8_t estop();
  uint8_t return_to_start();
  uint8_t speed_run();
  uint8_t reset_maze();
  uint8_t set_pose(uint8_t x, uint8_t y, uint8_t new_heading, int16_t *detail);
  /* HIL link loss: like an emergency stop, reported as FAILSAFE. */
  void failsafe();

  bool run_active() const;
  bool motion_active() const { return motion.is_active(); }
  bool pop_event(QueuedEvent *out);
  /* The maze size and goal the next run uses (parameters maze_width ... goal_height). */
  void load_maze_params();

 private:
  void report(uint8_t kind, uint16_t count);
  void begin_run(uint8_t new_phase);
  void finish_run(bool failed, uint16_t reason);
  void start_action(const SensorFrame &now);
  void sync_phase();
  uint8_t merged_straight_cells() const;
  void brake_now();
};

/* The run phase the firmware reports for a strategy Phase. */
uint8_t run_phase_of(uint8_t strategy_phase);

#endif /* MICROMOUSE_CONTROLLER_H */
