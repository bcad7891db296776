/* encoders.h: the wheel encoders on INT0 (left A) and INT1 (right A), quadrature channel B read in
 * the interrupt (docs/SIM.md: on a change of A, count up when A != B). Counts are cumulative,
 * forward positive. */
#ifndef MICROMOUSE_ENCODERS_H
#define MICROMOUSE_ENCODERS_H

#include <stdint.h>

/* Attaches the interrupts in CHANGE (edge) mode: the reset low-level mode makes simavr 3x slower
 * and would fire continuously on a real board with the pin held low. */
void encoders_init();
/* Both counts, read atomically. */
void encoders_read(int32_t *left, int32_t *right);

#endif /* MICROMOUSE_ENCODERS_H */
