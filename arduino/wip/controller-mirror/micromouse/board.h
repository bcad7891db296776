/* board.h: the hardware abstraction the portable logic uses for time, the serial byte pipe,
 * EEPROM, the watchdog, the reset cause and the stack measure. board.cpp implements it on the
 * ATmega328P with the Arduino core; arduino/native/native_board.cpp implements it on the host for
 * the native test build. Motors, encoders and IR sensors have their own headers. */
#ifndef MICROMOUSE_BOARD_H
#define MICROMOUSE_BOARD_H

#include <stdint.h>

void board_init();
uint32_t board_millis();
uint32_t board_micros();
/* A CPU cycle stamp (16 per us on the AVR; 4-us resolution there). */
uint32_t board_cycles();

/* Serial: never blocks. read returns -1 when no byte is waiting. */
int16_t board_serial_read();
uint16_t board_serial_available_for_write();
/* Writes exactly `length` bytes; the caller checked available_for_write first. */
void board_serial_write(const uint8_t *data, uint8_t length);

uint8_t board_eeprom_read(uint16_t address);
/* Writes only when the byte differs (EEPROM wear). */
void board_eeprom_write(uint16_t address, uint8_t value);

void board_watchdog_enable();
void board_watchdog_kick();
/* MCUSR at boot (1 power-on, 2 external, 4 brown-out, 8 watchdog). */
uint8_t board_reset_cause();
/* SRAM between the static data and the deepest stack use so far (the paint never overwritten). */
uint16_t board_stack_free_bytes();

#endif /* MICROMOUSE_BOARD_H */
