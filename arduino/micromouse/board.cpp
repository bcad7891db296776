/* board.cpp: board.h on the ATmega328P: our own clock (Timer0 in CTC mode, one interrupt per
 * millisecond), our own interrupt-driven USART0 driver (64-byte RX and TX rings; write() never
 * blocks: the caller checks the free space first), avr-libc EEPROM and watchdog, and main().
 * The reset cause is saved and the free SRAM painted in .init3, before the C runtime initialises
 * the static data and long before the stack grows.
 *
 * main() is the sketch's own (it calls setup() and loop() as the Arduino core's does): the
 * core's main() calls init(), which sets up all three timers and the ADC for analogWrite and
 * analogRead (this sketch sets up the peripherals it uses itself) and brings in wiring.c's
 * Timer0 overflow interrupt for millis()/micros(). With main() defined here the linker takes
 * neither main.cpp nor wiring.c from the core, in the IDE, arduino-cli and PlatformIO alike. */
#if defined(__AVR__)
#include "board.h"
#include <avr/eeprom.h>
#include <avr/interrupt.h>
#include <avr/wdt.h>
#include "config.h"

/* The paint: the same address-dependent pattern as the simavr harness (sim/harness/probes.c), so
 * the firmware's own paint does not count as stack use there. */
#define STACK_PAINT(address) ((uint8_t)(0xA5 ^ ((uint16_t)(address) & 0xFF) ^ ((uint16_t)(address) >> 8)))

extern uint8_t _end; /* first byte after the static data (linker) */
uint8_t reset_cause_at_boot __attribute__((section(".noinit")));

void board_early_init() __attribute__((naked, used, section(".init3")));
void board_early_init() {
  reset_cause_at_boot = MCUSR;
  MCUSR = 0;
  wdt_disable(); /* a watchdog reset leaves the watchdog running */
#if !defined(NO_STACK_PAINT) /* -DNO_STACK_PAINT: leave the measuring to the simavr harness */
  /* up to the stack pointer only: above it are the bytes the start-up code has pushed */
  for (uint8_t *p = &_end; p < (uint8_t *)SP; p++) *p = STACK_PAINT(p);
#endif
}

/* ---- USART0: rings indexed modulo 64 ---- */
#define RING_BYTES 64
#define RING_MASK (RING_BYTES - 1)
static volatile uint8_t rx_ring[RING_BYTES], tx_ring[RING_BYTES];
static volatile uint8_t rx_head, rx_tail, tx_head, tx_tail; /* head: next write */

ISR(USART_RX_vect) {
  uint8_t byte = UDR0;
  uint8_t next = (uint8_t)((rx_head + 1) & RING_MASK);
  if (next != rx_tail) { /* full: the byte is lost (the decoder resyncs at the next 0x00) */
    rx_ring[rx_head] = byte;
    rx_head = next;
  }
}

ISR(USART_UDRE_vect) {
  if (tx_tail == tx_head) {
    UCSR0B &= (uint8_t)~_BV(UDRIE0);
    return;
  }
  UDR0 = tx_ring[tx_tail];
  tx_tail = (uint8_t)((tx_tail + 1) & RING_MASK);
}

/* ---- the clock: Timer0 counts clk/64 (4 us) from 0 to CLOCK_TOP and restarts: 1 ms ---- */
#define CLOCK_TOP 249
static volatile uint32_t clock_ms;

ISR(TIMER0_COMPA_vect) { clock_ms++; }

/* the sketch's (Arduino.h declares them so, and the .ino is compiled with it) */
extern "C" void setup();
extern "C" void loop();

int main() {
  setup(); /* board_init() enables the interrupts */
  for (;;) loop();
}

void board_init() {
  TCCR0A = _BV(WGM01); /* CTC: TOP is OCR0A */
  OCR0A = CLOCK_TOP;
  TCCR0B = (uint8_t)(_BV(CS01) | _BV(CS00)); /* clk/64 */
  TIMSK0 = _BV(OCIE0A);
  DDRB |= _BV(PB5); /* the debug pin (measure.h) */
  PORTB &= (uint8_t)~_BV(PB5);
  rx_head = rx_tail = tx_head = tx_tail = 0;
  /* 115200 baud: U2X with UBRR = (F_CPU / 8 / baud) - 1, rounded (16 at 16 MHz: -3.5 %, as the core) */
  uint16_t ubrr = (uint16_t)((F_CPU / 4 / SERIAL_BAUD - 1) / 2);
  UBRR0H = (uint8_t)(ubrr >> 8);
  UBRR0L = (uint8_t)ubrr;
  UCSR0A = _BV(U2X0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00); /* 8N1 */
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
  sei();
}

uint32_t board_millis() {
  uint8_t sreg = SREG;
  cli();
  uint32_t ms = clock_ms;
  SREG = sreg;
  return ms;
}

/* Out of line: LTO would otherwise copy it into each of its callers. */
__attribute__((noinline)) uint32_t board_cycles() {
  uint8_t sreg = SREG;
  cli();
  uint32_t ms = clock_ms;
  uint8_t count = TCNT0;
  /* the restart happened but its interrupt waits: count belongs to the next millisecond (a small
   * count, as interrupts are held only briefly) */
  if ((TIFR0 & _BV(OCF0A)) && count < CLOCK_TOP / 2) ms++;
  SREG = sreg;
  return (ms * (CLOCK_TOP + 1) + count) * 64; /* 64 cycles per count: mod 2^32, as differences */
}

uint32_t board_micros() { return board_cycles() / (F_CPU / 1000000UL); }

int16_t board_serial_read() {
  if (rx_head == rx_tail) return -1;
  uint8_t byte = rx_ring[rx_tail];
  rx_tail = (uint8_t)((rx_tail + 1) & RING_MASK);
  return byte;
}

uint16_t board_serial_available_for_write() {
  return (uint8_t)((tx_tail - tx_head - 1) & RING_MASK);
}

void board_serial_write(const uint8_t *data, uint8_t length) {
  uint8_t head = tx_head;
  for (uint8_t i = 0; i < length; i++) {
    tx_ring[head] = data[i];
    head = (uint8_t)((head + 1) & RING_MASK);
  }
  tx_head = head;
  UCSR0B |= _BV(UDRIE0); /* the UDRE interrupt sends them */
}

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
