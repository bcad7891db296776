/* encoders.cpp: encoders.h with INT0/INT1 set to "any change" (EICRA ISC00, ISC10) in
 * encoders_init(), our own ISRs (shorter than attachInterrupt's dispatcher). */
#if defined(__AVR__)
#include "encoders.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>
#include "config.h"

static volatile int32_t left_counts, right_counts;

ISR(INT0_vect) { /* left A (PD2) changed; B is PD4 */
  uint8_t pins = PIND;
  bool a = pins & _BV(PD2), b = pins & _BV(PD4);
  /* ++ or -- rather than adding +-1: no 32-bit constant and fewer registers saved */
  int32_t counts = left_counts; /* one load and one store of the volatile counter */
  if ((a != b) == (ENCODER_LEFT_SIGN > 0)) counts++;
  else counts--;
  left_counts = counts;
}

ISR(INT1_vect) { /* right A (PD3) changed; B is PD5 */
  uint8_t pins = PIND;
  bool a = pins & _BV(PD3), b = pins & _BV(PD5);
  int32_t counts = right_counts;
  if ((a != b) == (ENCODER_RIGHT_SIGN > 0)) counts++;
  else counts--;
  right_counts = counts;
}

void encoders_init() {
  DDRD &= (uint8_t)~(_BV(PD2) | _BV(PD3) | _BV(PD4) | _BV(PD5));
  PORTD |= _BV(PD2) | _BV(PD3) | _BV(PD4) | _BV(PD5); /* pull-ups */
  EICRA = (uint8_t)((EICRA & ~0x0F) | _BV(ISC00) | _BV(ISC10)); /* any logical change */
  EIFR = _BV(INTF0) | _BV(INTF1);
  EIMSK |= _BV(INT0) | _BV(INT1);
}

void encoders_read(int32_t *left, int32_t *right) {
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    *left = left_counts;
    *right = right_counts;
  }
}
#endif
