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
#include "config.h"

#define EMITTER_SIDE _BV(PC4)
#define EMITTER_FRONT _BV(PC5)
#define STEP_COUNT 12
#define DISCARD 0xFF

/* per step: ADC channel, where the result goes (0..3 off, 4..7 on, 8 battery, DISCARD), and the
 * emitters to set when the step's conversion has finished (0x80 = no change) */
static const uint8_t STEP_CHANNEL[STEP_COUNT] = {0, 3, 1, 2, ADC_CHANNEL_BATTERY, 0, 0, 3, 1, 1, 1, 2};
static const uint8_t STEP_SLOT[STEP_COUNT] = {0, 3, 1, 2, 8, DISCARD, 4, 7, DISCARD, DISCARD, 5, 6};
static const uint8_t STEP_EMITTERS_AFTER[STEP_COUNT] = {0x80, 0x80, 0x80, EMITTER_SIDE, 0x80, 0x80, 0x80,
                                                        EMITTER_FRONT, 0x80, 0x80, 0x80, 0};

static volatile uint8_t step; /* STEP_COUNT: idle, the results are complete */
static volatile uint16_t slots[9];

static void convert(uint8_t channel) {
  ADMUX = (uint8_t)(_BV(REFS0) | (channel & 0x07));
  ADCSRA |= _BV(ADSC);
}

ISR(ADC_vect) {
  uint8_t s = step;
  uint16_t value = ADC;
  uint8_t slot = STEP_SLOT[s];
  if (slot != DISCARD) slots[slot] = value;
  uint8_t emitters = STEP_EMITTERS_AFTER[s];
  if (emitters != 0x80) PORTC = (uint8_t)((PORTC & (uint8_t)~(EMITTER_SIDE | EMITTER_FRONT)) | emitters);
  s++;
  step = s;
  if (s < STEP_COUNT) convert(STEP_CHANNEL[s]);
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
  convert(STEP_CHANNEL[0]);
}

bool ir_done() { return step >= STEP_COUNT; }

static uint16_t difference(uint16_t on, uint16_t off) { return on > off ? (uint16_t)(on - off) : 0; }

void ir_results(uint16_t *ir_raw, uint16_t *battery_mv) {
  for (uint8_t i = 0; i < 4; i++) ir_raw[i] = difference(slots[4 + i], slots[i]);
  *battery_mv = (uint16_t)((uint32_t)slots[8] * (ADC_REFERENCE_MV * BATTERY_DIVIDER) / 1024UL);
}

uint8_t ir_emitters_state() {
  uint8_t state = 0;
  if (PORTC & EMITTER_SIDE) state |= 0x09; /* sensors 0 and 3 */
  if (PORTC & EMITTER_FRONT) state |= 0x06; /* sensors 1 and 2 */
  return state;
}
#endif
