# demix: the two commands of the README, and a few more.
#   make         install missing Debian packages, build
#   make paper   ... and run the paper's study into out/paper/: continues an
#                interrupted study; on a complete one, says where the report is
#   make test    ... and run the whole test suite, then again under
#                AddressSanitizer + UBSan (clang, preset asan, in build-asan/)
#                with the fuzzers for a bounded time
#   make bench   ... and run the benchmarks (demix vs LAMMPS/LIGGGHTS)
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps build asan paper test bench format clean

all: build

deps:
	./scripts/install-deps

build: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

# The sanitizer build (CMakePresets.json): the whole suite, plus the libFuzzer
# targets run as tests for FUZZ_SECONDS each.
FUZZ_SECONDS ?= 60
asan: deps
	cmake --preset asan -DDEMIX_FUZZ_SECONDS=$(FUZZ_SECONDS)
	cmake --build --preset asan -j $(JOBS)

# Never --overwrite: typed again, it continues the study (or, complete, says
# where its report is); it refuses a folder holding something else.
paper: build
	./$(BUILD)/demix paper --out out/paper

# OMP_WAIT_POLICY=PASSIVE: tests run side by side (-j), each with OpenMP
# threads; spinning threads slow each other down several times over.
test: build asan
	OMP_WAIT_POLICY=PASSIVE ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	OMP_WAIT_POLICY=PASSIVE ctest --preset asan -j $(JOBS)

bench: build
	./bench/run-bench $(BUILD)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) build-asan
