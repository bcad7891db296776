/* cosim.c: see cosim.h. Register addresses are the ATmega328P's data-space addresses. */
#include "cosim.h"

#include <avr_adc.h>
#include <avr_ioport.h>
#include <string.h>

enum {
	REG_PINB = 0x23, REG_DDRB = 0x24, REG_PORTB = 0x25,
	REG_PINC = 0x26, REG_DDRC = 0x27, REG_PORTC = 0x28,
	REG_PIND = 0x29, REG_DDRD = 0x2A, REG_PORTD = 0x2B,
	REG_TCCR0A = 0x44, REG_TCCR0B = 0x45, REG_OCR0A = 0x47, REG_OCR0B = 0x48,
	REG_TCCR1A = 0x80, REG_TCCR1B = 0x81, REG_ICR1L = 0x86, REG_ICR1H = 0x87,
	REG_OCR1AL = 0x88, REG_OCR1AH = 0x89, REG_OCR1BL = 0x8A, REG_OCR1BH = 0x8B,
	REG_TCCR2A = 0xB0, REG_TCCR2B = 0xB1, REG_OCR2A = 0xB3, REG_OCR2B = 0xB4,
};

static int port_register(char port)
{
	switch (port) {
	case 'B': return REG_PORTB;
	case 'C': return REG_PORTC;
	case 'D': return REG_PORTD;
	default: return -1;
	}
}

static int emitter_is_on(const cosim_t *cosim, const cosim_adc_t *adc)
{
	int reg = port_register(adc->emitter_port);
	return reg >= 0 && ((cosim->avr->data[reg] >> adc->emitter_bit) & 1);
}

static void apply_channel(cosim_t *cosim, int channel, int emitter_on)
{
	const cosim_adc_t *adc = &cosim->adc[channel];
	avr_irq_t *irq = avr_io_getirq(cosim->avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + channel);
	if (irq)
		avr_raise_irq(irq, emitter_on ? adc->on_mv : adc->off_mv);
}

/* called at the very cycle an emitter pin changes: switch the channels that follow it */
static void on_emitter_pin(struct avr_irq_t *irq, uint32_t value, void *param)
{
	(void)irq;
	const cosim_emitter_hook_t *hook = param;
	cosim_t *cosim = hook->cosim;
	for (int channel = 0; channel < COSIM_ADC_CHANNELS; channel++) {
		const cosim_adc_t *adc = &cosim->adc[channel];
		if (adc->emitter_port == hook->port && adc->emitter_bit == hook->bit)
			apply_channel(cosim, channel, value != 0);
	}
}

static int hook_emitter_pin(cosim_t *cosim, char port, int bit)
{
	for (int i = 0; i < cosim->emitter_hook_count; i++)
		if (cosim->emitter_hooks[i].port == port && cosim->emitter_hooks[i].bit == bit)
			return 0;
	avr_irq_t *pin = avr_io_getirq(cosim->avr, AVR_IOCTL_IOPORT_GETIRQ(port), bit);
	if (!pin || cosim->emitter_hook_count == COSIM_MAX_EMITTER_PINS)
		return -1;
	cosim_emitter_hook_t *hook = &cosim->emitter_hooks[cosim->emitter_hook_count++];
	hook->cosim = cosim;
	hook->port = port;
	hook->bit = (uint8_t)bit;
	avr_irq_register_notify(pin, on_emitter_pin, hook);
	return 0;
}

void cosim_init(cosim_t *cosim, avr_t *avr)
{
	memset(cosim, 0, sizeof(*cosim));
	cosim->avr = avr;
	memset(cosim->driven_level, -1, sizeof(cosim->driven_level));
}

int cosim_set_emitter(cosim_t *cosim, int channel, char port, int bit)
{
	if (channel < 0 || channel >= COSIM_ADC_CHANNELS)
		return -1;
	if (port && (port_register(port) < 0 || bit < 0 || bit > 7 || hook_emitter_pin(cosim, port, bit) < 0))
		return -1;
	cosim_adc_t *adc = &cosim->adc[channel];
	adc->emitter_port = port;
	adc->emitter_bit = (uint8_t)bit;
	apply_channel(cosim, channel, emitter_is_on(cosim, adc));
	return 0;
}

int cosim_set_adc_mv(cosim_t *cosim, int channel, uint32_t off_mv, uint32_t on_mv)
{
	if (channel < 0 || channel >= COSIM_ADC_CHANNELS)
		return -1;
	cosim_adc_t *adc = &cosim->adc[channel];
	adc->off_mv = off_mv;
	adc->on_mv = on_mv;
	apply_channel(cosim, channel, emitter_is_on(cosim, adc));
	return 0;
}

static void drive_pin(cosim_t *cosim, char port, int bit, int level)
{
	cosim->driven_level[port - 'B'][bit] = (int8_t)level;
	/* A driven input keeps its level when the firmware writes the PORT register: simavr
	 * re-raises every input pin whose PORT bit is set (the internal pull-up) with 1 on each
	 * PORT write, unless the pin is declared external with its level. Without this, a sketch
	 * with pull-ups on its encoder inputs sees a false edge at every write to that port. */
	avr_ioport_external_t external = {.name = (unsigned long)port, .mask = 0, .value = 0};
	for (int b = 0; b < 8; b++) {
		int8_t driven = cosim->driven_level[port - 'B'][b];
		if (driven >= 0) {
			external.mask |= 1u << b;
			if (driven)
				external.value |= 1u << b;
		}
	}
	avr_ioctl(cosim->avr, AVR_IOCTL_IOPORT_SET_EXTERNAL(port), &external);
	avr_irq_t *pin = avr_io_getirq(cosim->avr, AVR_IOCTL_IOPORT_GETIRQ(port), bit);
	if (pin)
		avr_raise_irq(pin, (uint32_t)level);
}

void cosim_reapply_inputs(cosim_t *cosim)
{
	for (int channel = 0; channel < COSIM_ADC_CHANNELS; channel++)
		apply_channel(cosim, channel, emitter_is_on(cosim, &cosim->adc[channel]));
	for (int port = 0; port < 3; port++)
		for (int bit = 0; bit < 8; bit++)
			if (cosim->driven_level[port][bit] >= 0)
				drive_pin(cosim, (char)('B' + port), bit, cosim->driven_level[port][bit]);
}

/* ---- the pin event queue: a binary min-heap on (cycle, order) ---- */

static int event_before(const cosim_pin_event_t *a, const cosim_pin_event_t *b)
{
	return a->cycle < b->cycle || (a->cycle == b->cycle && a->order < b->order);
}

static void swap_events(cosim_pin_event_t *a, cosim_pin_event_t *b)
{
	cosim_pin_event_t t = *a;
	*a = *b;
	*b = t;
}

int cosim_schedule_pin(cosim_t *cosim, avr_cycle_count_t cycle, char port, int bit, int level)
{
	if (port_register(port) < 0 || bit < 0 || bit > 7 || cosim->event_count == COSIM_MAX_EVENTS)
		return -1;
	size_t index = cosim->event_count++;
	cosim->events[index] = (cosim_pin_event_t){
		.cycle = cycle, .order = cosim->next_order++, .port = port,
		.bit = (uint8_t)bit, .level = (uint8_t)(level != 0)};
	while (index > 0) {
		size_t parent = (index - 1) / 2;
		if (!event_before(&cosim->events[index], &cosim->events[parent]))
			break;
		swap_events(&cosim->events[index], &cosim->events[parent]);
		index = parent;
	}
	return 0;
}

avr_cycle_count_t cosim_next_event_cycle(const cosim_t *cosim)
{
	return cosim->event_count ? cosim->events[0].cycle : UINT64_MAX;
}

static cosim_pin_event_t pop_event(cosim_t *cosim)
{
	cosim_pin_event_t first = cosim->events[0];
	cosim->events[0] = cosim->events[--cosim->event_count];
	size_t index = 0;
	for (;;) {
		size_t left = 2 * index + 1, right = left + 1, smallest = index;
		if (left < cosim->event_count && event_before(&cosim->events[left], &cosim->events[smallest]))
			smallest = left;
		if (right < cosim->event_count && event_before(&cosim->events[right], &cosim->events[smallest]))
			smallest = right;
		if (smallest == index)
			break;
		swap_events(&cosim->events[index], &cosim->events[smallest]);
		index = smallest;
	}
	return first;
}

void cosim_apply_due_events(cosim_t *cosim)
{
	while (cosim->event_count && cosim->events[0].cycle <= cosim->avr->cycle) {
		cosim_pin_event_t event = pop_event(cosim);
		drive_pin(cosim, event.port, event.bit, event.level);
	}
}

void cosim_write_outputs(const cosim_t *cosim, FILE *out)
{
	const uint8_t *d = cosim->avr->data;
	fprintf(out,
	        "cycle=%llu ocr0a=%u ocr0b=%u ocr1a=%u ocr1b=%u ocr2a=%u ocr2b=%u icr1=%u "
	        "tccr0a=%u tccr0b=%u tccr1a=%u tccr1b=%u tccr2a=%u tccr2b=%u "
	        "portb=%u portc=%u portd=%u ddrb=%u ddrc=%u ddrd=%u pinb=%u pinc=%u pind=%u",
	        (unsigned long long)cosim->avr->cycle, d[REG_OCR0A], d[REG_OCR0B],
	        d[REG_OCR1AL] | (d[REG_OCR1AH] << 8), d[REG_OCR1BL] | (d[REG_OCR1BH] << 8),
	        d[REG_OCR2A], d[REG_OCR2B], d[REG_ICR1L] | (d[REG_ICR1H] << 8),
	        d[REG_TCCR0A], d[REG_TCCR0B], d[REG_TCCR1A], d[REG_TCCR1B], d[REG_TCCR2A], d[REG_TCCR2B],
	        d[REG_PORTB], d[REG_PORTC], d[REG_PORTD], d[REG_DDRB], d[REG_DDRC], d[REG_DDRD],
	        d[REG_PINB], d[REG_PINC], d[REG_PIND]);
}
