# Quick start: `make demo` (the main job on the built-in simulator data) and `make test`.
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DLOADCOMP_WERROR=ON

.PHONY: all deps configure build test demo bench clean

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

clean:
	rm -rf $(BUILD)
