/* config.h: the robot's build-time configuration: pins (docs/SIM.md pin map), sizes, timings
 * and hardware senses, each with its unit. Tunable values (gains, speeds, geometry, maze size and
 * goal) are board parameters (protocol/schema.py, settable at run time and kept in EEPROM); the
 * constants here are what cannot change without rebuilding. */
#ifndef MICROMOUSE_CONFIG_H
#define MICROMOUSE_CONFIG_H

#include <stdint.h>

/* ---- firmware identity (HELLO) ---- */
#define FIRMWARE_MAJOR 0
#define FIRMWARE_MINOR 1
#define FIRMWARE_PATCH 0

/* ---- maze capacity: the RAM budget (docs/FIRMWARE.md, memory map) is for 16x16 ---- */
#define MAZE_MAX_WIDTH 16
#define MAZE_MAX_HEIGHT 16
#define MAZE_MAX_CELLS (MAZE_MAX_WIDTH * MAZE_MAX_HEIGHT)
#define START_CELL_X 0
#define START_CELL_Y 0
#define START_HEADING 0 /* North (docs/CONVENTIONS.md) */

/* ---- serial link ---- */
#ifndef SERIAL_BAUD
#define SERIAL_BAUD 115200UL        /* 250000/500000/1000000 are exact on a 16 MHz AVR */
#endif
#define HEARTBEAT_PERIOD_MS 500U     /* HEARTBEAT: 2 per second (schema) */
#define HELLO_REPEAT_MS 1000U        /* HELLO again until the host has sent a valid frame */
#define LINK_LOST_MS 1500U           /* no valid frame for this long: the host is gone */

/* ---- pins (Arduino Nano numbering; must match docs/SIM.md) ---- */
#define PIN_ENCODER_LEFT_A 2   /* PD2, INT0 */
#define PIN_ENCODER_RIGHT_A 3  /* PD3, INT1 */
#define PIN_ENCODER_LEFT_B 4   /* PD4 */
#define PIN_ENCODER_RIGHT_B 5  /* PD5 */
#define PIN_MOTOR_LEFT_IN1 6   /* TB6612 AIN1, PD6 */
#define PIN_MOTOR_LEFT_IN2 7   /* TB6612 AIN2, PD7 */
#define PIN_MOTOR_RIGHT_IN1 8  /* TB6612 BIN1, PB0 */
#define PIN_MOTOR_LEFT_PWM 9   /* TB6612 PWMA, OC1A */
#define PIN_MOTOR_RIGHT_PWM 10 /* TB6612 PWMB, OC1B */
#define PIN_MOTOR_RIGHT_IN2 11 /* TB6612 BIN2, PB3 */
#define PIN_MOTOR_STBY 12      /* TB6612 STBY, PB4, high = enabled */
#define PIN_DEBUG 13           /* PB5: measured regions (measure.h); nothing else */
#define PIN_EMITTER_SIDE 18    /* A4 / PC4: emitters of IR 0 (LEFT) and 3 (RIGHT) */
#define PIN_EMITTER_FRONT 19   /* A5 / PC5: emitters of IR 1 and 2 (FRONT_LEFT, FRONT_RIGHT) */
#define ADC_CHANNEL_BATTERY 7  /* A7, divider 1:2 */
#define BATTERY_DIVIDER 2      /* battery_mv = BATTERY_DIVIDER * pin_mv */
#define ADC_REFERENCE_MV 5000UL

/* ---- hardware senses: flip for a robot wired the other way round ---- */
#define ENCODER_LEFT_SIGN 1    /* +1: forward counts up with A != B on an A edge */
#define ENCODER_RIGHT_SIGN 1   /* the simulator delivers forward = up on both wheels */
#define MOTOR_LEFT_SIGN 1      /* +1: IN1 high, IN2 low drives the wheel forward */
#define MOTOR_RIGHT_SIGN 1

/* ---- IR sensing: emitter on minus emitter off ---- */
#define IR_SENSOR_COUNT 4
#define IR_EMITTER_SETTLE_US 20   /* photodiode rise time: two conversions (26 us) in ir_sensors.cpp */
/* ADC clock = 16 MHz / 16 = 1 MHz: 13 us per conversion (instead of the core's 104 us), so the
 * twelve conversions of an acquisition take about 170 us. 1 MHz keeps about 8-9 bits of accuracy,
 * ample for wall detection; the datasheet's full 10 bits need <= 200 kHz. */
#define ADC_PRESCALER_BITS 4      /* ADPS2 = 1: divide by 16 */

/* ---- safety ---- */
#define WATCHDOG_TIMEOUT WDTO_500MS  /* the loop resets it; a flood takes under 3 ms */

/* ---- motion: the constants of emulator/controller/motion.py live in motion.h ---- */

/* ---- code size ---- */
/* Out of line and never cloned for a constant argument: LTO clones a method of one of the
 * controller's members for its constant this, and the clone reaches each field with a 4-byte
 * absolute lds/sts; through this a field is a 2-byte ldd/std (displacement up to 63). clang (the
 * fuzz build) has no noclone. */
#if defined(__GNUC__) && !defined(__clang__)
#define OUT_OF_LINE_THIS __attribute__((noinline, noclone))
#else
#define OUT_OF_LINE_THIS __attribute__((noinline))
#endif

/* ---- calibration sampling ---- */
#define CALIBRATION_PROGRESS_EVERY 16  /* an IN_PROGRESS ACK every this many samples */

#endif /* MICROMOUSE_CONFIG_H */
