/* ir_sensors.cpp: ir_sensors.h with direct ADC register access (AVcc reference, 1 MHz ADC clock,
 * config.h) and the emitters on PC4 (side) and PC5 (front). Order per tick: all four with the
 * emitters off, then the side pair with the side emitter on, then the front pair with the front
 * emitter on; raw = on - off, floored at 0. */
#if defined(__AVR__)
#include "ir_sensors.h"
#include <Arduino.h>
#include "config.h"

static uint16_t adc_read(uint8_t channel) {
  ADMUX = (uint8_t)(_BV(REFS0) | (channel & 0x07));
  ADCSRA |= _BV(ADSC);
  while (ADCSRA & _BV(ADSC)) {
  }
  return ADC;
}

void ir_init() {
  DDRC |= _BV(PC4) | _BV(PC5);
  PORTC &= (uint8_t)~(_BV(PC4) | _BV(PC5));
  ADCSRA = (uint8_t)(_BV(ADEN) | ADC_PRESCALER_BITS);
  adc_read(0); /* the first conversion after enabling is the slow one */
}

static uint16_t difference(uint16_t on, uint16_t off) { return on > off ? (uint16_t)(on - off) : 0; }

void ir_read(uint16_t *ir_raw) {
  uint16_t off[4];
  for (uint8_t i = 0; i < 4; i++) off[i] = adc_read(i);
  PORTC |= _BV(PC4);
  delayMicroseconds(IR_EMITTER_SETTLE_US);
  ir_raw[0] = difference(adc_read(0), off[0]);
  ir_raw[3] = difference(adc_read(3), off[3]);
  PORTC &= (uint8_t)~_BV(PC4);
  PORTC |= _BV(PC5);
  delayMicroseconds(IR_EMITTER_SETTLE_US);
  ir_raw[1] = difference(adc_read(1), off[1]);
  ir_raw[2] = difference(adc_read(2), off[2]);
  PORTC &= (uint8_t)~_BV(PC5);
}

uint16_t battery_read_mv() {
  uint32_t counts = adc_read(ADC_CHANNEL_BATTERY);
  return (uint16_t)(counts * ADC_REFERENCE_MV * BATTERY_DIVIDER / 1024UL);
}

uint8_t ir_emitters_state() {
  uint8_t state = 0;
  if (PORTC & _BV(PC4)) state |= 0x09; /* sensors 0 and 3 */
  if (PORTC & _BV(PC5)) state |= 0x06; /* sensors 1 and 2 */
  return state;
}
#endif
