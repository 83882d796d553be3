# heliguard::safety: closed-loop vehicle, intruder tracks, safety and hybrid controllers.
# Composes the layers below.
heliguard_library(safety
  SOURCES
    src/closed_loop.cc
    src/hybrid_controller.cc
    src/intruder_track.cc
    src/safety_controller.cc
    src/scenario.cc
    src/scenario_file.cc
    src/wcert.cc
  DEPENDS
    heliguard::automaton
    heliguard::dynamics
    heliguard::reach)

# toml++ (Debian libtomlplusplus-dev) for scenario files, private to scenario_file.cc.
find_package(tomlplusplus REQUIRED)
target_link_libraries(heliguard_safety PRIVATE
  $<BUILD_INTERFACE:tomlplusplus::tomlplusplus>
  $<INSTALL_INTERFACE:tomlplusplus>)
