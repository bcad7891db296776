/* app.cpp: setup, the main loop and the tick (see app.h). */
#include "app.h"
#include "board.h"
#include "config.h"
#include "encoders.h"
#include "frame_codec.h"
#include "ir_sensors.h"
#include "link.h"
#include "measure.h"
#include "motors.h"
#include "params.h"

Controller controller;
AppStats app_stats;
ActuatorFrame app_actuators;

static uint8_t mode = BOARD_MODE_NORMAL;
static uint32_t last_tick_ms;
static uint32_t last_hil_ms;
static bool hil_failsafe_done;

uint8_t app_mode() { return mode; }

static void record_tick_cycles(uint32_t start_cycles) {
  uint32_t cycles = board_cycles() - start_cycles;
  app_stats.tick_cycles_last = cycles;
  if (cycles > app_stats.tick_cycles_max) app_stats.tick_cycles_max = cycles;
  app_stats.loop_time_us = (uint16_t)(cycles / 16 > 65535 ? 65535 : cycles / 16);
}

static void plan_if_needed() {
  if (!controller.needs_plan()) return;
  uint16_t floods_before = controller.strategy.flood.flood_count;
  uint32_t start = board_cycles();
  controller.plan();
  uint16_t floods = (uint16_t)(controller.strategy.flood.flood_count - floods_before);
  if (floods) app_stats.flood_cycles = (board_cycles() - start) / floods; /* mean of this plan */
}

/* NORMAL mode: the real sensors and motors. */
static void normal_tick(uint32_t now_ms) {
  MEASURE_BEGIN(MEASURE_REGION_TICK);
  uint32_t start = board_cycles();
  SensorFrame sensors;
  sensors.time_ms = now_ms;
  ir_read(sensors.ir_raw);
  encoders_read(&sensors.encoder_left, &sensors.encoder_right);
  sensors.battery_mv = battery_read_mv();
  controller.tick(sensors, app_actuators);
  motors_apply(app_actuators);
  link_tick(sensors);
  MEASURE_END();
  record_tick_cycles(start);
}

void app_hil_sensor(const HilSensorMsg &frame) {
  last_hil_ms = board_millis();
  hil_failsafe_done = false;
  MEASURE_BEGIN(MEASURE_REGION_TICK);
  uint32_t start = board_cycles();
  SensorFrame sensors;
  sensors.time_ms = frame.time_ms;
  for (uint8_t i = 0; i < 4; i++) sensors.ir_raw[i] = frame.ir_raw[i];
  sensors.encoder_left = frame.encoder_left;
  sensors.encoder_right = frame.encoder_right;
  sensors.battery_mv = frame.battery_mv;
  controller.tick(sensors, app_actuators);
  link_tick(sensors);
  MEASURE_END();
  record_tick_cycles(start);
  plan_if_needed();
  uint8_t buffer[FRAME_BUFFER_BYTES];
  HilActuatorMsg m = {frame.tick, app_actuators.pwm_left, app_actuators.pwm_right,
                      app_actuators.mode_left, app_actuators.mode_right, 0, controller.state};
  hil_actuator_pack(&m, buffer + FRAME_HEADER_BYTES);
  link_send(MSG_HIL_ACTUATOR, buffer, MSG_HIL_ACTUATOR_PAYLOAD_BYTES); /* the lock-step answer first */
  link_flush_events();
}

uint8_t app_set_mode(uint8_t new_mode) {
  if (new_mode > BOARD_MODE_HIL) return RESULT_OUT_OF_RANGE;
  if (new_mode == mode) return RESULT_OK;
  if (controller.run_active()) return RESULT_BUSY;
  mode = new_mode;
  motors_brake();
  controller.motion.reset();
  controller.walls.reset(); /* readings of the other mode must not be averaged in */
  last_hil_ms = board_millis();
  hil_failsafe_done = false;
  last_tick_ms = board_millis();
  return RESULT_OK;
}

void app_estop() {
  controller.estop();
  app_actuators.pwm_left = app_actuators.pwm_right = 0;
  app_actuators.mode_left = app_actuators.mode_right = MOTOR_MODE_SHORT_BRAKE;
  motors_brake(); /* now, not at the next tick */
}

void app_maze_params_changed() {
  controller.reset_maze();
  uint8_t width = (uint8_t)param_value(PARAM_MAZE_WIDTH), height = (uint8_t)param_value(PARAM_MAZE_HEIGHT);
  if (controller.cell_x >= width || controller.cell_y >= height) {
    int16_t detail;
    controller.set_pose(START_CELL_X, START_CELL_Y, START_HEADING, &detail);
  }
}

void app_setup() {
  board_init();
  app_stats = AppStats();
  app_stats.reset_cause = board_reset_cause();
  motors_init();
  encoders_init();
  ir_init();
  app_stats.params_status = params_init();
  app_stats.boot_count = boot_count_increment();
  controller.init();
  app_actuators.pwm_left = app_actuators.pwm_right = 0;
  app_actuators.mode_left = app_actuators.mode_right = MOTOR_MODE_SHORT_BRAKE;
  mode = BOARD_MODE_NORMAL;
  link_init();
  link_send_hello();
  if (app_stats.params_status == PARAMS_DEFAULTS_RESTORED) link_report_defaults_restored();
  last_tick_ms = board_millis();
  last_hil_ms = last_tick_ms;
  hil_failsafe_done = false;
  board_watchdog_enable();
}

void app_loop() {
  uint32_t now = board_millis();
  if (mode == BOARD_MODE_NORMAL) {
    uint8_t period_ms = (uint8_t)param_value(PARAM_CONTROL_PERIOD_MS);
    uint32_t since = now - last_tick_ms;
    if (since >= period_ms) {
      if (since >= 2u * period_ms) {
        app_stats.ticks_overrun++;
        last_tick_ms = now; /* late: do not try to catch up */
      } else {
        last_tick_ms += period_ms;
      }
      normal_tick(now);
      plan_if_needed();
    }
  } else if (!hil_failsafe_done && now - last_hil_ms > (uint32_t)param_value(PARAM_HIL_TIMEOUT_MS)) {
    hil_failsafe_done = true;
    if (controller.run_active() || controller.motion_active()) {
      controller.failsafe();
      app_estop();
      controller.motion.reset(); /* no frames come to end the brake: the motion is over */
    }
    motors_brake();
  }
  link_poll();
  board_watchdog_kick();
}
