# Two commands a user needs: `make demo` and `make test`. Both install what is missing first.
SHELL := /bin/bash
.ONESHELL:
.SHELLFLAGS := -eo pipefail -c

PYTHON ?= python3
JOBS ?= $(shell nproc)
BUILD ?= build/release
TEST_BUILD ?= build/test-clang
ASAN_BUILD ?= build/asan-clang
PREFIX ?= $(CURDIR)/build/install
# The Python side is tested as users get it: the wheel, pip-installed into this virtual environment.
VENV ?= build/venv
VENV_PYTHON := $(CURDIR)/$(VENV)/bin/python
WERROR := $(if $(CI),ON,OFF)

APT_PACKAGES := build-essential cmake ninja-build libeigen3-dev catch2 liburdfdom-dev libmujoco-dev \
                pybind11-dev liborocos-kdl-dev libkdl-parser-dev libbenchmark-dev libqhull-dev libgl-dev libopengl-dev libosmesa6-dev \
                g++-aarch64-linux-gnu qemu-user gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib \
                clang libclang-rt-14-dev
SUDO := $(if $(filter 0,$(shell id -u)),,sudo)

.PHONY: all deps build test-build wheel test test-examples test-cpp test-asan test-firmware test-aarch64 test-python test-consumer test-wheel test-fuzz demo format clean

all: build

deps:
	@missing=$$(for p in $(APT_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "ok installed" || echo $$p; done)
	if [ -n "$$missing" ]; then
	  echo "installing Debian packages: $$missing"
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing
	fi
	if $(PYTHON) -m pip install --dry-run --disable-pip-version-check -r tests/requirements.txt 2>/dev/null | grep -q "Would install"; then
	  $(PYTHON) -m pip install -q --disable-pip-version-check -r tests/requirements.txt
	fi

# A Release tree (tests, examples, benchmarks, harness) configured and built: $(call release_tree,DIR,CMAKE ARGS).
# The Python module is built once, by the wheel.
release_tree = cmake -S . -B $(1) -G Ninja -DCMAKE_BUILD_TYPE=Release -DVAMM_WERROR=$(WERROR) \
  -DCMAKE_INSTALL_PREFIX=$(PREFIX) -DVAMM_BUILD_PYTHON=OFF $(2) && cmake --build $(1) -j $(JOBS)
CLANG := -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++

build: deps
	$(call release_tree,$(BUILD),)

# make test's host Release tree, built with clang: the C++ examples, the benchmarks' smoke runs and the
# harness, and with `make test-cpp` the Catch2 suite too. GCC's template instantiation of the Eigen-heavy
# tests takes about three times clang's (test_redundancy.cpp: 146 s against 48 s at -O3).
# make test runs the Catch2 suite once, under the sanitizers (test-asan, clang -O1): building it here as
# well took a third of CI's time (810 of the tree's 950 CPU seconds). Neither build reassociates floating
# point, so the two suites compute the same numbers; optimized code is still tested every run, as GCC
# builds it: the Catch2 core suite cross-built for aarch64 at -O3 (test-aarch64), and the Python module
# (wheel) that pytest and the Python examples drive, with the C++ door trial; GCC also builds the
# consumer project and the firmware cycle. `make build`, and with it `make bench`, keeps the default
# compiler, so the README's benchmark table is GCC's.
TREE_TESTS := OFF
test-build: deps
	$(call release_tree,$(TEST_BUILD),$(CLANG) -DVAMM_BUILD_TESTS=$(TREE_TESTS))

# The C++ examples and the benchmarks' smoke runs.
test-examples: test-build
	ctest --test-dir $(TEST_BUILD) --output-on-failure -j $(JOBS)

# The Catch2 suite in the Release tree, with the examples: the quick check while developing. The same
# ctest run as test-examples, with the suite configured in (the variable holds for its prerequisites).
test-cpp: TREE_TESTS := ON
test-cpp: test-examples

test-python: wheel
	$(VENV_PYTHON) -m pytest -q tests/python

# The Catch2 suite under AddressSanitizer + UndefinedBehaviorSanitizer. The suppressions are leaks
# inside urdfdom 3.0 (on malformed descriptions) and libOSMesa (tests/fuzz/lsan.supp), not in vamm.
# -O1 -g1 (line tables, enough for the sanitizers' stack traces) instead of RelWithDebInfo's -O2 -g: full
# debug information of the Eigen-heavy tests is most of their compile time under the sanitizers (the tree
# builds in 15 min instead of 32 on 2 cores with GCC). Built with clang, which the fuzz targets need
# anyway: the same tree then builds in 8.6 min (GCC 14); the suite itself runs in 45 s either way. -O0
# would halve the build (3.9 min) but stretch the suite to 12.5 min (the 10^6-cycle soaks, the door trials).
test-asan: deps
	cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" $(CLANG) \
	  -DVAMM_SANITIZE=ON -DVAMM_WERROR=$(WERROR) \
	  -DVAMM_BUILD_PYTHON=OFF -DVAMM_BUILD_BENCHMARKS=OFF -DVAMM_BUILD_EXAMPLES=OFF
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS)

# An out-of-tree project built against the installed package, the way firmware includes the core.
test-consumer: test-build
	cmake --install $(TEST_BUILD) > /dev/null
	cmake -S tests/consumer -B build/consumer -G Ninja -DCMAKE_PREFIX_PATH=$(PREFIX) -DCMAKE_BUILD_TYPE=Release
	cmake --build build/consumer
	ctest --test-dir build/consumer --output-on-failure

# `pip install .` into a virtual environment (fresh in a fresh clone), imported from another directory.
# Without build isolation the wheel's CMake build directory is reused, so a second run is incremental.
wheel: deps
	[ -x $(VENV_PYTHON) ] || $(PYTHON) -m venv $(VENV)
	$(VENV_PYTHON) -m pip install -q --disable-pip-version-check -r tests/requirements.txt
	$(VENV_PYTHON) -m pip install -q --disable-pip-version-check --no-build-isolation .
	cd /tmp && $(VENV_PYTHON) -c "import vamm; print('wheel: vamm', vamm.__version__, 'from', vamm.__file__)"

test-wheel: wheel

# One make per stage, each timed, so that a CI log shows where its time goes (the dependency check that
# each stage repeats takes about a second).
TEST_STAGES := test-examples test-python test-consumer test-firmware test-asan test-aarch64 test-wheel test-fuzz
test:
	@start=$$(date +%s)
	for stage in $(TEST_STAGES); do
	  stage_start=$$(date +%s)
	  $(MAKE) --no-print-directory $$stage
	  echo "make test: $$stage passed in $$(( $$(date +%s) - stage_start )) s"
	done
	echo "make test: all passed in $$(( $$(date +%s) - start )) s"

# The door trials, the door video (GIF) and the snapshot strip at the phase boundaries in build/demo/video.
demo: wheel
	$(VENV_PYTHON) examples/demo.py --out build/demo

format:
	clang-format -i $$(git ls-files '*.hpp' '*.cpp' '*.h')

clean:
	rm -rf build

# One controller cycle cross-compiled for a Cortex-M7: fails on any heap, exception, RTTI or iostream
# reference, and reports the .text size and worst-case stack of the cycle.
test-firmware: deps
	cmake -S tests/firmware -B build/firmware -G Ninja -DCMAKE_TOOLCHAIN_FILE=$(CURDIR)/cmake/toolchains/cortex-m7.cmake
	cmake --build build/firmware
	ctest --test-dir build/firmware --output-on-failure -V -R firmware_report | grep -E "^[0-9]+: " | sed 's/^[0-9]*: //'
	ctest --test-dir build/firmware --output-on-failure

# The core suite cross-built for 64-bit ARM and run under qemu-user.
AARCH64_BUILD ?= build/aarch64
test-aarch64: deps
	cmake -S . -B $(AARCH64_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DVAMM_WERROR=$(WERROR) \
	  -DCMAKE_TOOLCHAIN_FILE=$(CURDIR)/cmake/toolchains/aarch64-linux-gnu.cmake \
	  -DVAMM_BUILD_PYTHON=OFF -DVAMM_BUILD_BENCHMARKS=OFF -DVAMM_BUILD_EXAMPLES=OFF -DVAMM_BUILD_SIM=OFF
	cmake --build $(AARCH64_BUILD) -j $(JOBS)
	ctest --test-dir $(AARCH64_BUILD) --output-on-failure -j $(JOBS)

# Benchmarks (portable release flags, then the same cases with -march=native beside them); results as
# JSON under benchmarks/results/, and the README performance table regenerated from them.
BENCH_RESULTS ?= benchmarks/results
BENCH_ARGS ?= --benchmark_repetitions=5 --benchmark_min_time=0.2 --benchmark_report_aggregates_only=true
.PHONY: bench
bench: build wheel
	cmake --build $(BUILD) --target vamm_benchmarks vamm_benchmarks_native vamm_sim_closed_loop -j $(JOBS)
	mkdir -p $(BENCH_RESULTS)
	$(BUILD)/benchmarks/vamm_benchmarks $(BENCH_ARGS) --benchmark_out=$(BENCH_RESULTS)/vamm_benchmarks.json --benchmark_out_format=json
	$(BUILD)/benchmarks/vamm_benchmarks_native $(BENCH_ARGS) --benchmark_out=$(BENCH_RESULTS)/vamm_benchmarks_native.json --benchmark_out_format=json
	$(BUILD)/benchmarks/vamm_sim_closed_loop --seconds=10 --out=$(BENCH_RESULTS)/door_trial.json
	$(VENV_PYTHON) benchmarks/bench_python.py --out $(BENCH_RESULTS)/python.json
	$(PYTHON) benchmarks/performance_table.py $(BENCH_RESULTS)

# libFuzzer targets (tests/fuzz) under ASan + UBSan: replay the committed seed corpus, then fuzz the targets
# side by side for FUZZ_SECONDS each (three on 2 cores: about 30 CPU seconds each at 45). New inputs go to a
# scratch directory; the corpus in the repository is only read.
FUZZ_BUILD ?= build/fuzz
FUZZ_SECONDS ?= 45
FUZZ_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
            LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp
test-fuzz: deps
	cmake -S tests/fuzz -B $(FUZZ_BUILD) -G Ninja -DCMAKE_CXX_COMPILER=clang++
	cmake --build $(FUZZ_BUILD) -j $(JOBS)
	$(FUZZ_ENV) ctest --test-dir $(FUZZ_BUILD) --output-on-failure
	names=(); pids=()
	for fuzzer in $(FUZZ_BUILD)/fuzz_*; do
	  [ -x "$$fuzzer" ] || continue
	  name=$$(basename $$fuzzer); name=$${name#fuzz_}
	  scratch=$(FUZZ_BUILD)/scratch/$$name; mkdir -p $$scratch $(FUZZ_BUILD)/artifacts
	  dict=$$([ -f tests/fuzz/$$name.dict ] && echo -dict=tests/fuzz/$$name.dict || true)
	  echo "fuzzing $$name for $(FUZZ_SECONDS) s"
	  $(FUZZ_ENV) $$fuzzer -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_BUILD)/artifacts/$$name- $$dict $$scratch tests/fuzz/corpus/$$name \
	    > $(FUZZ_BUILD)/fuzz_$$name.log 2>&1 &
	  names+=($$name); pids+=($$!)
	done
	failed=0
	for i in "$${!pids[@]}"; do
	  name=$${names[$$i]}; log=$(FUZZ_BUILD)/fuzz_$$name.log
	  if wait $${pids[$$i]}; then
	    echo "fuzz_$$name:"; grep -E "^Done|stat::number_of_executed_units|stat::peak_rss_mb" $$log
	  else
	    tail -n 60 $$log; echo "fuzz_$$name failed: the input is in $(FUZZ_BUILD)/artifacts"; failed=1
	  fi
	done
	exit $$failed
