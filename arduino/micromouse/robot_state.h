/* robot_state.h: the board state that the app keeps and the protocol handler reports: the
 * controller, the last tick's readings and outputs, the board's statistics and mode. Defined in
 * app.cpp, read (and the controller commanded) by link.cpp: both depend on this header and on
 * controller.h, neither on the other's header (the app calls the link; the link reaches the app
 * only through the LinkHandlers it registers, link.h). */
#ifndef MICROMOUSE_ROBOT_STATE_H
#define MICROMOUSE_ROBOT_STATE_H

#include <stdint.h>
#include "controller.h"
#include "tick_io.h"

struct BoardStats {
  uint32_t flood_cycles, tick_cycles_max, tick_cycles_last; /* DIAGNOSTICS' order: one copy */
  uint16_t ticks_overrun;
  uint16_t loop_time_us;
  uint16_t boot_count;
  uint8_t reset_cause;
  uint8_t params_status; /* PARAMS_FROM_EEPROM or PARAMS_DEFAULTS_RESTORED */
};

extern Controller controller;
extern BoardStats board_stats;
extern ActuatorFrame tick_actuators; /* the outputs of the last tick */
extern SensorFrame tick_sensors;     /* the readings of the last tick */
extern uint8_t board_mode;           /* BoardMode: NORMAL or HIL */

#endif /* MICROMOUSE_ROBOT_STATE_H */
