/* measure.h: mark a region whose CPU cycles the simavr harness measures (docs/SIM.md): the debug
 * pin D13 (PB5) is high for the region, GPIOR0 holds the region id at the rising edge. Two
 * instructions each; on a real board the pin shows the region on a scope. No-ops off the AVR. */
#ifndef MICROMOUSE_MEASURE_H
#define MICROMOUSE_MEASURE_H

#define MEASURE_REGION_TICK 1   /* one control tick's work */
#define MEASURE_REGION_FLOOD 2  /* one full flood fill */

#if defined(__AVR__)
#include <avr/io.h>
#define MEASURE_BEGIN(region_id) do { GPIOR0 = (region_id); PORTB |= _BV(PB5); } while (0)
#define MEASURE_END() do { PORTB &= ~_BV(PB5); } while (0)
#else
#define MEASURE_BEGIN(region_id) do { } while (0)
#define MEASURE_END() do { } while (0)
#endif

#include <stdint.h>
/* The firmware's own figure of region 2: FloodFill::flood reads board_cycles() at its start and
 * hands it here at its end; app.cpp keeps the cycles of the last flood for
 * DIAGNOSTICS.flood_cycles (board clock, 4 us steps; interrupts during the flood included). */
void measure_flood_done(uint32_t start_cycles);

#endif /* MICROMOUSE_MEASURE_H */
