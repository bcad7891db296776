# Builds the simavr harness that runs the firmware ELF behind a pty (see docs/SIM.md).
# Needs: gcc, make, libsimavr-dev (Debian), i.e. `apt-get install gcc make libsimavr-dev`.
#   make -C sim              -> sim/build/mmsim
#   make -C sim testsketch   -> sim/build/testsketch.elf (needs gcc-avr avr-libc)

CC ?= cc
CFLAGS ?= -O2 -g -Wall -Wextra -Wno-missing-field-initializers
SIMAVR_CFLAGS := $(shell pkg-config --cflags simavr 2>/dev/null || echo -I/usr/include/simavr)
SIMAVR_LIBS := -lsimavr -lutil
BUILD := build

SOURCES := $(wildcard harness/*.c)
HEADERS := $(wildcard harness/*.h)

all: $(BUILD)/mmsim

$(BUILD)/mmsim: $(SOURCES) $(HEADERS) Makefile
	@mkdir -p $(BUILD)
	$(CC) $(CFLAGS) $(SIMAVR_CFLAGS) -o $@.tmp $(SOURCES) $(SIMAVR_LIBS)
	mv $@.tmp $@

AVR_CC ?= avr-gcc
AVR_FLAGS := -mmcu=atmega328p -DF_CPU=16000000UL -Os -g -Wall -Wextra

testsketch: $(BUILD)/testsketch.elf

$(BUILD)/testsketch.elf: testsketch/testsketch.c Makefile
	@mkdir -p $(BUILD)
	$(AVR_CC) $(AVR_FLAGS) -o $@.tmp $<
	mv $@.tmp $@

clean:
	rm -rf $(BUILD)

.PHONY: all testsketch clean
