/* probes.h: cycle-exact measurements the firmware asks for: regions marked by the debug pin
 * (cycles from its rising to its falling edge, per region id taken from GPIOR0), inner regions
 * marked by writes to GPIOR1 (an id opens one, 0 ends it; they may contain pin regions), and the stack
 * high-water mark (SRAM between the end of static data and the stack that was never written). */
#ifndef MMSIM_PROBES_H
#define MMSIM_PROBES_H

#include <stdint.h>
#include <stdio.h>
#include <sim_avr.h>

#define PROBES_REGION_COUNT 256

typedef struct region_stats_t {
	uint64_t count;
	uint64_t min_cycles, max_cycles, last_cycles, total_cycles;
} region_stats_t;

typedef struct probes_t {
	avr_t *avr;
	/* debug pin */
	int pin_high;
	uint8_t open_region_id;
	avr_cycle_count_t open_cycle;
	/* GPIOR1 channel */
	uint8_t inner_open_id; /* 0: none open */
	avr_cycle_count_t inner_open_cycle;
	region_stats_t regions[PROBES_REGION_COUNT];
	/* stack */
	uint16_t static_end;        /* first SRAM byte after .data/.bss/.noinit (symbol _end) */
	uint16_t lowest_touched;    /* lowest address written since the paint, over all runs */
} probes_t;

/* Hooks the debug pin (port letter, bit) and remembers where static data ends. */
void probes_init(probes_t *probes, avr_t *avr, char debug_port, int debug_bit, uint16_t static_end);
/* Fills the SRAM from static_end to RAMEND with the paint pattern; call after every reset
 * (simavr clears the SRAM on reset) and before the first instruction runs. */
void probes_paint_stack(probes_t *probes);
/* Scans the painted area and lowers lowest_touched; cheap, call it often (a reset repaints). */
void probes_scan_stack(probes_t *probes);
/* Bytes between static_end and the lowest address ever written: the never-used SRAM. */
unsigned probes_stack_unused_bytes(const probes_t *probes);
/* Writes the measurements as two JSON members, `"stack": {...}, "regions": {...}`. */
void probes_write_json(const probes_t *probes, FILE *out);
/* Writes a human-readable summary. */
void probes_write_text(const probes_t *probes, FILE *out);

#endif
