/* elf_symbols.h: look up the value of a named symbol in a 32-bit little-endian ELF file
 * (the avr-gcc output), e.g. `_end` or `__bss_end`, the first SRAM byte after the static data. */
#ifndef MMSIM_ELF_SYMBOLS_H
#define MMSIM_ELF_SYMBOLS_H

#include <stdint.h>

/* Returns 0 and sets *value when `name` is in the symbol table of `path`; -1 when the file cannot
 * be read or is not a 32-bit ELF, -2 when the symbol is absent. */
int elf_symbol_value(const char *path, const char *name, uint32_t *value);

#endif
