# heliguard: `make demo` runs the main job, `make test` runs the whole suite.
# Both install missing Debian packages first (make deps) and build in $(BUILD).

BUILD    ?= build
SANITIZE ?= OFF
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

# Debian packages the build and the demo need; `make deps` installs the missing ones.
PACKAGES := cmake g++ make pkg-config libeigen3-dev libgtest-dev libbenchmark-dev libcgal-dev \
            coinor-libipopt-dev libtomlplusplus-dev nlohmann-json3-dev gnuplot-nox \
            libgeographiclib-dev clang libclang-rt-14-dev

.PHONY: all deps configure build test demo bench clean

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
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

demo: build
	./$(BUILD)/examples/encounter --out out/encounter

bench: build
	./$(BUILD)/bench/closed_loop_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./$(BUILD)/bench/automaton_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./$(BUILD)/bench/reach_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
	./$(BUILD)/bench/safety_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
	./$(BUILD)/bench/wcert_bench

clean:
	rm -rf $(BUILD) out
