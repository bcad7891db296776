/* eeprom_file.h: keeps the simulated EEPROM in a file: loaded at start, saved when it changed
 * (periodically, before a reset and at exit), written atomically (temporary file + rename). */
#ifndef MMSIM_EEPROM_FILE_H
#define MMSIM_EEPROM_FILE_H

#include <stddef.h>
#include <stdint.h>
#include <sim_avr.h>

typedef struct eeprom_file_t {
	const char *path;    /* NULL: no file, the EEPROM lives only as long as the process */
	uint8_t *eeprom;     /* simavr's own EEPROM bytes */
	size_t size;
	uint8_t saved[4096]; /* what the file holds */
	int file_matches;    /* the file exists and holds `saved` */
} eeprom_file_t;

/* Finds the EEPROM and loads `path` into it when the file exists (a shorter file fills the
 * start; the rest stays erased, 0xFF). Returns 0, or -1 with a message in `error`. */
int eeprom_file_open(eeprom_file_t *file, avr_t *avr, const char *path, char *error, size_t error_size);
/* Saves when the EEPROM differs from the file. Returns 0, or -1 with errno set. */
int eeprom_file_save_if_changed(eeprom_file_t *file);

#endif
