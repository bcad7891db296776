/* elf_symbols.c: a minimal ELF32 symbol-table reader (no libelf needed), used to find where the
 * firmware's static data ends so the harness can paint and later measure the unused stack. */
#include "elf_symbols.h"

#include <elf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned char *read_whole_file(const char *path, size_t *size_out)
{
	FILE *file = fopen(path, "rb");
	if (!file)
		return NULL;
	unsigned char *buffer = NULL;
	if (fseek(file, 0, SEEK_END) == 0) {
		long size = ftell(file);
		if (size > 0 && fseek(file, 0, SEEK_SET) == 0) {
			buffer = malloc((size_t)size);
			if (buffer && fread(buffer, 1, (size_t)size, file) != (size_t)size) {
				free(buffer);
				buffer = NULL;
			}
			*size_out = (size_t)size;
		}
	}
	fclose(file);
	return buffer;
}

int elf_symbol_value(const char *path, const char *name, uint32_t *value)
{
	size_t size = 0;
	unsigned char *image = read_whole_file(path, &size);
	if (!image)
		return -1;
	int result = -1;
	const Elf32_Ehdr *header = (const Elf32_Ehdr *)image;
	if (size < sizeof(*header) || memcmp(header->e_ident, ELFMAG, SELFMAG) != 0 ||
	    header->e_ident[EI_CLASS] != ELFCLASS32 || header->e_shentsize != sizeof(Elf32_Shdr) ||
	    header->e_shoff + (size_t)header->e_shnum * sizeof(Elf32_Shdr) > size)
		goto done;
	const Elf32_Shdr *sections = (const Elf32_Shdr *)(image + header->e_shoff);
	result = -2;
	for (unsigned index = 0; index < header->e_shnum; index++) {
		const Elf32_Shdr *symtab = &sections[index];
		if (symtab->sh_type != SHT_SYMTAB || symtab->sh_link >= header->e_shnum)
			continue;
		const Elf32_Shdr *strtab = &sections[symtab->sh_link];
		if (symtab->sh_offset + (size_t)symtab->sh_size > size ||
		    strtab->sh_offset + (size_t)strtab->sh_size > size)
			continue;
		const Elf32_Sym *symbols = (const Elf32_Sym *)(image + symtab->sh_offset);
		size_t count = symtab->sh_size / sizeof(Elf32_Sym);
		const char *strings = (const char *)(image + strtab->sh_offset);
		for (size_t s = 0; s < count; s++) {
			if (symbols[s].st_name >= strtab->sh_size)
				continue;
			const char *symbol_name = strings + symbols[s].st_name;
			size_t room = strtab->sh_size - symbols[s].st_name;
			if (strnlen(symbol_name, room) < room && strcmp(symbol_name, name) == 0) {
				*value = symbols[s].st_value;
				result = 0;
				goto done;
			}
		}
	}
done:
	free(image);
	return result;
}
