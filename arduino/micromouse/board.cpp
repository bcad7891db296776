/* board.cpp: board.h on the ATmega328P with the Arduino core: millis/micros, the core's Serial
 * (64-byte rings; we check availableForWrite() and never let write() block), avr-libc EEPROM and
 * watchdog. The reset cause is saved and the free SRAM painted in .init3, before the C runtime
 * initialises the static data and long before the stack grows. */
#if defined(__AVR__)
#include "board.h"
#include <Arduino.h>
#include <avr/eeprom.h>
#include <avr/wdt.h>
#include "config.h"

/* The paint: the same address-dependent pattern as the simavr harness (sim/harness/probes.c), so
 * the firmware's own paint does not count as stack use there. */
#define STACK_PAINT(address) ((uint8_t)(0xA5 ^ ((uint16_t)(address) & 0xFF) ^ ((uint16_t)(address) >> 8)))

extern uint8_t _end;  /* first byte after the static data (linker) */
uint8_t reset_cause_at_boot __attribute__((section(".noinit")));

void board_early_init() __attribute__((naked, used, section(".init3")));
void board_early_init() {
  reset_cause_at_boot = MCUSR;
  MCUSR = 0;
  wdt_disable(); /* a watchdog reset leaves the watchdog running */
#if !defined(NO_STACK_PAINT) /* -DNO_STACK_PAINT: leave the measuring to the simavr harness */
  for (uint8_t *p = &_end; p <= (uint8_t *)RAMEND; p++) *p = STACK_PAINT(p);
#endif
}

void board_init() {
  DDRB |= _BV(PB5); /* the debug pin (measure.h) */
  PORTB &= (uint8_t)~_BV(PB5);
  Serial.begin(SERIAL_BAUD);
}

uint32_t board_millis() { return millis(); }
uint32_t board_micros() { return micros(); }
uint32_t board_cycles() { return micros() * (F_CPU / 1000000UL); }

int16_t board_serial_read() { return (int16_t)Serial.read(); }
uint16_t board_serial_available_for_write() { return (uint16_t)Serial.availableForWrite(); }
void board_serial_write(const uint8_t *data, uint8_t length) { Serial.write(data, length); }

uint8_t board_eeprom_read(uint16_t address) { return eeprom_read_byte((const uint8_t *)address); }
void board_eeprom_write(uint16_t address, uint8_t value) { eeprom_update_byte((uint8_t *)address, value); }

void board_watchdog_enable() { wdt_enable(WATCHDOG_TIMEOUT); }
void board_watchdog_kick() { wdt_reset(); }
uint8_t board_reset_cause() { return reset_cause_at_boot; }

uint16_t board_stack_free_bytes() {
  uint16_t count = 0;
  for (const uint8_t *p = &_end; p <= (const uint8_t *)RAMEND && *p == STACK_PAINT(p); p++) count++;
  return count;
}
#endif
