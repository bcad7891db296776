/* app.cpp: setup, the main loop and the tick (see app.h).
 *
 * NORMAL mode: when a control period has passed the loop starts the IR acquisition (interrupt-
 * driven, ir_sensors.h); when it is complete the tick runs on those readings (measured region 1:
 * encoders, the controller's tick, the motors, telemetry queuing), then the pose update and the
 * plan (outside the region; on entering a cell region 3, and each flood region 2). HIL mode: the same for each HIL_SENSOR frame,
 * the readings taken from the frame and the outputs answered in HIL_ACTUATOR. */
#include "app.h"
#include <stddef.h>
#include <string.h>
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
BoardStats board_stats;
ActuatorFrame tick_actuators;
SensorFrame tick_sensors;

uint8_t board_mode = BOARD_MODE_NORMAL;
static uint32_t last_tick_ms;
/* The low 16 bits of the clock at the last HIL_SENSOR frame (or mode change): compared with the
 * clock at every loop until the failsafe acts (hil_timeout_ms <= 5000), never after. */
static uint16_t last_hil_ms;
static bool hil_failsafe_done;
static bool acquiring; /* NORMAL mode: the IR acquisition of the due tick is running */

uint8_t app_mode() { return board_mode; }

static void record_tick_cycles(uint32_t start_cycles) {
  uint32_t cycles = board_cycles() - start_cycles;
  board_stats.tick_cycles_last = cycles;
  if (cycles > board_stats.tick_cycles_max) board_stats.tick_cycles_max = cycles;
  board_stats.loop_time_us = (uint16_t)(cycles / 16 > 65535 ? 65535 : cycles / 16);
}

static bool planning; /* after_tick() is in controller.plan() */
static void on_flood_finished(uint32_t start_cycles);

/* The pose update, and on entering a cell the plan (measured region 3, an inner region: its
 * floods are region 2 on the pin; the wall sensing, every flood and decision, the events). In
 * NORMAL mode a control tick that falls due during the plan runs between two of its floods
 * (on_flood_finished): region 3 is then measured in pieces, each up to the next tick. */
static void after_tick() {
  if (!controller.needs_plan()) {
    controller.after_tick();
    return;
  }
  MEASURE_INNER_BEGIN(MEASURE_REGION_PLAN);
  planning = true;
  controller.after_tick();
  controller.plan();
  planning = false;
  MEASURE_INNER_END();
  /* a tick run during the plan, still in SENSE_UPDATE or REACHED_GOAL then, asked for the plan
   * just made; if the plan moved on, that request is void (else the next tick repeats it, as a
   * plan without ticks inside would have it) */
  if (controller.state != STATE_SENSE_UPDATE && controller.state != STATE_REACHED_GOAL) controller.plan_pending = false;
}

/* NORMAL mode: the real sensors (acquired in the background) and motors. */
static void normal_tick() {
  MEASURE_BEGIN(MEASURE_REGION_TICK);
  uint32_t start = board_cycles();
  tick_sensors.time_ms = last_tick_ms;
  ir_results(tick_sensors.ir_raw, &tick_sensors.battery_mv);
  encoders_read(&tick_sensors.encoder_left, &tick_sensors.encoder_right);
  controller.tick(tick_sensors, tick_actuators);
  motors_apply(tick_actuators);
  link_tick(tick_sensors);
  MEASURE_END();
  record_tick_cycles(start);
}

/* LinkHandlers::hil_sensor: one control tick on the readings of this HIL_SENSOR payload (checked:
 * every ir_raw <= 1023), answered with HIL_ACTUATOR. */
static void hil_sensor(const uint8_t *payload) {
  last_hil_ms = (uint16_t)board_millis();
  hil_failsafe_done = false;
  MEASURE_BEGIN(MEASURE_REGION_TICK);
  uint32_t start = board_cycles();
  /* the payload after its tick number is a SensorFrame field for field (little-endian, as every
   * build of this sketch is: params.cpp checks it): one copy, no HilSensorMsg in between */
  static_assert(HIL_SENSOR_OFFSET_IR_RAW - HIL_SENSOR_OFFSET_TIME_MS == offsetof(SensorFrame, ir_raw) &&
                    HIL_SENSOR_OFFSET_ENCODER_LEFT - HIL_SENSOR_OFFSET_TIME_MS == offsetof(SensorFrame, encoder_left) &&
                    HIL_SENSOR_OFFSET_ENCODER_RIGHT - HIL_SENSOR_OFFSET_TIME_MS ==
                        offsetof(SensorFrame, encoder_right) &&
                    HIL_SENSOR_OFFSET_BATTERY_MV - HIL_SENSOR_OFFSET_TIME_MS == offsetof(SensorFrame, battery_mv) &&
                    MSG_HIL_SENSOR_PAYLOAD_BYTES - HIL_SENSOR_OFFSET_TIME_MS ==
                        offsetof(SensorFrame, battery_mv) + sizeof tick_sensors.battery_mv,
                "HIL_SENSOR from time_ms is laid out as SensorFrame");
  memcpy(&tick_sensors, payload + HIL_SENSOR_OFFSET_TIME_MS, MSG_HIL_SENSOR_PAYLOAD_BYTES - HIL_SENSOR_OFFSET_TIME_MS);
  controller.tick(tick_sensors, tick_actuators);
  link_tick(tick_sensors);
  MEASURE_END();
  record_tick_cycles(start);
  after_tick();
  link_send_hil_actuator(pg_get_u32(payload + HIL_SENSOR_OFFSET_TICK)); /* the lock-step answer first */
  link_flush_events();
}

/* LinkHandlers::set_mode. */
static uint8_t set_mode(uint8_t new_mode) {
  if (new_mode > BOARD_MODE_HIL) return RESULT_OUT_OF_RANGE;
  if (new_mode == board_mode) return RESULT_OK;
  if (controller.run_active()) return RESULT_BUSY;
  board_mode = new_mode;
  motors_brake();
  controller.init(); /* a fresh controller in either direction, as the emulator */
  last_tick_ms = board_millis();
  last_hil_ms = (uint16_t)last_tick_ms;
  hil_failsafe_done = false;
  acquiring = false;
  return RESULT_OK;
}

/* Both motors short-braked now (not at the next tick), and tick_actuators says so. */
static __attribute__((noinline)) void brake_outputs() {
  tick_actuators.pwm_left = tick_actuators.pwm_right = 0;
  tick_actuators.mode_left = tick_actuators.mode_right = MOTOR_MODE_SHORT_BRAKE;
  motors_brake();
}

/* LinkHandlers::estop: the motors brake at once, not at the next tick. */
static void estop() {
  controller.estop();
  brake_outputs();
}


void app_setup() {
  board_init();
  board_stats = BoardStats();
  board_stats.reset_cause = board_reset_cause();
  motors_init();
  encoders_init();
  ir_init();
  board_stats.params_status = params_init();
  board_stats.boot_count = boot_count_increment();
  controller.init();
  brake_outputs(); /* motors_init braked them already: the same pins again */
  tick_sensors = SensorFrame();
  board_mode = BOARD_MODE_NORMAL;
  acquiring = false;
  link_init({set_mode, hil_sensor, estop});
  flood_finished = on_flood_finished;
  link_send_hello();
  if (board_stats.params_status == PARAMS_DEFAULTS_RESTORED) link_report_defaults_restored();
  last_tick_ms = board_millis();
  last_hil_ms = (uint16_t)last_tick_ms;
  hil_failsafe_done = false;
  board_watchdog_enable();
}

/* NORMAL mode's scheduling, from the loop and, during a plan, between its floods: the IR
 * acquisition of the next tick starts when a control period has passed (a tick late by a whole
 * period is counted as overrun), and the tick runs once the acquisition is complete. Within a
 * plan the tick gets only its pose update (the plan running is that tick's) and region 3 pauses
 * for it. */
static void service_normal_mode(uint32_t now) {
  if (!acquiring) {
    uint8_t period_ms = (uint8_t)param_whole(PARAM_CONTROL_PERIOD_MS); /* U8 */
    /* 16 bits: the loop comes round well within the watchdog's 500 ms (and last_tick_ms is set
     * when NORMAL mode begins), so the time since the last tick is far below 65536 ms */
    uint16_t since = (uint16_t)((uint16_t)now - (uint16_t)last_tick_ms);
    if (since < period_ms) return;
    if (since >= 2u * period_ms) {
      board_stats.ticks_overrun++;
      last_tick_ms = now; /* late: do not try to catch up */
    } else {
      last_tick_ms += period_ms;
    }
    ir_start();
    acquiring = true;
  }
  if (!ir_done()) return;
  acquiring = false;
  if (planning) MEASURE_INNER_END();
  normal_tick();
  if (!planning) {
    after_tick();
    return;
  }
  controller.after_tick();
  MEASURE_INNER_BEGIN(MEASURE_REGION_PLAN);
}

/* flood_finished (floodfill.h): the firmware's own figure of region 2 for
 * DIAGNOSTICS.flood_cycles (board clock, 4 us steps; interrupts during the flood included), then
 * a control tick that fell due during a plan (NORMAL mode). */
static void on_flood_finished(uint32_t start_cycles) {
  board_stats.flood_cycles = board_cycles() - start_cycles;
  if (planning && board_mode == BOARD_MODE_NORMAL) service_normal_mode(board_millis());
}

void app_loop() {
  uint32_t now = board_millis();
  if (board_mode == BOARD_MODE_NORMAL) {
    service_normal_mode(now);
  } else if (!hil_failsafe_done && (uint16_t)((uint16_t)now - last_hil_ms) > param_whole(PARAM_HIL_TIMEOUT_MS)) { /* U16 */
    hil_failsafe_done = true;
    bool was_moving = controller.run_active();
    controller.failsafe();
    brake_outputs();
    if (was_moving) link_report_failsafe();
  }
  link_poll();
  board_watchdog_kick();
}
