# demix: the two commands of the README, and a few more.
#   make         install missing Debian packages, build
#   make paper   ... and run the paper's study into out/paper/
#   make test    ... and run the whole test suite
#   make bench   ... and run the benchmarks (demix vs LAMMPS/LIGGGHTS)
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps build paper test bench format clean

all: build

deps:
	./scripts/install-deps

build: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

paper: build
	./$(BUILD)/demix paper --out out/paper --overwrite

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build
	./bench/run-bench $(BUILD)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD)
