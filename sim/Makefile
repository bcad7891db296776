# Builds the simavr harness that runs the firmware ELF behind a pty (see docs/SIM.md).
# Needs: gcc, make, libsimavr-dev (Debian), i.e. `apt-get install gcc make libsimavr-dev`.
#   make -C sim              -> sim/build/mmsim
#   make -C sim testsketch   -> sim/build/testsketch.elf (needs gcc-avr avr-libc)
#   make -C sim arduino-tick -> sim/build/arduino_tick.elf (also needs arduino-core-avr)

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

# a sketch on Debian's Arduino core, built with the flags of its platform.txt (Nano, ATmega328P)
ARDUINO_AVR ?= /usr/share/arduino/hardware/arduino/avr
CORE := $(ARDUINO_AVR)/cores/arduino
CORE_SOURCES := main.cpp wiring.c wiring_digital.c wiring_analog.c WInterrupts.c hooks.c \
                HardwareSerial.cpp HardwareSerial0.cpp Print.cpp Stream.cpp WString.cpp abi.cpp new.cpp
CORE_OBJECTS := $(addprefix $(BUILD)/arduino_core/,$(addsuffix .o,$(CORE_SOURCES)))
ARDUINO_DEFINES := -mmcu=atmega328p -DF_CPU=16000000L -DARDUINO=10807 -DARDUINO_AVR_NANO \
                   -DARDUINO_ARCH_AVR -DDECIMAL_DIG=__DECIMAL_DIG__ \
                   -I$(CORE) -I$(ARDUINO_AVR)/variants/eightanaloginputs
ARDUINO_CFLAGS := -Os -g -std=gnu11 -ffunction-sections -fdata-sections -flto -fno-fat-lto-objects
ARDUINO_CXXFLAGS := -Os -g -std=gnu++11 -fpermissive -fno-exceptions -ffunction-sections \
                    -fdata-sections -fno-threadsafe-statics -flto

arduino-tick: $(BUILD)/arduino_tick.elf

$(BUILD)/arduino_core/%.c.o: $(CORE)/%.c
	@mkdir -p $(@D)
	$(AVR_CC) $(ARDUINO_CFLAGS) $(ARDUINO_DEFINES) -c -o $@ $<

$(BUILD)/arduino_core/%.cpp.o: $(CORE)/%.cpp
	@mkdir -p $(@D)
	avr-g++ $(ARDUINO_CXXFLAGS) $(ARDUINO_DEFINES) -c -o $@ $<

$(BUILD)/arduino_tick.cpp.o: testsketch/arduino_tick.cpp Makefile
	@mkdir -p $(@D)
	avr-g++ $(ARDUINO_CXXFLAGS) $(ARDUINO_DEFINES) -c -o $@ $<

$(BUILD)/arduino_tick.elf: $(BUILD)/arduino_tick.cpp.o $(CORE_OBJECTS)
	$(AVR_CC) -Os -g -flto -fuse-linker-plugin -Wl,--gc-sections -mmcu=atmega328p -o $@.tmp $^ -lm
	mv $@.tmp $@

clean:
	rm -rf $(BUILD)

.PHONY: all testsketch arduino-tick clean
