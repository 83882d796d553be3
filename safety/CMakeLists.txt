# heliguard::safety: closed-loop vehicle, intruder tracks, safety and hybrid controllers.
# Composes the layers below.
heliguard_library(safety
  SOURCES
    src/closed_loop.cc
    src/hybrid_controller.cc
    src/intruder_track.cc
    src/safety_controller.cc
    src/scenario.cc
  DEPENDS
    heliguard::automaton
    heliguard::dynamics
    heliguard::reach)
