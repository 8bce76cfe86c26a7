# Stand-alone build of the GPAD core and its C test (no Python, no ROS).
#   make                      native double and float test binaries in build/
#   make CROSS=arm            the paper's Cortex-A8 build (needs gcc-arm-linux-gnueabihf), static
# The Python extension is built by ../setup.py from the same sources.
BUILD ?= build
STRICT = -std=c99 -Wall -Wextra -Werror -pedantic
ifeq ($(CROSS),arm)
CC = arm-linux-gnueabihf-gcc
# the paper's flags (Beagleboard-xM, gcc 4.7.3), -lrt no longer needed
OPT = -O3 -march=armv7-a -mfloat-abi=hard -mfpu=neon -funsafe-math-optimizations -ftree-vectorize \
      -ffast-math -funroll-loops
LDFLAGS += -static
SUFFIX = _arm
else
OPT ?= -O3
SUFFIX =
endif
# every allocation call from the core is routed through a counting wrapper in the test
WRAP = -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free

all: $(BUILD)/gpad_test_double$(SUFFIX) $(BUILD)/gpad_test_float$(SUFFIX)

bench: $(BUILD)/gpad_bench_double$(SUFFIX) $(BUILD)/gpad_bench_float$(SUFFIX)

$(BUILD)/gpad_bench_double$(SUFFIX): src/gpad.c tests/gpad_bench.c include/gpad.h include/gpad_config.h
	mkdir -p $(BUILD)
	$(CC) $(STRICT) $(OPT) -Iinclude src/gpad.c tests/gpad_bench.c -o $@ $(LDFLAGS) -lm

$(BUILD)/gpad_bench_float$(SUFFIX): src/gpad.c tests/gpad_bench.c include/gpad.h include/gpad_config.h
	mkdir -p $(BUILD)
	$(CC) $(STRICT) $(OPT) -DGPAD_FLOAT -Iinclude src/gpad.c tests/gpad_bench.c -o $@ $(LDFLAGS) -lm

$(BUILD)/gpad_test_double$(SUFFIX): src/gpad.c tests/gpad_test.c include/gpad.h include/gpad_config.h
	mkdir -p $(BUILD)
	$(CC) $(STRICT) $(OPT) -Iinclude src/gpad.c tests/gpad_test.c -o $@ $(LDFLAGS) $(WRAP) -lm

$(BUILD)/gpad_test_float$(SUFFIX): src/gpad.c tests/gpad_test.c include/gpad.h include/gpad_config.h
	mkdir -p $(BUILD)
	$(CC) $(STRICT) $(OPT) -DGPAD_FLOAT -Iinclude src/gpad.c tests/gpad_test.c -o $@ $(LDFLAGS) $(WRAP) -lm

# GPAD and DAQP's C core in one timing program (scripts/bench_solvers.py; scripts/c_peers.py
# fetches DAQP_DIR). GPAD with the flags above, DAQP with its Python binding's (its setup.py,
# without the PROFILING timers): each solver as fast as its authors build it. The float program
# builds DAQP with DAQP_SINGLE_PRECISION, so both work in the same precision.
DAQP_OPT = -O3 -fassociative-math -fno-signed-zeros -fno-trapping-math
PEER_DEPS = src/gpad.c tests/gpad_bench.c include/gpad.h include/gpad_config.h

peers: $(BUILD)/peer_bench_double $(BUILD)/peer_bench_float

$(BUILD)/peer_bench_double: $(PEER_DEPS)
	test -d "$(DAQP_DIR)/csrc/src" || { echo "DAQP_DIR=$(DAQP_DIR) holds no DAQP source (scripts/c_peers.py)"; exit 2; }
	mkdir -p $(BUILD)/daqp_double
	cd $(BUILD)/daqp_double && $(CC) -std=c99 $(DAQP_OPT) -I$(abspath $(DAQP_DIR))/csrc/include -c $(abspath $(wildcard $(DAQP_DIR)/csrc/src/*.c))
	$(CC) $(STRICT) $(OPT) -DGPAD_BENCH_DAQP -Iinclude -isystem $(DAQP_DIR)/csrc/include src/gpad.c tests/gpad_bench.c \
	    $(BUILD)/daqp_double/*.o -o $@ $(LDFLAGS) -lm

$(BUILD)/peer_bench_float: $(PEER_DEPS)
	test -d "$(DAQP_DIR)/csrc/src" || { echo "DAQP_DIR=$(DAQP_DIR) holds no DAQP source (scripts/c_peers.py)"; exit 2; }
	mkdir -p $(BUILD)/daqp_float
	cd $(BUILD)/daqp_float && $(CC) -std=c99 $(DAQP_OPT) -DDAQP_SINGLE_PRECISION -I$(abspath $(DAQP_DIR))/csrc/include -c $(abspath $(wildcard $(DAQP_DIR)/csrc/src/*.c))
	$(CC) $(STRICT) $(OPT) -DGPAD_FLOAT -DGPAD_BENCH_DAQP -DDAQP_SINGLE_PRECISION -Iinclude -isystem $(DAQP_DIR)/csrc/include \
	    src/gpad.c tests/gpad_bench.c $(BUILD)/daqp_float/*.o -o $@ $(LDFLAGS) -lm

# object of the core alone, to inspect its undefined symbols (no malloc family allowed)
$(BUILD)/gpad$(SUFFIX).o: src/gpad.c include/gpad.h include/gpad_config.h
	mkdir -p $(BUILD)
	$(CC) $(STRICT) $(OPT) -Iinclude -c src/gpad.c -o $@

clean:
	rm -rf $(BUILD)

.PHONY: all bench peers clean
