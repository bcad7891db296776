/* app.h: the sketch's top level: setup and the main loop (control tick scheduling in NORMAL mode,
 * the lock-stepped tick per HIL_SENSOR frame in HIL mode, the HIL link-loss failsafe, the
 * watchdog). It owns the board state (robot_state.h) and registers its handlers with the link
 * (link.h: set mode, HIL_SENSOR, ESTOP). */
#ifndef MICROMOUSE_APP_H
#define MICROMOUSE_APP_H

#include <stdint.h>
#include "robot_state.h"

void app_setup();
void app_loop();
uint8_t app_mode(); /* BoardMode (board_mode) */

#endif /* MICROMOUSE_APP_H */
