/* probes.c: debug-pin region timing and stack painting; see probes.h and docs/SIM.md. */
#include "probes.h"

#include <avr_ioport.h>
#include <string.h>

#define REG_GPIOR0 0x3E
#define REG_GPIOR1 0x4A /* data address: the inner-region channel */

/* An address-dependent pattern: a stack byte that happens to equal its pattern is rare. */
static uint8_t paint_byte(uint16_t address)
{
	return (uint8_t)(0xA5 ^ (address & 0xFF) ^ (address >> 8));
}

static void record(region_stats_t *region, uint64_t cycles)
{
	if (region->count == 0 || cycles < region->min_cycles)
		region->min_cycles = cycles;
	if (cycles > region->max_cycles)
		region->max_cycles = cycles;
	region->last_cycles = cycles;
	region->total_cycles += cycles;
	region->count++;
}

/* GPIOR1: a write of a region id opens an inner region, a write of 0 ends it (a new id ends the
 * open one first). Independent of the pin, so it may contain pin regions or lie inside one. */
static void on_gpior1_write(struct avr_t *avr, avr_io_addr_t addr, uint8_t value, void *param)
{
	probes_t *probes = param;
	avr->data[addr] = value;
	if (probes->inner_open_id) {
		record(&probes->regions[probes->inner_open_id], avr->cycle - probes->inner_open_cycle);
		probes->inner_open_id = 0;
	}
	if (value) {
		probes->inner_open_id = value;
		probes->inner_open_cycle = avr->cycle;
	}
}

static void on_debug_pin(struct avr_irq_t *irq, uint32_t value, void *param)
{
	(void)irq;
	probes_t *probes = param;
	int high = value != 0;
	if (high == probes->pin_high)
		return; /* a write that did not change the pin */
	probes->pin_high = high;
	avr_t *avr = probes->avr;
	if (high) {
		probes->open_region_id = avr->data[REG_GPIOR0];
		probes->open_cycle = avr->cycle;
		return;
	}
	record(&probes->regions[probes->open_region_id], avr->cycle - probes->open_cycle);
}

void probes_init(probes_t *probes, avr_t *avr, char debug_port, int debug_bit, uint16_t static_end)
{
	memset(probes, 0, sizeof(*probes));
	probes->avr = avr;
	probes->static_end = static_end;
	probes->lowest_touched = avr->ramend + 1;
	avr_irq_t *pin = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(debug_port), debug_bit);
	if (pin)
		avr_irq_register_notify(pin, on_debug_pin, probes);
	avr_register_io_write(avr, REG_GPIOR1, on_gpior1_write, probes);
}

void probes_paint_stack(probes_t *probes)
{
	avr_t *avr = probes->avr;
	/* the stack pointer sits at RAMEND after a reset; leave nothing live unpainted above it */
	for (uint32_t address = probes->static_end; address <= avr->ramend; address++)
		avr->data[address] = paint_byte((uint16_t)address);
	probes->pin_high = 0;
	probes->inner_open_id = 0;
}

void probes_scan_stack(probes_t *probes)
{
	const uint8_t *data = probes->avr->data;
	for (uint32_t address = probes->static_end; address < probes->lowest_touched; address++) {
		if (data[address] != paint_byte((uint16_t)address)) {
			probes->lowest_touched = (uint16_t)address;
			return;
		}
	}
}

unsigned probes_stack_unused_bytes(const probes_t *probes)
{
	return (unsigned)(probes->lowest_touched - probes->static_end);
}

void probes_write_json(const probes_t *probes, FILE *out)
{
	fprintf(out, "\"stack\": {\"static_end\": %u, \"ramend\": %u, \"lowest_touched\": %u, "
	        "\"unused_bytes\": %u}, \"regions\": {",
	        probes->static_end, probes->avr->ramend, probes->lowest_touched,
	        probes_stack_unused_bytes(probes));
	const char *separator = "";
	for (int id = 0; id < PROBES_REGION_COUNT; id++) {
		const region_stats_t *region = &probes->regions[id];
		if (!region->count)
			continue;
		fprintf(out, "%s\"%d\": {\"count\": %llu, \"min_cycles\": %llu, \"mean_cycles\": %.1f, "
		        "\"max_cycles\": %llu, \"last_cycles\": %llu, \"total_cycles\": %llu}",
		        separator, id, (unsigned long long)region->count,
		        (unsigned long long)region->min_cycles,
		        (double)region->total_cycles / (double)region->count,
		        (unsigned long long)region->max_cycles, (unsigned long long)region->last_cycles,
		        (unsigned long long)region->total_cycles);
		separator = ", ";
	}
	fputc('}', out);
}

void probes_write_text(const probes_t *probes, FILE *out)
{
	fprintf(out, "stack: %u bytes of SRAM never used (static data ends at 0x%04x, lowest stack "
	        "byte written 0x%04x, RAMEND 0x%04x)\n",
	        probes_stack_unused_bytes(probes), probes->static_end, probes->lowest_touched,
	        probes->avr->ramend);
	for (int id = 0; id < PROBES_REGION_COUNT; id++) {
		const region_stats_t *region = &probes->regions[id];
		if (!region->count)
			continue;
		fprintf(out, "region %d: %llu times, cycles min %llu mean %.1f max %llu last %llu\n", id,
		        (unsigned long long)region->count, (unsigned long long)region->min_cycles,
		        (double)region->total_cycles / (double)region->count,
		        (unsigned long long)region->max_cycles, (unsigned long long)region->last_cycles);
	}
}
