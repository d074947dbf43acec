# Quick start: `make demo` (the main job on the built-in simulator data) and `make test`.
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DLOADCOMP_WERROR=ON
# Checked builds (cmake/Checks.cmake), each in its own directory, the whole test suite in each:
#   test-rt        Release with Eigen's malloc guard and asserts in every target;
#   test-sanitize  AddressSanitizer + UndefinedBehaviorSanitizer, findings fatal, at -O1;
#   test-checked   both in one build (what CI runs: one build instead of two).
RT_BUILD ?= build-rt
RT_CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DLOADCOMP_WERROR=ON -DLOADCOMP_RT_CHECKS=ON \
                  -DLOADCOMP_BUILD_BENCH=OFF
SANITIZE_BUILD ?= build-sanitize
SANITIZE_CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
                        -DLOADCOMP_WERROR=ON -DLOADCOMP_SANITIZE=ON -DLOADCOMP_BUILD_BENCH=OFF
CHECKED_BUILD ?= build-checked
CHECKED_CMAKE_FLAGS ?= $(SANITIZE_CMAKE_FLAGS) -DLOADCOMP_RT_CHECKS=ON
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1:strict_init_order=1 \
               UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 20

.PHONY: all deps configure build test test-rt test-sanitize test-checked demo bench fuzz clean

all: build

deps:
	@tools/install-deps

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

test-rt: deps
	cmake -S . -B $(RT_BUILD) $(RT_CMAKE_FLAGS)
	cmake --build $(RT_BUILD) -j$(JOBS)
	ctest --test-dir $(RT_BUILD) --output-on-failure -j$(JOBS)

test-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) $(SANITIZE_CMAKE_FLAGS)
	cmake --build $(SANITIZE_BUILD) -j$(JOBS)
	$(SANITIZE_ENV) ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j$(JOBS)

test-checked: deps
	cmake -S . -B $(CHECKED_BUILD) $(CHECKED_CMAKE_FLAGS)
	cmake --build $(CHECKED_BUILD) -j$(JOBS)
	$(SANITIZE_ENV) ctest --test-dir $(CHECKED_BUILD) --output-on-failure -j$(JOBS)

demo: build
	$(BUILD)/apps/loadcomp/loadcomp demo

bench: build
	$(BUILD)/bench/loadcomp_bench

# The libFuzzer targets (fuzz/) in a clang build of their own, each run for FUZZ_SECONDS.
fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DLOADCOMP_FUZZ=ON -DLOADCOMP_FUZZ_SECONDS=$(FUZZ_SECONDS) -DLOADCOMP_BUILD_TESTS=OFF \
	  -DLOADCOMP_BUILD_BENCH=OFF -DLOADCOMP_BUILD_APPS=OFF -DLOADCOMP_BUILD_DRIVERS=OFF
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target loadcomp_fuzzers
	ctest --test-dir $(FUZZ_BUILD) -L fuzz --output-on-failure

clean:
	rm -rf $(BUILD) $(RT_BUILD) $(SANITIZE_BUILD) $(CHECKED_BUILD) $(FUZZ_BUILD)
