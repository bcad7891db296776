/* ir_sensors.h: the four IR wall sensors (ADC 0..3) with their two emitter groups (side A4,
 * front A5), and the battery voltage (ADC 7). Each reading is emitter-on minus emitter-off, which
 * rejects the ambient light that troubled the paper's robot. */
#ifndef MICROMOUSE_IR_SENSORS_H
#define MICROMOUSE_IR_SENSORS_H

#include <stdint.h>

void ir_init();
/* Reads all four sensors (about 110 us: eight conversions at 1 MHz ADC clock, two settles). */
void ir_read(uint16_t *ir_raw);
uint16_t battery_read_mv();
/* Bit per sensor: its emitter is on now (HIL_ACTUATOR.ir_emitters). */
uint8_t ir_emitters_state();

#endif /* MICROMOUSE_IR_SENSORS_H */
