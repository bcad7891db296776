/* ir_sensors.cpp: ir_sensors.h with the ADC (AVcc reference, 1 MHz ADC clock: 13 us per
 * conversion, config.h) and the emitters on PC4 (side) and PC5 (front). The sequence, one
 * conversion per step, driven by the ADC-complete interrupt:
 *   off 0, off 3, off 1, off 2 | side emitter on | battery (settling), dummy 0 (settling), on 0,
 *   on 3 | side off, front on | dummy 1, dummy 1 (settling), on 1, on 2 | front off.
 * Each emitter has two conversions (26 us >= IR_EMITTER_SETTLE_US) to settle before its pair is
 * read. */
#if defined(__AVR__)
#include "ir_sensors.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <string.h>
#include "config.h"

#define EMITTER_SIDE _BV(PC4)
#define EMITTER_FRONT _BV(PC5)
#define STEP_COUNT 12

/* One byte per step: bits 0-2 the ADC channel; bit 3 set: when the conversion has finished, the
 * emitters become bits 4-5 (the PORTC bits of EMITTER_SIDE and EMITTER_FRONT); bits 6-7 what is
 * done with the reading: an emitter-off value (kept in readings[channel]), an emitter-on value
 * (readings[channel] becomes on - off, floored at 0: the off value is no longer needed, so 5
 * words of RAM instead of 9), the battery, or a settling dummy. */
#define STEP_SET_EMITTERS 0x08
#define STEP_EMITTER_BITS (EMITTER_SIDE | EMITTER_FRONT)
#define STEP_ACTION_MASK 0xC0
#define STEP_OFF 0x00
#define STEP_ON 0x40
#define STEP_BATTERY 0x80
#define STEP_DISCARD 0xC0

/* In flash (pgm_read_byte): as a plain const array it would be copied to RAM at start-up. */
static const uint8_t STEPS[STEP_COUNT] PROGMEM = {
    0 | STEP_OFF, 3 | STEP_OFF, 1 | STEP_OFF, 2 | STEP_OFF | STEP_SET_EMITTERS | EMITTER_SIDE,
    ADC_CHANNEL_BATTERY | STEP_BATTERY, 0 | STEP_DISCARD, 0 | STEP_ON,
    3 | STEP_ON | STEP_SET_EMITTERS | EMITTER_FRONT, 1 | STEP_DISCARD, 1 | STEP_DISCARD, 1 | STEP_ON,
    2 | STEP_ON | STEP_SET_EMITTERS,
};

static volatile uint8_t step; /* STEP_COUNT: idle, the results are complete */
/* readings[0..3]: the off reading, then (after the sensor's on step) on - off; readings[4]: the
 * battery. Complete only when step == STEP_COUNT (ir_results is called after ir_done). Not
 * volatile: only the ISR writes them, and only while step < STEP_COUNT; the ISR stores them
 * before it stores step (a volatile access after them in its own function), and ir_results reads
 * them behind a compiler barrier, so they can be copied as a block. */
static uint16_t readings[5];

/* Inlined: a call from the ISR would make it save every call-clobbered register. */
static inline __attribute__((always_inline)) void convert(uint8_t channel) {
  ADMUX = (uint8_t)(_BV(REFS0) | (channel & 0x07));
  ADCSRA |= _BV(ADSC);
}

ISR(ADC_vect) {
  uint8_t s = step;
  uint16_t value = ADC;
  uint8_t code = pgm_read_byte(&STEPS[s]);
  uint8_t channel = (uint8_t)(code & 0x07);
  uint8_t action = (uint8_t)(code & STEP_ACTION_MASK);
  if (action == STEP_OFF) {
    readings[channel] = value;
  } else if (action == STEP_ON) {
    uint16_t off = readings[channel];
    readings[channel] = value > off ? (uint16_t)(value - off) : 0;
  } else if (action == STEP_BATTERY) {
    readings[4] = value;
  }
  if (code & STEP_SET_EMITTERS) PORTC = (uint8_t)((PORTC & (uint8_t)~STEP_EMITTER_BITS) | (code & STEP_EMITTER_BITS));
  s++;
  step = s;
  if (s < STEP_COUNT) convert(pgm_read_byte(&STEPS[s]));
}

void ir_init() {
  DDRC |= EMITTER_SIDE | EMITTER_FRONT;
  PORTC &= (uint8_t)~(EMITTER_SIDE | EMITTER_FRONT);
  ADCSRA = (uint8_t)(_BV(ADEN) | ADC_PRESCALER_BITS);
  convert(0); /* the first conversion after enabling is the slow one: waited for here, once */
  while (ADCSRA & _BV(ADSC)) {
  }
  ADCSRA |= _BV(ADIE);
  step = STEP_COUNT;
}

void ir_start() {
  if (step < STEP_COUNT) return; /* one is running */
  step = 0;
  convert(pgm_read_byte(&STEPS[0]));
}

bool ir_done() { return step >= STEP_COUNT; }

void ir_results(uint16_t *ir_raw, uint16_t *battery_mv) {
  __asm__ __volatile__("" ::: "memory"); /* read readings after ir_done() saw the sequence end */
  memcpy(ir_raw, readings, 4 * sizeof readings[0]);
  /* mV = raw * 5000 * 2 / 1024 = raw * 625 / 64 exactly: a 16 x 16 -> 32-bit product and a shift */
  static_assert(ADC_REFERENCE_MV * BATTERY_DIVIDER * 64 == 625UL * 1024, "the battery scale is 625 / 64");
  *battery_mv = (uint16_t)(((uint32_t)readings[4] * 625u) >> 6);
}

uint8_t ir_emitters_state() {
  uint8_t state = 0;
  if (PORTC & EMITTER_SIDE) state |= 0x09; /* sensors 0 and 3 */
  if (PORTC & EMITTER_FRONT) state |= 0x06; /* sensors 1 and 2 */
  return state;
}
#endif
