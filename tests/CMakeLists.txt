# GoogleTest suite: one test file per unit, each its own executable registered with ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

function(heliguard_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  heliguard_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_library(heliguard_test_support STATIC support/allocation_counter.cc)
heliguard_warnings(heliguard_test_support)

heliguard_test(automaton_integrators_test LIBS heliguard::automaton heliguard_test_support)
heliguard_test(dynamics_params_test LIBS heliguard::dynamics)
heliguard_test(dynamics_mixer_test LIBS heliguard::dynamics)
heliguard_test(dynamics_plant_test LIBS heliguard::dynamics heliguard::automaton)
heliguard_test(safety_closed_loop_test LIBS heliguard::safety heliguard_test_support)
heliguard_test(dynamics_traffic_test LIBS heliguard::dynamics)
