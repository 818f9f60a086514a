# Entry points that work on a fresh Debian 12 machine: each installs the
# Debian packages it needs, configures and builds as needed.
#   make demo       the main job end to end on a generated example
#   make test       the whole test suite (what .ci/run runs)
#   make test-asan  the tests under AddressSanitizer + UBSan
#   make test-full  the tests including those tagged [slow]
#   make bench      the benchmark programs (writes benchmarks/results/)

JOBS ?= $(shell nproc)
BUILD ?= build
CMAKE_FLAGS ?=

.PHONY: deps build demo test test-asan test-full bench clean

deps:
	bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	bash scripts/demo.sh $(BUILD)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

test-full: deps
	cmake -S . -B $(BUILD)-full -DCMAKE_BUILD_TYPE=Release -DREEB_TEST_SPEC= $(CMAKE_FLAGS)
	cmake --build $(BUILD)-full -j $(JOBS)
	ctest --test-dir $(BUILD)-full --output-on-failure -j $(JOBS)

test-asan: deps
	cmake -S . -B $(BUILD)-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DREEB_SANITIZE=ON -DREEB_BUILD_BENCHMARKS=OFF $(CMAKE_FLAGS)
	cmake --build $(BUILD)-asan -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(BUILD)-asan --output-on-failure -j $(JOBS)

bench: build
	bash scripts/bench.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(BUILD)-asan $(BUILD)-full
