# heliguard::safety: closed-loop vehicle, safety and hybrid controllers. Composes the layers below.
heliguard_library(safety
  SOURCES
    src/closed_loop.cc
  DEPENDS
    heliguard::automaton
    heliguard::dynamics
    heliguard::reach)
