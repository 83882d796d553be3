# heliguard::sim: the system assembled and flown in simulation: the hybrid controller (the
# on-board logic of heliguard::safety and the flight control of heliguard::control on the
# automaton engine, with the 6-DOF plant), the closed loop without it, encounter scenarios and
# their TOML files, the encounter runner every program flies them with, and the simulated
# quadrotor as an autopilot on a MAVLink link for the live service (heliguard::live).
find_package(Threads REQUIRED)
heliguard_library(sim
  SOURCES
    src/closed_loop.cc
    src/encounter_runner.cc
    src/hybrid_controller.cc
    src/scenario.cc
    src/scenario_file.cc
    src/simulated_autopilot.cc
    src/wire_loop.cc
  DEPENDS
    heliguard::automaton
    heliguard::control
    heliguard::dynamics
    heliguard::live
    heliguard::reach
    heliguard::safety
    Threads::Threads
  PRIVATE_DEPENDS
    heliguard::common)

# toml++ (Debian libtomlplusplus-dev) for scenario files, private to scenario_file.cc.
find_package(tomlplusplus REQUIRED)
target_link_libraries(heliguard_sim PRIVATE tomlplusplus::tomlplusplus)
