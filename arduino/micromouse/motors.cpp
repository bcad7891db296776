/* motors.cpp: motors.h on the TB6612FNG. Direction pins by direct port writes; PWM on Timer1's
 * compare outputs OC1A (D9, left) and OC1B (D10, right), connected once in motors_init: the
 * Arduino core's 8-bit phase-correct mode (TOP 255, about 490 Hz), the duty written straight to
 * OCR1A/OCR1B (0 = always low, 255 = always high), as docs/SIM.md's harness reads it. */
#if defined(__AVR__)
#include "motors.h"
#include <avr/io.h>
#include "config.h"
#include "motion.h"

/* AIN1 PD6, AIN2 PD7, BIN1 PB0, BIN2 PB3, STBY PB4 (config.h pins 6, 7, 8, 11, 12). */
void motors_init() {
  DDRD |= _BV(PD6) | _BV(PD7);
  DDRB |= _BV(PB0) | _BV(PB1) | _BV(PB2) | _BV(PB3) | _BV(PB4);
  TCCR1A = (uint8_t)(_BV(COM1A1) | _BV(COM1B1) | _BV(WGM10)); /* phase-correct 8-bit, non-inverting */
  TCCR1B = (uint8_t)(_BV(CS11) | _BV(CS10));                  /* clk/64, as the core */
  motors_brake();
  PORTB |= _BV(PB4); /* STBY high: driver enabled */
}

/* One driver channel: returns its IN1/IN2 pair (bit0 IN1, bit1 IN2) for the mode and the PWM
 * sign, and its duty (|pwm| up to 255 when driving, else 0). Out of line: shared by both sides. */
static __attribute__((noinline)) uint8_t channel(uint8_t mode, int16_t pwm, uint8_t *duty) {
  *duty = 0;
  if (mode == MOTOR_SHORT_BRAKE) return 3;
  if (mode != MOTOR_DRIVE) return 0; /* STOP: both low, coast */
  uint8_t inputs = 1;
  if (pwm < 0) {
    pwm = (int16_t)-pwm;
    inputs = 2;
  }
  *duty = pwm > 255 ? 255 : (uint8_t)pwm;
  return inputs;
}

void motors_apply(const ActuatorFrame &out) {
  uint8_t duty;
  uint8_t in_left = channel(out.mode_left, (int16_t)(MOTOR_LEFT_SIGN * out.pwm_left), &duty);
  OCR1A = duty;
  uint8_t in_right = channel(out.mode_right, (int16_t)(MOTOR_RIGHT_SIGN * out.pwm_right), &duty);
  OCR1B = duty;
  /* AIN1, AIN2 are PD6, PD7: the pair shifted into place */
  static_assert(PD7 == PD6 + 1, "AIN1, AIN2 adjacent");
  PORTD = (uint8_t)((PORTD & (uint8_t)~(_BV(PD6) | _BV(PD7))) | (uint8_t)(in_left << PD6));
  uint8_t sreg = SREG; /* PORTB also carries the debug pin: no interrupt between read and write */
  __asm__ __volatile__("cli" ::: "memory");
  PORTB = (uint8_t)((PORTB & (uint8_t)~(_BV(PB0) | _BV(PB3))) | ((in_right & 1) ? _BV(PB0) : 0) |
                    ((in_right & 2) ? _BV(PB3) : 0));
  SREG = sreg;
}

void motors_brake() {
  ActuatorFrame brake = {0, 0, MOTOR_SHORT_BRAKE, MOTOR_SHORT_BRAKE};
  motors_apply(brake);
}
#endif
