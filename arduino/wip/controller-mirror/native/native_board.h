/* native_board.h: the state of the simulated board behind the native build's HAL. */
#ifndef MICROMOUSE_NATIVE_BOARD_H
#define MICROMOUSE_NATIVE_BOARD_H

#include <stdint.h>
#include <deque>
#include <vector>
#include "tick_io.h"

#define NATIVE_TX_BUFFER_BYTES 63 /* the core's 64-byte ring holds 63 */

struct NativeBoard {
  uint32_t time_ms = 0;
  std::deque<uint8_t> rx;
  std::deque<uint8_t> tx_ring;
  std::vector<uint8_t> tx_out;
  unsigned tx_bytes_per_ms = 11; /* 115200 baud; 0 = no TX limit at all */
  uint8_t eeprom[1024];
  uint16_t ir_raw[4] = {0, 0, 0, 0};
  int32_t encoder_left = 0, encoder_right = 0;
  uint16_t battery_mv = 7400;
  ActuatorFrame actuators = ActuatorFrame();
  uint32_t motor_writes = 0;
};

extern NativeBoard native;
void native_board_power_on(bool keep_eeprom);
void native_board_advance_one_ms();

#endif
