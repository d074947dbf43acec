# Quick start: `make demo` (the main job on the built-in simulator data) and `make test`.
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DLOADCOMP_WERROR=ON

FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 20

.PHONY: all deps configure build test demo bench fuzz clean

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
	rm -rf $(BUILD) $(FUZZ_BUILD)
