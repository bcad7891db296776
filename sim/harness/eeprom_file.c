/* eeprom_file.c: see eeprom_file.h. */
#include "eeprom_file.h"

#include <avr_eeprom.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>

int eeprom_file_open(eeprom_file_t *file, avr_t *avr, const char *path, char *error, size_t error_size)
{
	memset(file, 0, sizeof(*file));
	file->path = path;
	avr_eeprom_desc_t desc = {.ee = NULL, .offset = 0, .size = 0};
	if (avr_ioctl(avr, AVR_IOCTL_EEPROM_GET, &desc) < 0 && !desc.ee) {
		snprintf(error, error_size, "this MCU model has no EEPROM in simavr");
		return -1;
	}
	file->eeprom = desc.ee;
	file->size = avr->e2end + 1;
	if (file->size > sizeof(file->saved)) {
		snprintf(error, error_size, "EEPROM of %zu bytes is larger than supported", file->size);
		return -1;
	}
	memcpy(file->saved, file->eeprom, file->size);
	if (!path)
		return 0;
	FILE *in = fopen(path, "rb");
	if (!in) {
		if (errno == ENOENT)
			return 0; /* created at the first save */
		snprintf(error, error_size, "%s: cannot read: %s", path, strerror(errno));
		return -1;
	}
	size_t got = fread(file->eeprom, 1, file->size, in);
	int extra = fgetc(in);
	fclose(in);
	if (extra != EOF) {
		snprintf(error, error_size, "%s: larger than the %zu-byte EEPROM", path, file->size);
		return -1;
	}
	(void)got; /* a shorter file fills the start; the tail keeps the erased or ELF contents */
	memcpy(file->saved, file->eeprom, file->size);
	file->file_matches = got == file->size;
	return 0;
}

int eeprom_file_save_if_changed(eeprom_file_t *file)
{
	if (!file->path || !file->eeprom)
		return 0;
	if (file->file_matches && memcmp(file->saved, file->eeprom, file->size) == 0)
		return 0;
	char temporary[4096];
	snprintf(temporary, sizeof(temporary), "%s.tmp", file->path);
	FILE *out = fopen(temporary, "wb");
	if (!out)
		return -1;
	size_t written = fwrite(file->eeprom, 1, file->size, out);
	if (fclose(out) != 0 || written != file->size || rename(temporary, file->path) != 0) {
		remove(temporary);
		return -1;
	}
	memcpy(file->saved, file->eeprom, file->size);
	file->file_matches = 1;
	return 0;
}
