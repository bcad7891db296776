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

FLASH_BUDGET_BYTES := 24576
RAM_BUDGET_BYTES := 1280

DEFINES := -mmcu=$(MCU) -DF_CPU=$(F_CPU) -DARDUINO=10819 -DARDUINO_AVR_NANO -DARDUINO_ARCH_AVR \
	-DDECIMAL_DIG=__DECIMAL_DIG__ $(if $(SERIAL_BAUD),-DSERIAL_BAUD=$(SERIAL_BAUD)UL) $(EXTRA_FLAGS)
INCLUDES := -I$(CORE_DIR) -I$(VARIANT_DIR) -I$(SKETCH_DIR)
# -fwrapv: signed arithmetic wraps (encoder counts and HIL values are int32 and may wrap; without
# it their differences would be undefined behaviour, which the firmware fuzzer's UBSan reports).
# Size flags for the AVR (measured on the whole sketch; the flood and tick cycles in simavr stay
# within their budgets, within 1 % of the default -Os): -Os still hoists loop invariants into
# registers, rewrites loop counters and moves common expressions out of branches (gcse), which on
# the AVR costs more pushes, moves and stack slots than it saves: -fno-tree-loop-optimize
# -fno-move-loop-invariants -114 B, then -fno-gcse -326 B, -fno-inline-small-functions -60 B,
# -fno-tree-vrp and -fno-jump-tables -22 B. They go to the link too: with LTO the code is generated
# there.
SIZE_FLAGS := -fno-tree-loop-optimize -fno-move-loop-invariants -fno-gcse -fno-inline-small-functions \
	-fno-tree-vrp -fno-jump-tables
COMMON := -g -Os -Wall -Wextra -ffunction-sections -fdata-sections -MMD -flto -mcall-prologues -mrelax -fwrapv \
	$(SIZE_FLAGS)
CFLAGS := $(COMMON) -std=gnu11 -fno-fat-lto-objects
CXXFLAGS := $(COMMON) -std=gnu++11 -fpermissive -fno-exceptions -fno-threadsafe-statics \
	-Wno-error=narrowing
# The core is not ours: compile it quietly.
CORE_WARNINGS := -w
# Function placement for -mrelax: the linker shortens a call or jump (4 B) to rcall/rjmp (2 B)
# only when its target lies within +-4 KB, so text_order.ld puts the functions that call each
# other most next to each other (the control tick beside the float library, which it calls about a
# hundred times; ~570 B saved). The linker script is the installed binutils' own default one
# (ld --verbose) with text_order.ld inserted after its *(.text); -ffunction-sections at the link
# gives every function of the LTO output its own section (LTO does not keep the compile's). Only
# this build uses it: the Arduino IDE links with its own flags and the default order.
# `=`, not `:=`: only the link asks avr-gcc for its ld (`make native` needs no avr-gcc); avr5 is
# the ATmega328P's emulation.
LD = $(shell $(CC) -print-prog-name=ld)
LD_EMULATION := avr5
LINKER_SCRIPT := $(BUILD_DIR)/micromouse.x
LDFLAGS := -Os -g -flto -fuse-linker-plugin -Wl,--gc-sections -mcall-prologues -mrelax -fwrapv $(SIZE_FLAGS) -mmcu=$(MCU) \
	-ffunction-sections -Wl,-T,$(LINKER_SCRIPT)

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

# The default script with text_order.ld after its `*(.text)` line; fails when that line or the
# fragment's marker is not found (another binutils' script), instead of linking in the old order.
$(LINKER_SCRIPT): text_order.ld
	@mkdir -p $(dir $@)
	$(LD) -m$(LD_EMULATION) --verbose | sed -n '/^=====/,/^=====/{/^=====/!p}' \
	  | sed '/^ *\*(\.text)$$/r text_order.ld' > $@.tmp
	@grep -q 'micromouse text_order.ld' $@.tmp || { echo "$@: no '*(.text)' line in the default linker script of $(LD)" >&2; exit 1; }
	mv $@.tmp $@
$(ELF): $(SKETCH_OBJECTS) $(BUILD_DIR)/core.a $(LINKER_SCRIPT)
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
NATIVE_FLAGS := -std=gnu++11 -O2 -g -Wall -Wextra -Werror -fPIC -shared -fno-exceptions -fwrapv \
	-Wno-stringop-truncation -I$(SKETCH_DIR) -I$(NATIVE_DIR) -DMICROMOUSE_NATIVE=1
native: $(NATIVE_LIB)
$(NATIVE_LIB): $(NATIVE_SOURCES) $(SKETCH_HEADERS) $(wildcard $(NATIVE_DIR)/*.h)
	@mkdir -p $(dir $@)
	$(HOST_CXX) $(NATIVE_FLAGS) $(NATIVE_SOURCES) -o $@.tmp && mv $@.tmp $@

clean:
	rm -rf $(BUILD_DIR)

-include $(wildcard $(BUILD_DIR)/sketch/*.d)
