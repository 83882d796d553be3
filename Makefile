# heliguard: `make demo` runs the main job, `make test` runs the whole suite.
# Both install missing Debian packages first (make deps) and build in $(BUILD).

BUILD    ?= build
SANITIZE ?= OFF
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
CTEST_FLAGS ?=
# `make sanitize`: the suite under AddressSanitizer + UndefinedBehaviorSanitizer in its own tree,
# without the benchmarks and without the longest tests (each 5 s or more in Release, 20 s to 10
# min under the sanitizers). They repeat, many times over, code the other tests run under the
# sanitizers too: the level-set solver on finer grids, the campaign's encounters, the WCERT
# search, Ipopt. The Release suite runs them all.
SANITIZE_BUILD ?= build-sanitize
SANITIZE_SKIP := TheInAssumptionCampaignHasNoViolations|ThePapersManeuverAndTableDoNotCoverCruise
SANITIZE_SKIP := $(SANITIZE_SKIP)|AtTheNmacDistance|TheShippedTablesAreWhatTheCodeComputes|FlyAgreesWithTheFullRun
SANITIZE_SKIP := $(SANITIZE_SKIP)|Air3dZeroLevelConvergesUnderRefinement|AMonotoneTubeNeverRises|TurningGrowsTheSet
SANITIZE_SKIP := $(SANITIZE_SKIP)|AStraightIntruderGivesEq7InItsFrame|MinimalManeuverDistanceMatchesTheBoundary
SANITIZE_SKIP := $(SANITIZE_SKIP)|^hj_validate_avoid_set
# `make fuzz`: the decoders' libFuzzer targets, built with clang under ASan + UBSan, each run
# for a fixed number of inputs from a fixed seed (examples/traffic/ is the seed corpus).
FUZZ_BUILD ?= build-fuzz
FUZZ_RUNS  ?= 500000

# Debian packages the build and the demo need; `make deps` installs the missing ones.
PACKAGES := cmake g++ make pkg-config libeigen3-dev libgtest-dev libbenchmark-dev libcgal-dev \
            coinor-libipopt-dev libtomlplusplus-dev nlohmann-json3-dev gnuplot-nox \
            libgeographiclib-dev libcli11-dev clang libclang-rt-14-dev libopenmpi-dev openmpi-bin

.PHONY: all deps configure build test sanitize demo bench fuzz mutants clean

all: build

deps:
	@missing=""; \
	for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing$$missing"; \
	  if [ "$$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi; \
	  $$sudo apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DHELIGUARD_SANITIZE=$(SANITIZE) $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) $(CTEST_FLAGS)

sanitize:
	$(MAKE) test BUILD=$(SANITIZE_BUILD) SANITIZE=ON CMAKE_FLAGS="-DHELIGUARD_BUILD_BENCHMARKS=OFF" \
	  CTEST_FLAGS="-E '$(SANITIZE_SKIP)'"

demo: build
	./$(BUILD)/examples/encounter --out out/encounter

bench: build
	./$(BUILD)/bench/closed_loop_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./$(BUILD)/bench/automaton_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./$(BUILD)/bench/reach_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
	./$(BUILD)/bench/hj_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./$(BUILD)/bench/safety_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
	./$(BUILD)/bench/wcert_bench
	./$(BUILD)/bench/traffic_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./$(BUILD)/bench/campaign_bench

fuzz: deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DHELIGUARD_FUZZ=ON
	cmake --build $(FUZZ_BUILD) -j $(JOBS)
	@for t in gdl90 mavlink opensky daa; do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$t || exit 1; \
	  echo "== fuzz_$$t: $(FUZZ_RUNS) inputs"; \
	  ./$(FUZZ_BUILD)/fuzz/fuzz_$$t -seed=1 -runs=$(FUZZ_RUNS) -max_len=1024 -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_BUILD)/ $(FUZZ_BUILD)/corpus/$$t examples/traffic || exit 1; \
	done

# `make mutants`: every unsafe one-line change in tests/mutants/mutants.txt, applied to a scratch
# copy of the tree in build-mutants/ and rebuilt incrementally, must fail a safety test.
mutants: deps
	bash tests/mutants/run_mutants.sh

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD) build-mutants out
