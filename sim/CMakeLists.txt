# heliguard::sim: the system assembled and flown in simulation: the hybrid controller (the
# on-board logic of heliguard::safety and the flight control of heliguard::control on the
# automaton engine, with the 6-DOF plant), the closed loop without it, encounter scenarios and
# their TOML files, and the encounter runner every program flies them with.
heliguard_library(sim
  SOURCES
    src/closed_loop.cc
    src/encounter_runner.cc
    src/hybrid_controller.cc
    src/scenario.cc
    src/scenario_file.cc
  DEPENDS
    heliguard::automaton
    heliguard::control
    heliguard::dynamics
    heliguard::reach
    heliguard::safety
  PRIVATE_DEPENDS
    heliguard::common)

# toml++ (Debian libtomlplusplus-dev) for scenario files, private to scenario_file.cc.
find_package(tomlplusplus REQUIRED)
target_link_libraries(heliguard_sim PRIVATE tomlplusplus::tomlplusplus)
