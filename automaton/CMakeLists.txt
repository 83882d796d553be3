# heliguard::automaton: the generic hybrid engine (integrators so far). Depends on Eigen only.
heliguard_library(automaton
  SOURCES
    src/dormand_prince.cc
  DEPENDS
    Eigen3::Eigen)
