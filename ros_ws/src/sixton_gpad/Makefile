# Stand-alone build of the GPAD core, its C test and its bench (no Python, no ROS).
#   make                      native double and float test binaries in build/
#   make bench                the pure C timing loop (scripts/bench_solvers.py)
#   make CROSS=arm            the paper's Cortex-A8 build (needs gcc-arm-linux-gnueabihf), static
#   make build/libgpad.a      the core alone, one object per source file (test_gpad_c.py lists
#                             its undefined symbols: no malloc family)
# The Python extension is built by setup.py from the same sources (every src/*.c).
BUILD ?= build
STRICT = -std=c99 -Wall -Wextra -Werror -pedantic
CORE = $(wildcard src/*.c)
HEADERS = $(wildcard include/*.h src/*.h)
ifeq ($(CROSS),arm)
CC = arm-linux-gnueabihf-gcc
AR = arm-linux-gnueabihf-ar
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

$(BUILD)/gpad_bench_double$(SUFFIX): $(CORE) bench/gpad_bench.c $(HEADERS)
	mkdir -p $(BUILD)
	$(CC) $(STRICT) $(OPT) -Iinclude $(CORE) bench/gpad_bench.c -o $@ $(LDFLAGS) -lm

$(BUILD)/gpad_bench_float$(SUFFIX): $(CORE) bench/gpad_bench.c $(HEADERS)
	mkdir -p $(BUILD)
	$(CC) $(STRICT) $(OPT) -DGPAD_FLOAT -Iinclude $(CORE) bench/gpad_bench.c -o $@ $(LDFLAGS) -lm

$(BUILD)/gpad_test_double$(SUFFIX): $(CORE) test/gpad_test.c $(HEADERS)
	mkdir -p $(BUILD)
	$(CC) $(STRICT) $(OPT) -Iinclude $(CORE) test/gpad_test.c -o $@ $(LDFLAGS) $(WRAP) -lm

$(BUILD)/gpad_test_float$(SUFFIX): $(CORE) test/gpad_test.c $(HEADERS)
	mkdir -p $(BUILD)
	$(CC) $(STRICT) $(OPT) -DGPAD_FLOAT -Iinclude $(CORE) test/gpad_test.c -o $@ $(LDFLAGS) $(WRAP) -lm

# GPAD and DAQP's C core in one timing program (scripts/bench_solvers.py; bench/sixton_bench/c_peers.py
# fetches DAQP_DIR). GPAD with the flags above, DAQP with its Python binding's (its setup.py,
# without the PROFILING timers): each solver as fast as its authors build it. The float program
# builds DAQP with DAQP_SINGLE_PRECISION, so both work in the same precision.
DAQP_OPT = -O3 -fassociative-math -fno-signed-zeros -fno-trapping-math
PEER_DEPS = $(CORE) bench/gpad_bench.c $(HEADERS)

peers: $(BUILD)/peer_bench_double $(BUILD)/peer_bench_float

$(BUILD)/peer_bench_double: $(PEER_DEPS)
	test -d "$(DAQP_DIR)/csrc/src" || { echo "DAQP_DIR=$(DAQP_DIR) holds no DAQP source (bench/sixton_bench/c_peers.py)"; exit 2; }
	mkdir -p $(BUILD)/daqp_double
	cd $(BUILD)/daqp_double && $(CC) -std=c99 $(DAQP_OPT) -I$(abspath $(DAQP_DIR))/csrc/include -c $(abspath $(wildcard $(DAQP_DIR)/csrc/src/*.c))
	$(CC) $(STRICT) $(OPT) -DGPAD_BENCH_DAQP -Iinclude -isystem $(DAQP_DIR)/csrc/include $(CORE) bench/gpad_bench.c \
	    $(BUILD)/daqp_double/*.o -o $@ $(LDFLAGS) -lm

$(BUILD)/peer_bench_float: $(PEER_DEPS)
	test -d "$(DAQP_DIR)/csrc/src" || { echo "DAQP_DIR=$(DAQP_DIR) holds no DAQP source (bench/sixton_bench/c_peers.py)"; exit 2; }
	mkdir -p $(BUILD)/daqp_float
	cd $(BUILD)/daqp_float && $(CC) -std=c99 $(DAQP_OPT) -DDAQP_SINGLE_PRECISION -I$(abspath $(DAQP_DIR))/csrc/include -c $(abspath $(wildcard $(DAQP_DIR)/csrc/src/*.c))
	$(CC) $(STRICT) $(OPT) -DGPAD_FLOAT -DGPAD_BENCH_DAQP -DDAQP_SINGLE_PRECISION -Iinclude -isystem $(DAQP_DIR)/csrc/include \
	    $(CORE) bench/gpad_bench.c $(BUILD)/daqp_float/*.o -o $@ $(LDFLAGS) -lm

# the core alone as a static library, one object per source file
CORE_OBJECTS = $(patsubst src/%.c,$(BUILD)/core$(SUFFIX)/%.o,$(CORE))

$(BUILD)/core$(SUFFIX)/%.o: src/%.c $(HEADERS)
	mkdir -p $(dir $@)
	$(CC) $(STRICT) $(OPT) -Iinclude -c $< -o $@

$(BUILD)/libgpad$(SUFFIX).a: $(CORE_OBJECTS)
	$(AR) rcs $@ $^

clean:
	rm -rf $(BUILD)

.PHONY: all bench peers clean
