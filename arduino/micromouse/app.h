/* app.h: the sketch's top level: setup and the main loop (control tick scheduling in NORMAL mode,
 * the lock-stepped tick per HIL_SENSOR frame in HIL mode, the HIL link-loss failsafe, the
 * watchdog), and the board state the protocol handler reports. */
#ifndef MICROMOUSE_APP_H
#define MICROMOUSE_APP_H

#include <stdint.h>
#include "controller.h"
#include "protocol_generated.h"

struct AppStats {
  uint32_t flood_cycles, tick_cycles_max, tick_cycles_last; /* DIAGNOSTICS' order: one copy */
  uint16_t ticks_overrun;
  uint16_t loop_time_us;
  uint16_t boot_count;
  uint8_t reset_cause;
  uint8_t params_status; /* PARAMS_FROM_EEPROM or PARAMS_DEFAULTS_RESTORED */
};

extern Controller controller;
extern AppStats app_stats;
extern ActuatorFrame app_actuators; /* the outputs of the last tick */
extern SensorFrame app_sensors;     /* the readings of the last tick */

void app_setup();
void app_loop();
uint8_t app_mode();                 /* BoardMode */
uint8_t app_set_mode(uint8_t mode); /* a Result */
/* HIL mode: one control tick on the readings of this HIL_SENSOR payload (checked: every
 * ir_raw <= 1023), answered with HIL_ACTUATOR. */
void app_hil_sensor(const uint8_t *payload);
/* Emergency stop now: the motors brake at once, not at the next tick. */
void app_estop();
/* Parameters that shape the maze changed: a fresh controller (idle only). */
void app_maze_params_changed();

#endif /* MICROMOUSE_APP_H */
