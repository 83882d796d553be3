# heliguard::safety: closed-loop vehicle, intruder tracks, safety and hybrid controllers.
# Composes the layers below.
heliguard_library(safety
  SOURCES
    src/closed_loop.cc
    src/encounter_runner.cc
    src/hybrid_controller.cc
    src/intruder_track.cc
    src/safety_controller.cc
    src/scenario.cc
    src/scenario_file.cc
    src/wcert.cc
    src/wcert_table.cc
  DEPENDS
    heliguard::automaton
    heliguard::dynamics
    heliguard::reach
  PRIVATE_DEPENDS
    heliguard::common)

# toml++ (Debian libtomlplusplus-dev) for scenario files, private to scenario_file.cc.
find_package(tomlplusplus REQUIRED)
target_link_libraries(heliguard_safety PRIVATE tomlplusplus::tomlplusplus)

# nlohmann-json (header-only, Debian nlohmann-json3-dev) for table metadata; threads for tables.
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
target_link_libraries(heliguard_safety PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_link_libraries(heliguard_safety PUBLIC Threads::Threads)
