# Fuzzing the firmware's decoder and protocol handling with libFuzzer + ASan + UBSan (clang),
# and the long runs of every reliability part. docs/RELIABILITY.md explains each one.
#   make -C fuzz build         build/fuzz_decoder and build/fuzz_firmware
#   make -C fuzz smoke         each firmware target for SMOKE_S seconds (CI runs this via pytest)
#   make -C fuzz long          each firmware target for LONG_S seconds, then the Python ones
#   make -C fuzz clean
# Corpora live in build/corpus/<target> (seeded from protocol/golden_vectors.json) and grow.

ARDUINO ?= ../arduino
CXX := clang++
SANITIZE := -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
CXXFLAGS := -std=gnu++11 -O1 -g -fno-omit-frame-pointer -I$(ARDUINO)/micromouse -I$(ARDUINO)/native \
	-DMICROMOUSE_NATIVE=1 -Wno-unused-function
SKETCH_SOURCES := $(wildcard $(ARDUINO)/micromouse/*.cpp)
SMOKE_S ?= 25
LONG_S ?= 600
JOBS ?= 1
PYTHON ?= python3
BUILD ?= build

.PHONY: build smoke long clean seeds
build: $(BUILD)/fuzz_decoder $(BUILD)/fuzz_firmware

$(BUILD)/fuzz_decoder: firmware/fuzz_decoder.cpp firmware/wire_check.h $(ARDUINO)/micromouse/frame_codec.cpp \
		$(ARDUINO)/micromouse/frame_codec.h $(ARDUINO)/micromouse/protocol_generated.h
	@mkdir -p $(BUILD)
	$(CXX) $(CXXFLAGS) $(SANITIZE) firmware/fuzz_decoder.cpp $(ARDUINO)/micromouse/frame_codec.cpp -o $@

$(BUILD)/fuzz_firmware: firmware/fuzz_firmware.cpp firmware/wire_check.h $(SKETCH_SOURCES) \
		$(wildcard $(ARDUINO)/micromouse/*.h) $(ARDUINO)/native/native_board.cpp $(ARDUINO)/native/native_board.h
	@mkdir -p $(BUILD)
	$(CXX) $(CXXFLAGS) $(SANITIZE) firmware/fuzz_firmware.cpp $(SKETCH_SOURCES) $(ARDUINO)/native/native_board.cpp -o $@

seeds:
	cd .. && $(PYTHON) -m fuzz.seeds fuzz/$(BUILD)/corpus

define run_target
	@mkdir -p $(BUILD)/corpus/$(1) $(BUILD)/artifacts
	./$(BUILD)/$(1) -max_total_time=$(2) -jobs=$(JOBS) -workers=$(JOBS) -print_final_stats=1 \
		-artifact_prefix=$(BUILD)/artifacts/$(1)- -max_len=4096 $(BUILD)/corpus/$(1)
endef

smoke: build seeds
	$(call run_target,fuzz_decoder,$(SMOKE_S))
	$(call run_target,fuzz_firmware,$(SMOKE_S))

long: build seeds
	$(call run_target,fuzz_decoder,$(LONG_S))
	$(call run_target,fuzz_firmware,$(LONG_S))
	cd .. && $(PYTHON) -m fuzz.atheris_decoder -max_total_time=$(LONG_S) -print_final_stats=1

clean:
	rm -rf $(BUILD)
