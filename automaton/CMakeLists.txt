# heliguard::automaton: the generic hybrid engine (modes, transitions, witnesses, integrators,
# simulator). Depends on Eigen only.
heliguard_library(automaton
  SOURCES
    src/dormand_prince.cc
    src/hybrid_automaton.cc
    src/simulator.cc
  DEPENDS
    Eigen3::Eigen
  PRIVATE_DEPENDS
    heliguard::common)
