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

heliguard_test(common_parallel_test LIBS heliguard::common)
heliguard_test(automaton_integrators_test LIBS heliguard::automaton heliguard_test_support)
heliguard_test(automaton_simulator_test LIBS heliguard::automaton)
heliguard_test(dynamics_params_test LIBS heliguard::dynamics)
heliguard_test(dynamics_mixer_test LIBS heliguard::dynamics)
heliguard_test(dynamics_plant_test LIBS heliguard::dynamics heliguard::automaton)
heliguard_test(control_test LIBS heliguard::control)
heliguard_test(sim_closed_loop_test LIBS heliguard::sim heliguard_test_support)
heliguard_test(dynamics_traffic_test LIBS heliguard::dynamics)
heliguard_test(traffic_gdl90_test LIBS heliguard::traffic)
heliguard_test(traffic_mavlink_test LIBS heliguard::traffic)
heliguard_test(traffic_mavlink_autopilot_test LIBS heliguard::traffic)
heliguard_test(live_udp_test LIBS heliguard::live)
heliguard_test(live_ownship_test LIBS heliguard::live)
heliguard_test(live_replay_test LIBS heliguard::live)
heliguard_test(live_autopilot_link_test LIBS heliguard::live)
heliguard_test(live_inputs_test LIBS heliguard::live heliguard_test_support)
heliguard_test(live_outputs_test LIBS heliguard::live)
heliguard_test(live_daa_test LIBS heliguard::live)
heliguard_test(live_service_test LIBS heliguard::live heliguard_test_support)
heliguard_test(service_config_test LIBS heliguard::service)
target_compile_definitions(service_config_test PRIVATE HELIGUARD_SERVICE_DIR="${PROJECT_SOURCE_DIR}/service")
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
heliguard_test(reach_hj_solver_test LIBS heliguard::reach heliguard_test_support)
heliguard_test(reach_hj_value_function_test LIBS heliguard::reach)
heliguard_test(reach_hj_slice_test LIBS heliguard::reach)
heliguard_test(reach_hj_encounter_tube_test LIBS heliguard::reach)
heliguard_test(reach_maneuvering_set_test LIBS heliguard::reach heliguard_test_support)
heliguard_test(sim_hybrid_test LIBS heliguard::sim)
heliguard_test(safety_controller_test LIBS heliguard::sim)
heliguard_test(safety_maneuver_prediction_test LIBS heliguard::safety heliguard_test_support)
heliguard_test(safety_mode_logic_test LIBS heliguard::safety)
heliguard_test(safety_maneuvering_test LIBS heliguard::safety heliguard_test_support)
heliguard_test(safety_track_test LIBS heliguard::safety)
heliguard_test(safety_avoid_set_model_test LIBS heliguard::sim)
heliguard_test(sim_clone_test LIBS heliguard::sim)
heliguard_test(sim_runner_test LIBS heliguard::sim heliguard::traffic)
target_compile_definitions(sim_runner_test PRIVATE
  HELIGUARD_WCERT_TABLE="${PROJECT_SOURCE_DIR}/campaign/data/wcert/wcert_ri_drag.json"
  HELIGUARD_WIDENED_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/widened"
  HELIGUARD_OUT_OF_TRIM_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/out_of_trim"
  HELIGUARD_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
heliguard_test(sim_wire_loop_test LIBS heliguard::sim heliguard::traffic)
target_compile_definitions(sim_wire_loop_test PRIVATE
  HELIGUARD_WCERT_TABLE="${PROJECT_SOURCE_DIR}/campaign/data/wcert/wcert_ri_drag.json"
  HELIGUARD_WIDENED_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/widened"
  HELIGUARD_OUT_OF_TRIM_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/out_of_trim"
  HELIGUARD_TRAFFIC_DIR="${PROJECT_SOURCE_DIR}/examples/traffic")
heliguard_test(sim_scenario_file_test LIBS heliguard::sim)
target_compile_definitions(sim_scenario_file_test PRIVATE
  HELIGUARD_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
heliguard_test(wcert_search_test LIBS heliguard::wcert)
heliguard_test(wcert_end_to_end_test LIBS heliguard::wcert)
heliguard_test(wcert_table_test LIBS heliguard::wcert)

# The traffic programs end to end, on the shipped example files and on bad input.
if(HELIGUARD_BUILD_EXAMPLES)
  set(traffic_dir ${PROJECT_SOURCE_DIR}/examples/traffic)
  function(heliguard_program_test name program code regex)
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND}
      -DPROGRAM=$<TARGET_FILE:${program}> "-DARGS=${ARGN}" -DEXPECT_CODE=${code} "-DEXPECT_OUTPUT=${regex}"
      -DWORK_DIR=${PROJECT_BINARY_DIR}/program-tests/${name}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_program.cmake)
  endfunction()
  # Every file holds 120 position reports (GDL90 adds 60 Heartbeats) and nothing to skip.
  set(no_skips "# skipped bad_crc 0\n# skipped truncated 0\n# skipped unknown_id 0\n# skipped bad_length 0\n# skipped unsupported 0\n# skipped out_of_range 0\n# skipped non_finite 0\n# skipped no_position 0\n# skipped bad_syntax 0")
  heliguard_program_test(adsb_dump_heli_turn.gdl90 adsb_dump 0 "# decoded 180 \\(position reports 120\\)\n${no_skips}"
    ${traffic_dir}/heli_turn.gdl90)
  foreach(file heli_turn.tlog heli_turn.csv)
    heliguard_program_test(adsb_dump_${file} adsb_dump 0 "# decoded 120 \\(position reports 120\\)\n${no_skips}"
      ${traffic_dir}/${file})
  endforeach()
  heliguard_program_test(adsb_dump_missing_file adsb_dump 1 "no/such/file.csv: cannot open" no/such/file.csv)
  # A name that does not tell the format: the first bytes do.
  configure_file(${traffic_dir}/heli_turn.tlog ${PROJECT_BINARY_DIR}/program-tests/heli_turn_tlog.bin COPYONLY)
  heliguard_program_test(adsb_dump_format_from_content adsb_dump 0 "# decoded 120 \\(position reports 120\\)\n${no_skips}"
    ${PROJECT_BINARY_DIR}/program-tests/heli_turn_tlog.bin)
  heliguard_program_test(adsb_dump_unknown_format adsb_dump 2 "give --format" ${traffic_dir}/../scenarios/fig6.toml)
  heliguard_program_test(adsb_dump_bad_format adsb_dump 2 "'asterix' is not known" ${traffic_dir}/heli_turn.csv
    --format asterix)
  # Replayed over loopback UDP (to the discard port: nothing needs to listen), fast.
  heliguard_program_test(traffic_replay_gdl90 traffic_replay 0
    "120 reports, 120 datagrams over 59.0 s to 127.0.0.1:9 as gdl90 at x1000\nsent 120 datagrams, 0 refused"
    ${traffic_dir}/heli_turn.gdl90 --speed 1000 --to 127.0.0.1:9)
  heliguard_program_test(traffic_replay_mavlink traffic_replay 0 "120 datagrams over 59.0 s .* as mavlink.*\nsent 120 datagrams"
    ${traffic_dir}/heli_turn.csv --as mavlink --speed 1000 --to 127.0.0.1:9)
  heliguard_program_test(traffic_replay_bad_endpoint traffic_replay 2 "endpoint '127.0.0.1:99999': port '99999'"
    ${traffic_dir}/heli_turn.csv --to 127.0.0.1:99999)
  heliguard_program_test(traffic_replay_bad_speed traffic_replay 2 "--speed" ${traffic_dir}/heli_turn.csv --speed 0)
  # The demo: Fig. 6's mission and wind with heliguard's configuration keeps the separation, the
  # cruise is capped and its cost printed, and the paper's configuration is flown beside it.
  heliguard_program_test(encounter_demo encounter 0
    "envelope protection: cruise 23\\.4 m/s \\(capped from 28\\.3\\).*minimum horizontal separation [0-9.]+ m at t = [0-9.]+ s: kept.*the paper's configuration on Fig\\. 6 .*minimum separation [0-9.]+ m, below r_min"
    --out demo)
  heliguard_program_test(encounter_paper encounter 0 "paper Fig\\. 6.*WCERT 0\\.10 s.*VIOLATED" --paper --out paper)
  heliguard_program_test(encounter_daa encounter 0 "\\(daa\\).*the ownship's first report.*LIFE3.*kept"
    --traffic ${traffic_dir}/heli_turn.daa --out daa)
  heliguard_program_test(campaign_export_daa campaign 0 "written to e3\\.daa" --replay 3 --encounters 4 --out replay
    --export-daa e3.daa)
  heliguard_program_test(campaign_export_needs_replay campaign 2 "--export-daa needs --replay" --export-daa e3.daa)
  heliguard_program_test(encounter_replay encounter 0 "safety mode from t = 1[345]\\.[0-9]+ s to .*: kept"
    --scenario ${PROJECT_SOURCE_DIR}/examples/scenarios/recorded_helicopter.toml --out replay)
  heliguard_program_test(encounter_replay_bad_reference encounter 2 "3 finite numbers"
    --traffic ${traffic_dir}/heli_turn.csv --reference 48.3,11.7 --out replay)
  heliguard_program_test(encounter_replay_reference_out_of_range encounter 2 "--reference.latitude_deg = 91"
    --traffic ${traffic_dir}/heli_turn.csv --reference 91,11.7,400 --out replay)
  heliguard_program_test(encounter_reference_without_traffic encounter 2 "--reference needs --traffic"
    --reference 48.3,11.7,400 --out replay)
  heliguard_program_test(traffic_synth_gdl90_rate traffic_synth 2 "cannot be written as GDL90"
    --out x.gdl90 --rate 2)
  heliguard_program_test(encounter_replay_not_csv encounter 2 "fig6.toml: the header has no 'time' column"
    --traffic ${PROJECT_SOURCE_DIR}/examples/scenarios/fig6.toml --format opensky --out replay)
  heliguard_program_test(encounter_replay_no_reports encounter 2 "fig6.toml: no report with a time and an altitude"
    --traffic ${PROJECT_SOURCE_DIR}/examples/scenarios/fig6.toml --format gdl90 --out replay)
  # The level-set example: Air3D to a short horizon, its figure and its saved value function.
  heliguard_program_test(hj_air3d hj_air3d 0 "air3d: eno2-rk2-global-cfl0\\.75, [0-9]+ steps.*wrote .*air3d\\.png"
    --horizon 0.5 --threads 2 --save air3d.hjv --out air3d)
  heliguard_program_test(hj_validate_avoid_set hj_validate_avoid_set 0
    "eno2-rk2-local-cfl0\\.75.*worst distance over the 16 pairs: [0-9.]+ cells.*wrote .*hj_vs_eq7\\.png"
    --cell 0.25 --threads 2 --out validate)
  heliguard_program_test(hj_maneuvering_set hj_maneuvering_set 0
    "50\\.0 +8\\.00 +0\\.1669 .*wrote .*maneuvering_set\\.png and .*wcmmd\\.png"
    --speeds 50 --turn-rates 0,8 --cell 0.25 --threads 2 --out maneuvering)
  heliguard_program_test(hj_maneuvering_set_bad_list hj_maneuvering_set 2 "--turn-rates = '4,x' must be numbers"
    --turn-rates 4,x --out maneuvering)
  heliguard_program_test(hj_air3d_bad_scheme hj_air3d 2 "--scheme = 'eno3' must be eno2" --scheme eno3 --out air3d)
  # Starts out of trim against the campaign's table, at its grid's corners.
  heliguard_program_test(wcert_out_of_trim wcert_out_of_trim 0
    "braking/turning at  4\\.0 m/s\\^2: largest excess [0-9.]+ s.*results in"
    --table ${PROJECT_SOURCE_DIR}/campaign/data/wcert/wcert_ri_drag.json --a-stride 100 --v-stride 100
    --airspeed-stride 100 --threads 2 --out out_of_trim)
  heliguard_program_test(wcert_out_of_trim_bad_list wcert_out_of_trim 2
    "--accelerations = '4,8' must be 3 finite numbers" --accelerations 4,8 --out out_of_trim)
  # The service: SIGTERM stops it with its log's last line written, exit status 0; a
  # configuration error names its key, status 2.
  find_program(HELIGUARD_TIMEOUT timeout REQUIRED)
  add_test(NAME heliguard_daa_sigterm COMMAND ${CMAKE_COMMAND}
    -DPROGRAM=${HELIGUARD_TIMEOUT}
    "-DARGS=--preserve-status;-s;TERM;1.5;$<TARGET_FILE:heliguard_daa>;${CMAKE_CURRENT_SOURCE_DIR}/data/daa_loopback.toml"
    -DEXPECT_CODE=0 "-DEXPECT_OUTPUT=\"event\":\"started\".*\"event\":\"status\".*\"event\":\"stopped\"}\n$"
    -DWORK_DIR=${PROJECT_BINARY_DIR}/program-tests/heliguard_daa
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_program.cmake)
  heliguard_program_test(heliguard_daa_bad_key heliguard_daa 2 "key 'safety.wcert' is not a known service configuration key"
    ${CMAKE_CURRENT_SOURCE_DIR}/data/daa_bad_key.toml)
  # The shipped example files are what traffic_synth writes.
  foreach(file heli_turn.gdl90 heli_turn.tlog heli_turn.csv)
    add_test(NAME traffic_synth_${file} COMMAND ${CMAKE_COMMAND}
      -DPROGRAM=$<TARGET_FILE:traffic_synth> "-DARGS=--out;${file}" -DEXPECT_CODE=0
      -DWORK_DIR=${PROJECT_BINARY_DIR}/program-tests/synth
      "-DCOMPARE=${PROJECT_BINARY_DIR}/program-tests/synth/${file};${traffic_dir}/${file}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_program.cmake)
  endforeach()
endif()

heliguard_test(campaign_statistics_test LIBS heliguard::campaign)
heliguard_test(campaign_model_test LIBS heliguard::campaign)
target_compile_definitions(campaign_model_test PRIVATE
  HELIGUARD_MODEL_FILE="${PROJECT_SOURCE_DIR}/campaign/data/encounter-model/uncor_1200only_rotorcraft_v1p2.txt")
heliguard_test(sim_user_mode_test LIBS heliguard::campaign)
heliguard_test(readme_snippets_test LIBS heliguard::automaton)
target_compile_definitions(readme_snippets_test PRIVATE HELIGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
heliguard_test(campaign_runner_test LIBS heliguard::campaign heliguard::wcert)
target_compile_definitions(campaign_runner_test PRIVATE
  HELIGUARD_MODEL_FILE="${PROJECT_SOURCE_DIR}/campaign/data/encounter-model/uncor_1200only_rotorcraft_v1p2.txt"
  HELIGUARD_WCERT_TABLE="${PROJECT_SOURCE_DIR}/campaign/data/wcert/wcert_ri_drag.json"
  HELIGUARD_WIDENED_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/widened"
  HELIGUARD_OUT_OF_TRIM_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/out_of_trim"
  HELIGUARD_NMAC_WCERT_TABLE="${PROJECT_SOURCE_DIR}/campaign/data/wcert/nmac/wcert_ri_drag.json")

# The campaign program end to end: resume after a kill, MPI ranks, replay.
if(HELIGUARD_BUILD_EXAMPLES)
  foreach(mode resume replay)
    add_test(NAME campaign_${mode} COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DCAMPAIGN=$<TARGET_FILE:campaign>
      -DWORK_DIR=${PROJECT_BINARY_DIR}/program-tests/campaign-${mode} -P ${CMAKE_CURRENT_SOURCE_DIR}/campaign_check.cmake)
    set_tests_properties(campaign_${mode} PROPERTIES TIMEOUT 600)
  endforeach()
  if(MPI_CXX_FOUND)
    add_test(NAME campaign_mpi COMMAND ${CMAKE_COMMAND} -DMODE=mpi -DCAMPAIGN=$<TARGET_FILE:campaign>
      -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DMPI_NP_FLAG=${MPIEXEC_NUMPROC_FLAG}
      -DWORK_DIR=${PROJECT_BINARY_DIR}/program-tests/campaign-mpi -P ${CMAKE_CURRENT_SOURCE_DIR}/campaign_check.cmake)
    # OpenMPI's own allocations are not ours to leak-check.
    set_tests_properties(campaign_mpi PROPERTIES TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
endif()
