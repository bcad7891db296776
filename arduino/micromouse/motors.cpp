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

/* The IN1/IN2 pair of a mode and PWM sign: bit0 IN1, bit1 IN2. */
static uint8_t inputs_of(uint8_t mode, int16_t pwm) {
  if (mode == MOTOR_DRIVE) return pwm >= 0 ? 1 : 2;
  if (mode == MOTOR_SHORT_BRAKE) return 3;
  return 0; /* STOP: both low, coast */
}

static uint8_t duty_of(uint8_t mode, int16_t pwm) {
  if (mode != MOTOR_DRIVE) return 0;
  if (pwm < 0) pwm = (int16_t)-pwm;
  return pwm > 255 ? 255 : (uint8_t)pwm;
}

void motors_apply(const ActuatorFrame &out) {
  int16_t left = (int16_t)(MOTOR_LEFT_SIGN * out.pwm_left), right = (int16_t)(MOTOR_RIGHT_SIGN * out.pwm_right);
  uint8_t in_left = inputs_of(out.mode_left, left), in_right = inputs_of(out.mode_right, right);
  OCR1A = duty_of(out.mode_left, left);
  OCR1B = duty_of(out.mode_right, right);
  PORTD = (uint8_t)((PORTD & (uint8_t)~(_BV(PD6) | _BV(PD7))) | ((in_left & 1) ? _BV(PD6) : 0) |
                    ((in_left & 2) ? _BV(PD7) : 0));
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
