# heliguard::wcert: offline analysis, the worst-case earlier reaction time (the paper's
# Algorithm 1) of the 6-DOF quadrotor and the tables computed from it on a grid, in parallel.
# Depends on heliguard::sim (the closed loop it flies) and heliguard::safety (the table format).
heliguard_library(wcert
  SOURCES
    src/compute_table.cc
    src/wcert.cc
  DEPENDS
    heliguard::control
    heliguard::dynamics
    heliguard::safety
    heliguard::sim
  PRIVATE_DEPENDS
    heliguard::common
    heliguard::reach)

find_package(Threads REQUIRED)
target_link_libraries(heliguard_wcert PUBLIC Threads::Threads)
