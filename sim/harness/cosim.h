/* cosim.h: pin-level co-simulation. Analog inputs with an "emitter off" and an "emitter on"
 * voltage (switched at the cycle the emitter pin changes), digital input levels scheduled at
 * exact cycles (encoder edges), and a snapshot of the outputs (PWM registers, ports). */
#ifndef MMSIM_COSIM_H
#define MMSIM_COSIM_H

#include <stdint.h>
#include <stdio.h>
#include <sim_avr.h>

#define COSIM_ADC_CHANNELS 8
#define COSIM_MAX_EVENTS 65536

typedef struct cosim_pin_event_t {
	avr_cycle_count_t cycle;
	uint64_t order; /* ties keep the order they were given in */
	char port;
	uint8_t bit, level;
} cosim_pin_event_t;

typedef struct cosim_adc_t {
	uint32_t off_mv, on_mv;
	char emitter_port; /* 0: no emitter, the channel always reads off_mv */
	uint8_t emitter_bit;
} cosim_adc_t;

struct cosim_t;

/* one hooked emitter pin: the parameter of its IRQ callback */
typedef struct cosim_emitter_hook_t {
	struct cosim_t *cosim;
	char port;
	uint8_t bit;
} cosim_emitter_hook_t;

#define COSIM_MAX_EMITTER_PINS 8

typedef struct cosim_t {
	avr_t *avr;
	cosim_emitter_hook_t emitter_hooks[COSIM_MAX_EMITTER_PINS];
	int emitter_hook_count;
	cosim_adc_t adc[COSIM_ADC_CHANNELS];
	/* binary heap of pending pin events, earliest first */
	cosim_pin_event_t events[COSIM_MAX_EVENTS];
	size_t event_count;
	uint64_t next_order;
	/* the level last driven on each input pin of ports B, C, D; -1: never driven */
	int8_t driven_level[3][8];
} cosim_t;

void cosim_init(cosim_t *cosim, avr_t *avr);
/* Ties ADC channel `channel` to an emitter pin (port 0 = none). Returns -1 for a bad argument. */
int cosim_set_emitter(cosim_t *cosim, int channel, char port, int bit);
/* Sets both voltages of a channel and applies the one for the emitter's present state. */
int cosim_set_adc_mv(cosim_t *cosim, int channel, uint32_t off_mv, uint32_t on_mv);
/* Schedules an input level on a pin at an absolute cycle (now or earlier: at once).
 * Returns -1 when the queue is full or the pin is bad. */
int cosim_schedule_pin(cosim_t *cosim, avr_cycle_count_t cycle, char port, int bit, int level);
/* The cycle of the earliest pending event, or UINT64_MAX. */
avr_cycle_count_t cosim_next_event_cycle(const cosim_t *cosim);
/* Applies all events due at or before the present cycle. */
void cosim_apply_due_events(cosim_t *cosim);
/* After a reset of the MCU: drives every analog channel and every driven pin again, since the
 * outside world did not change when the MCU reset. */
void cosim_reapply_inputs(cosim_t *cosim);
/* One line of `key=value` pairs: cycle, timer compare registers, timer modes, ports. */
void cosim_write_outputs(const cosim_t *cosim, FILE *out);

#endif
