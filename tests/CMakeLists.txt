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
heliguard_test(automaton_simulator_test LIBS heliguard::automaton)
heliguard_test(dynamics_params_test LIBS heliguard::dynamics)
heliguard_test(dynamics_mixer_test LIBS heliguard::dynamics)
heliguard_test(dynamics_plant_test LIBS heliguard::dynamics heliguard::automaton)
heliguard_test(dynamics_control_test LIBS heliguard::dynamics)
heliguard_test(safety_closed_loop_test LIBS heliguard::safety heliguard_test_support)
heliguard_test(dynamics_traffic_test LIBS heliguard::dynamics)
heliguard_test(traffic_gdl90_test LIBS heliguard::traffic)
heliguard_test(traffic_mavlink_test LIBS heliguard::traffic)
heliguard_test(traffic_opensky_test LIBS heliguard::traffic)
heliguard_test(traffic_log_test LIBS heliguard::traffic)

# The installed package works for a consumer project (find_package(heliguard)).
set(consumer_flags "")
if(HELIGUARD_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/install-consumer
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DEXTRA_FLAGS=${consumer_flags}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
heliguard_test(reach_avoid_set_test LIBS heliguard::reach)
heliguard_test(reach_guarded_set_test LIBS heliguard::reach heliguard_test_support)
heliguard_test(reach_ipopt_validation_test LIBS heliguard::reach)
heliguard_test(safety_hybrid_test LIBS heliguard::safety)
heliguard_test(safety_scenario_file_test LIBS heliguard::safety)
target_compile_definitions(safety_scenario_file_test PRIVATE
  HELIGUARD_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
heliguard_test(safety_wcert_test LIBS heliguard::safety)
heliguard_test(safety_wcert_table_test LIBS heliguard::safety)
