# Google Benchmark programs (speed is measured here, never asserted in tests).
find_package(benchmark REQUIRED)

heliguard_program(closed_loop_bench closed_loop_bench.cc
  LIBS heliguard::safety benchmark::benchmark)
heliguard_program(automaton_bench automaton_bench.cc
  LIBS heliguard::automaton benchmark::benchmark)
heliguard_program(reach_bench reach_bench.cc
  LIBS heliguard::reach benchmark::benchmark)
heliguard_program(safety_bench safety_bench.cc
  LIBS heliguard::safety benchmark::benchmark)
heliguard_program(wcert_bench wcert_bench.cc
  LIBS heliguard::safety benchmark::benchmark)
heliguard_program(traffic_bench traffic_bench.cc
  LIBS heliguard::traffic benchmark::benchmark)
