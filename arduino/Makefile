# Build the micromouse sketch with Debian's avr-gcc and Arduino core (no IDE needed), and the
# native host build of its logic for the tests.
#   make              build/micromouse.elf and .hex (Arduino Nano, ATmega328P, 16 MHz)
#   make size         avr-size figures against the budgets (fails when one is broken)
#   make native       build/native/libmicromouse.so (g++, loaded by the tests with ctypes)
#   make clean
# Variables: ARDUINO_DIR (the core), SERIAL_BAUD, EXTRA_FLAGS.

ARDUINO_DIR ?= /usr/share/arduino/hardware/arduino/avr
CORE_DIR := $(ARDUINO_DIR)/cores/arduino
VARIANT_DIR := $(ARDUINO_DIR)/variants/eightanaloginputs
SKETCH_DIR := micromouse
NATIVE_DIR := native
BUILD_DIR := build
MCU := atmega328p
F_CPU := 16000000L

CC := avr-gcc
CXX := avr-g++
AR := avr-gcc-ar
OBJCOPY := avr-objcopy
SIZE := avr-size

# Project build (this Makefile) and the Arduino IDE build have budgets of their own: see
# groundstation/commands/firmware.py (FLASH_BUDGET_BYTES, IDE_FLASH_BUDGET_BYTES, RAM_BUDGET_BYTES).
FLASH_BUDGET_BYTES := 21504
RAM_BUDGET_BYTES := 1280

DEFINES := -mmcu=$(MCU) -DF_CPU=$(F_CPU) -DARDUINO=10819 -DARDUINO_AVR_NANO -DARDUINO_ARCH_AVR \
	-DDECIMAL_DIG=__DECIMAL_DIG__ $(if $(SERIAL_BAUD),-DSERIAL_BAUD=$(SERIAL_BAUD)UL) $(EXTRA_FLAGS)
INCLUDES := -I$(CORE_DIR) -I$(VARIANT_DIR) -I$(SKETCH_DIR)
# The compiler flags, one line each (they go to the link too: with LTO the code is generated there):
#   -Os                         optimise for size (the ATmega328P has 32 KB of flash)
#   -g                          debug information in the ELF (not in the flash image)
#   -Wall -Wextra               warnings
#   -ffunction-sections -fdata-sections  one section per function and object, so --gc-sections
#                               drops what nothing calls
#   -MMD                        dependency files, so a header change rebuilds what includes it
#   -flto                       link-time optimisation: inlining and dead-code removal across files
#   -mcall-prologues            save/restore registers through shared prologue code (smaller)
#   -mrelax                     let the linker shorten calls and jumps whose target is near
#   -fno-jump-tables            a switch as compares, not a table (the tables cost more flash here)
# SIZE_FLAGS: optimisations -Os keeps that cost the AVR (few registers, 2-byte stack slots) more
# than they save, each measured on the whole sketch (docs/FIRMWARE.md, build flags):
#   -fno-tree-loop-optimize -fno-move-loop-invariants  no loop rewrites and hoisting (register
#                               pressure: pushes and stack slots)
#   -fno-gcse                   no global common-subexpression motion (the same, across branches)
#   -fno-inline-small-functions inline only what is marked inline or called once
#   -fno-tree-vrp               no value-range specialisation (duplicated code paths)
SIZE_FLAGS := -fno-tree-loop-optimize -fno-move-loop-invariants -fno-gcse -fno-inline-small-functions \
	-fno-tree-vrp
COMMON := -g -Os -Wall -Wextra -ffunction-sections -fdata-sections -MMD -flto -mcall-prologues -mrelax \
	-fno-jump-tables $(SIZE_FLAGS)
CFLAGS := $(COMMON) -std=gnu11 -fno-fat-lto-objects
# C++ as the Arduino IDE compiles it: no exceptions, no thread-safe statics, narrowing a warning.
CXXFLAGS := $(COMMON) -std=gnu++11 -fpermissive -fno-exceptions -fno-threadsafe-statics \
	-Wno-error=narrowing
# The core is not ours: compile it quietly.
CORE_WARNINGS := -w
#   -fuse-linker-plugin         LTO at the link;  -Wl,--gc-sections  drop unused sections
LDFLAGS := -Os -g -flto -fuse-linker-plugin -Wl,--gc-sections -mcall-prologues -mrelax -fno-jump-tables \
	$(SIZE_FLAGS) -mmcu=$(MCU)

SKETCH_SOURCES := $(wildcard $(SKETCH_DIR)/*.cpp)
SKETCH_HEADERS := $(wildcard $(SKETCH_DIR)/*.h)
SKETCH_OBJECTS := $(patsubst $(SKETCH_DIR)/%.cpp,$(BUILD_DIR)/sketch/%.o,$(SKETCH_SOURCES)) \
	$(BUILD_DIR)/sketch/micromouse.ino.o
CORE_C := $(wildcard $(CORE_DIR)/*.c)
CORE_CPP := $(wildcard $(CORE_DIR)/*.cpp)
CORE_S := $(wildcard $(CORE_DIR)/*.S)
CORE_OBJECTS := $(patsubst $(CORE_DIR)/%,$(BUILD_DIR)/core/%.o,$(CORE_C) $(CORE_CPP) $(CORE_S))

ELF := $(BUILD_DIR)/micromouse.elf
HEX := $(BUILD_DIR)/micromouse.hex

.PHONY: all size native clean check-tools
all: check-tools $(HEX)

check-tools:
	@command -v $(CXX) >/dev/null || { echo "avr-g++ missing: apt-get install gcc-avr avr-libc" >&2; exit 2; }
	@test -f $(CORE_DIR)/Arduino.h || { echo "Arduino core missing at $(CORE_DIR): apt-get install arduino-core-avr" >&2; exit 2; }

$(BUILD_DIR)/core/%.c.o: $(CORE_DIR)/%.c
	@mkdir -p $(dir $@)
	$(CC) -c $(CFLAGS) $(CORE_WARNINGS) $(DEFINES) $(INCLUDES) $< -o $@
$(BUILD_DIR)/core/%.cpp.o: $(CORE_DIR)/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) -c $(CXXFLAGS) $(CORE_WARNINGS) $(DEFINES) $(INCLUDES) $< -o $@
$(BUILD_DIR)/core/%.S.o: $(CORE_DIR)/%.S
	@mkdir -p $(dir $@)
	$(CC) -c -g -x assembler-with-cpp -flto -MMD $(DEFINES) $(INCLUDES) $< -o $@
$(BUILD_DIR)/core.a: $(CORE_OBJECTS)
	rm -f $@
	$(AR) rcs $@ $^

$(BUILD_DIR)/sketch/%.o: $(SKETCH_DIR)/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) -c $(CXXFLAGS) $(DEFINES) $(INCLUDES) $< -o $@
# The IDE's rule for the .ino: C++ with Arduino.h included first.
$(BUILD_DIR)/sketch/micromouse.ino.o: $(SKETCH_DIR)/micromouse.ino
	@mkdir -p $(dir $@)
	$(CXX) -c $(CXXFLAGS) $(DEFINES) $(INCLUDES) -x c++ -include Arduino.h $< -o $@

$(ELF): $(SKETCH_OBJECTS) $(BUILD_DIR)/core.a
	$(CC) $(LDFLAGS) -o $@ $(SKETCH_OBJECTS) $(BUILD_DIR)/core.a -lm
$(HEX): $(ELF)
	$(OBJCOPY) -O ihex -R .eeprom $< $@
	@$(SIZE) $<

# Flash = .text + .data; static RAM = .data + .bss + .noinit (what avr-size -C calls Data).
size: all
	@$(SIZE) -A $(ELF) | awk -v flash_budget=$(FLASH_BUDGET_BYTES) -v ram_budget=$(RAM_BUDGET_BYTES) \
	  '$$1==".text"{t=$$2} $$1==".data"{d=$$2} $$1==".bss"{b=$$2} $$1==".noinit"{n=$$2} \
	   END{flash=t+d; ram=d+b+n; \
	       printf "flash %d B of %d budget (%.1f%%)\nstatic RAM (data+bss) %d B of %d budget (%.1f%%)\n", \
	              flash, flash_budget, 100*flash/flash_budget, ram, ram_budget, 100*ram/ram_budget; \
	       if (flash > flash_budget || ram > ram_budget) { print "BUDGET BROKEN" > "/dev/stderr"; exit 1 }}'

# ---- native host build of the logic (tests) ----
HOST_CXX ?= g++
NATIVE_SOURCES := $(SKETCH_SOURCES) $(wildcard $(NATIVE_DIR)/*.cpp)
NATIVE_LIB := $(BUILD_DIR)/native/libmicromouse.so
NATIVE_FLAGS := -std=gnu++11 -O2 -g -Wall -Wextra -Werror -fPIC -shared -fno-exceptions \
	-Wno-stringop-truncation -I$(SKETCH_DIR) -I$(NATIVE_DIR) -DMICROMOUSE_NATIVE=1
native: $(NATIVE_LIB)
$(NATIVE_LIB): $(NATIVE_SOURCES) $(SKETCH_HEADERS) $(wildcard $(NATIVE_DIR)/*.h)
	@mkdir -p $(dir $@)
	$(HOST_CXX) $(NATIVE_FLAGS) $(NATIVE_SOURCES) -o $@.tmp && mv $@.tmp $@

clean:
	rm -rf $(BUILD_DIR)

-include $(wildcard $(BUILD_DIR)/sketch/*.d)
