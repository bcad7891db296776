/* motors.cpp: motors.h on the TB6612FNG. Direction pins by direct port writes (a tick sets four
 * of them); PWM with analogWrite on Timer1 (OC1A/OC1B, 8-bit phase-correct, TOP 255: the
 * simavr harness reads OCR1A/OCR1B, docs/SIM.md). */
#if defined(__AVR__)
#include "motors.h"
#include <Arduino.h>
#include "config.h"
#include "protocol_generated.h"

/* AIN1 PD6, AIN2 PD7, BIN1 PB0, BIN2 PB3, STBY PB4 (config.h pins 6, 7, 8, 11, 12). */
static void left_inputs(bool in1, bool in2) {
  uint8_t port = PORTD & (uint8_t)~(_BV(PD6) | _BV(PD7));
  PORTD = (uint8_t)(port | (in1 ? _BV(PD6) : 0) | (in2 ? _BV(PD7) : 0));
}

static void right_inputs(bool in1, bool in2) {
  uint8_t port = PORTB & (uint8_t)~(_BV(PB0) | _BV(PB3));
  PORTB = (uint8_t)(port | (in1 ? _BV(PB0) : 0) | (in2 ? _BV(PB3) : 0));
}

void motors_init() {
  pinMode(PIN_MOTOR_LEFT_IN1, OUTPUT);
  pinMode(PIN_MOTOR_LEFT_IN2, OUTPUT);
  pinMode(PIN_MOTOR_RIGHT_IN1, OUTPUT);
  pinMode(PIN_MOTOR_RIGHT_IN2, OUTPUT);
  pinMode(PIN_MOTOR_LEFT_PWM, OUTPUT);
  pinMode(PIN_MOTOR_RIGHT_PWM, OUTPUT);
  pinMode(PIN_MOTOR_STBY, OUTPUT);
  motors_brake();
  digitalWrite(PIN_MOTOR_STBY, HIGH);
}

static void apply_one(bool left, uint8_t mode, int16_t pwm) {
  bool in1 = false, in2 = false;
  uint8_t duty = 0;
  if (mode == MOTOR_MODE_DRIVE) {
    if (pwm > 255) pwm = 255;
    if (pwm < -255) pwm = -255;
    bool forward = pwm >= 0;
    in1 = forward;
    in2 = !forward;
    duty = (uint8_t)(forward ? pwm : -pwm);
  } else if (mode == MOTOR_MODE_SHORT_BRAKE) {
    in1 = in2 = true;
  } /* STOP: both low, coast */
  if (left) {
    left_inputs(in1, in2);
    analogWrite(PIN_MOTOR_LEFT_PWM, duty);
  } else {
    right_inputs(in1, in2);
    analogWrite(PIN_MOTOR_RIGHT_PWM, duty);
  }
}

void motors_apply(const ActuatorFrame &out) {
  apply_one(true, out.mode_left, (int16_t)(MOTOR_LEFT_SIGN * out.pwm_left));
  apply_one(false, out.mode_right, (int16_t)(MOTOR_RIGHT_SIGN * out.pwm_right));
}

void motors_brake() {
  apply_one(true, MOTOR_MODE_SHORT_BRAKE, 0);
  apply_one(false, MOTOR_MODE_SHORT_BRAKE, 0);
}
#endif
