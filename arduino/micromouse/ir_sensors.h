/* ir_sensors.h: the four IR wall sensors (ADC 0..3) with their two emitter groups (side A4,
 * front A5), and the battery voltage (ADC 7). Each reading is emitter-on minus emitter-off, which
 * rejects the ambient light that troubled the paper's robot.
 *
 * The acquisition runs in the background, interrupt-driven (one ADC-complete interrupt per
 * conversion, about 60 cycles each): ir_start() begins the sequence, ir_done() says when the
 * readings are there (about 170 us later), ir_results() hands them over. So the control tick
 * never busy-waits on the ADC or the emitter settling. */
#ifndef MICROMOUSE_IR_SENSORS_H
#define MICROMOUSE_IR_SENSORS_H

#include <stdint.h>

void ir_init();
void ir_start();
bool ir_done();
/* The last complete acquisition: ir_raw[4] (on - off, floored at 0) and the battery in mV. */
void ir_results(uint16_t *ir_raw, uint16_t *battery_mv);
/* Bit per sensor: its emitter is on now. */
uint8_t ir_emitters_state();

#endif /* MICROMOUSE_IR_SENSORS_H */
