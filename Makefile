# yawlab: the two setup commands (`make demo`, `make test`) and a few conveniences.
# Everything here is a thin wrapper over an ordinary CMake project.

BUILD      ?= build
BUILD_SAN  ?= build-sanitize
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=

# Debian 12 packages yawlab needs to build, test and plot; the last two lines are the Python module's
# (docs/python.md): pandas and matplotlib are optional to it, installed for its tests and examples.
DEB_PACKAGES = cmake g++ make pkg-config libeigen3-dev libceres-dev libnlopt-cxx-dev libgtest-dev \
               libgmock-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev libfmt-dev gnuplot-nox \
               python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-pandas \
               python3-matplotlib
# MPI for montecarlo, tune and suite across ranks (docs/montecarlo.md; CMake YAWLAB_MPI).
DEB_PACKAGES += libopenmpi-dev openmpi-bin

BUILD_FUZZ   ?= build-fuzz
FUZZ_SECONDS ?= 60
# ... and for make fuzz: clang with libFuzzer and the sanitizer runtimes.
FUZZ_DEB_PACKAGES = clang libclang-rt-14-dev

# $(call install_missing,PACKAGES): apt-get install those of PACKAGES not installed (sudo if not root).
define install_missing
@missing=""; \
	for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "yawlab: installing Debian packages:$$missing"; \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi
endef

.PHONY: all deps fuzz-deps configure build python test test-sanitize demo bench fuzz format clean

all: build

deps:
	$(call install_missing,$(DEB_PACKAGES))

fuzz-deps: deps
	$(call install_missing,$(FUZZ_DEB_PACKAGES))

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The Python module alone, into $(BUILD)/python (PYTHONPATH=$(BUILD)/python python3 -c 'import yawlab').
python: configure
	cmake --build $(BUILD) -j $(JOBS) --target yawlab_python

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Line tables only (-g1) are enough for the sanitizers' stack traces, -O1 (AddressSanitizer's
# advice) and no benchmarks: on two cores the build takes 6.8 minutes and the tests 2.5 (at -O2
# 8.9 and 2.6). Without MPI: Open MPI's own allocations and
# uninstrumented buffers are not ours to judge (the threads-only path is the one every command
# takes with one rank; the MPI tests skip).
# Not run under the sanitizers (they run in `make test`): the longest Ceres fits, 6-20 times
# slower instrumented (117, 89, 61, 47 and 41 s of the 777 s the sanitized tests took for the
# five before Av21.*OnThirtySecondPieces, which Av21\..* also skips). They
# iterate the same cost functions, trace loading and report code that the other fit tests
# (Fit.*, FitQualityGate.*, FitCli.*, FitChecks.*) run instrumented, so the sanitizers lose no
# code path; what these five add is numerical convergence, which instrumentation does not change.
SANITIZE_SKIP = ^(Av21\..*|FitThrottle\..*|Determinism\.FitTwiceWritesTheSameBytes|SteeringActuator\.TheFitRecoversTheDelayAndTheLag|Fit\.AStopRequestKeepsTheBestIterateSoFar)$$

test-sanitize: deps
	cmake -S . -B $(BUILD_SAN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DYAWLAB_SANITIZE=ON \
	  -DYAWLAB_BUILD_BENCH=OFF -DYAWLAB_MPI=OFF "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
	  $(CMAKE_ARGS)
	cmake --build $(BUILD_SAN) -j $(JOBS)
	cd $(BUILD_SAN) && ctest --output-on-failure -j $(JOBS) -E '$(SANITIZE_SKIP)'

# The paper's J-turn on the slippery road: uncontrolled, MAC, the paper's MSMC, the MSMC tuned on
# the paper's scenarios and the default MSMC (tuned to the standards).
demo: build
	./$(BUILD)/cli/yawlab compare --scenarios data/scenarios/jturn_slippery.json \
	  --controllers none,data/controllers/mac_default.json,data/controllers/msmc_paper.json,data/controllers/msmc_paper_tuned.json,data/controllers/msmc_default.json \
	  --out results/demo

# The interpreter CMake chose for the Python module (the one with numpy).
PYTHON = $(shell sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' $(BUILD)/CMakeCache.txt 2>/dev/null)

bench: build
	./$(BUILD)/bench/yawlab_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
	@if [ -d $(BUILD)/python/yawlab ]; then \
	  PYTHONPATH=$(BUILD)/python $(PYTHON) bench/python_simulate_bench.py --bench $(BUILD)/bench/yawlab_bench; \
	else echo "yawlab: no Python module in $(BUILD): bench/python_simulate_bench.py not run"; fi

# libFuzzer targets for every input file kind (clang), each run for FUZZ_SECONDS.
fuzz: fuzz-deps
	CC=clang CXX=clang++ cmake -S . -B $(BUILD_FUZZ) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DYAWLAB_FUZZ=ON \
	  -DYAWLAB_BUILD_TESTS=OFF -DYAWLAB_BUILD_BENCH=OFF $(CMAKE_ARGS)
	cmake --build $(BUILD_FUZZ) -j $(JOBS) --target fuzz-targets
	FUZZ_SECONDS=$(FUZZ_SECONDS) cmake --build $(BUILD_FUZZ) --target fuzz-run

format:
	clang-format -i $$(git ls-files '*.h' '*.cc')

clean:
	rm -rf $(BUILD) $(BUILD_SAN) $(BUILD_FUZZ)
