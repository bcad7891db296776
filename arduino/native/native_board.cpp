/* native_board.cpp: the hardware headers (board.h, motors.h, encoders.h, ir_sensors.h)
 * implemented on the host for the native test build: a simulated clock the test advances, a
 * serial line with the Nano's 63-byte TX buffer drained at the baud rate, a 1 KB EEPROM image
 * (erased = 0xFF), and sensor/actuator values the test sets and reads (native_api.cpp). */
#include <string.h>
#include <deque>
#include <vector>
#include "board.h"
#include "encoders.h"
#include "ir_sensors.h"
#include "motors.h"
#include "native_board.h"

NativeBoard native;

void native_board_power_on(bool keep_eeprom) {
  native.time_ms = 0;
  native.rx.clear();
  native.tx_ring.clear();
  native.tx_out.clear();
  if (!keep_eeprom) memset(native.eeprom, 0xFF, sizeof native.eeprom);
  native.actuators = ActuatorFrame();
  native.motor_writes = 0;
  memset(native.ir_raw, 0, sizeof native.ir_raw);
  native.encoder_left = native.encoder_right = 0;
}

void native_board_advance_one_ms() {
  native.time_ms++;
  unsigned budget = native.tx_bytes_per_ms;
  while (!native.tx_ring.empty() && (native.tx_bytes_per_ms == 0 || budget-- > 0)) {
    native.tx_out.push_back(native.tx_ring.front());
    native.tx_ring.pop_front();
  }
}

void board_init() {}
uint32_t board_millis() { return native.time_ms; }
uint32_t board_micros() { return native.time_ms * 1000u; }
uint32_t board_cycles() { return 0; }

int16_t board_serial_read() {
  if (native.rx.empty()) return -1;
  uint8_t byte = native.rx.front();
  native.rx.pop_front();
  return byte;
}

uint16_t board_serial_available_for_write() {
  if (native.tx_bytes_per_ms == 0) return NATIVE_TX_BUFFER_BYTES;
  return (uint16_t)(NATIVE_TX_BUFFER_BYTES - native.tx_ring.size());
}

void board_serial_write(const uint8_t *data, uint8_t length) {
  if (native.tx_bytes_per_ms == 0) {
    native.tx_out.insert(native.tx_out.end(), data, data + length);
    return;
  }
  for (uint8_t i = 0; i < length; i++) native.tx_ring.push_back(data[i]);
}

uint8_t board_eeprom_read(uint16_t address) { return address < sizeof native.eeprom ? native.eeprom[address] : 0xFF; }
void board_eeprom_write(uint16_t address, uint8_t value) {
  if (address < sizeof native.eeprom) native.eeprom[address] = value;
}
void board_watchdog_enable() {}
void board_watchdog_kick() {}
uint8_t board_reset_cause() { return 1; }
uint16_t board_stack_free_bytes() { return 0; }

void motors_init() {}
void motors_apply(const ActuatorFrame &out) {
  native.actuators = out;
  native.motor_writes++;
}
void motors_brake() {
  ActuatorFrame brake = {0, 0, 1, 1};
  motors_apply(brake);
}

void encoders_init() {}
void encoders_read(int32_t *left, int32_t *right) {
  *left = native.encoder_left;
  *right = native.encoder_right;
}

void ir_init() {}
void ir_start() {}
bool ir_done() { return true; }
void ir_results(uint16_t *ir_raw, uint16_t *battery_mv) {
  memcpy(ir_raw, native.ir_raw, sizeof native.ir_raw);
  *battery_mv = native.battery_mv;
}
uint8_t ir_emitters_state() { return 0; }
