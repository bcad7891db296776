/* measure.h: mark a region whose CPU cycles the simavr harness measures (docs/SIM.md): the debug
 * pin D13 (PB5) is high for the region, GPIOR0 holds the region id at the rising edge. Two
 * instructions each; on a real board the pin shows the region on a scope. An inner region is
 * marked by writing its id to GPIOR1 and 0 at its end (one instruction each, not on the pin):
 * it may contain pin regions (the plan contains floods). No-ops off the AVR. */
#ifndef MICROMOUSE_MEASURE_H
#define MICROMOUSE_MEASURE_H

#define MEASURE_REGION_TICK 1   /* one control tick's work */
#define MEASURE_REGION_FLOOD 2  /* one full flood fill */
#define MEASURE_REGION_PLAN 3   /* the planning on entering a cell (inner region, GPIOR1) */

#if defined(__AVR__)
#include <avr/io.h>
#define MEASURE_BEGIN(region_id) do { GPIOR0 = (region_id); PORTB |= _BV(PB5); } while (0)
#define MEASURE_END() do { PORTB &= ~_BV(PB5); } while (0)
#define MEASURE_INNER_BEGIN(region_id) do { GPIOR1 = (region_id); } while (0)
#define MEASURE_INNER_END() do { GPIOR1 = 0; } while (0)
#else
#define MEASURE_BEGIN(region_id) do { } while (0)
#define MEASURE_END() do { } while (0)
#define MEASURE_INNER_BEGIN(region_id) do { } while (0)
#define MEASURE_INNER_END() do { } while (0)
#endif

#endif /* MICROMOUSE_MEASURE_H */
