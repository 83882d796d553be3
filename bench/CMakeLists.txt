# Google Benchmark programs (speed is measured here, never asserted in tests).
find_package(benchmark REQUIRED)

heliguard_program(closed_loop_bench closed_loop_bench.cc
  LIBS heliguard::sim benchmark::benchmark)
heliguard_program(automaton_bench automaton_bench.cc
  LIBS heliguard::automaton benchmark::benchmark)
heliguard_program(reach_bench reach_bench.cc
  LIBS heliguard::reach benchmark::benchmark)
heliguard_program(hj_bench hj_bench.cc
  LIBS heliguard::reach benchmark::benchmark)
heliguard_program(safety_bench safety_bench.cc
  LIBS heliguard::sim benchmark::benchmark)
heliguard_program(wcert_bench wcert_bench.cc
  LIBS heliguard::wcert benchmark::benchmark)
heliguard_program(traffic_bench traffic_bench.cc
  LIBS heliguard::traffic benchmark::benchmark)
heliguard_program(live_bench live_bench.cc
  LIBS heliguard::live benchmark::benchmark)
heliguard_program(campaign_bench campaign_bench.cc
  LIBS heliguard::campaign benchmark::benchmark)
target_compile_definitions(campaign_bench PRIVATE
  HELIGUARD_MODEL_FILE="${PROJECT_SOURCE_DIR}/campaign/data/encounter-model/uncor_1200only_rotorcraft_v1p2.txt"
  HELIGUARD_WCERT_TABLE="${PROJECT_SOURCE_DIR}/campaign/data/wcert/wcert_ri_drag.json"
  HELIGUARD_WIDENED_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/widened"
  HELIGUARD_OUT_OF_TRIM_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/out_of_trim"
  HELIGUARD_CAMPAIGN="$<TARGET_FILE:campaign>"
  HELIGUARD_MPIEXEC="${MPIEXEC_EXECUTABLE}")
