# heliguard::common: what every layer and program may use and none owns: output directories
# written all or nothing (with gnuplot figures), the parameter checks' errors, one parallel loop
# and one progress bar. Depends on nothing of heliguard.
find_package(Threads REQUIRED)
heliguard_library(common
  SOURCES
    src/parallel.cc
  DEPENDS
    Threads::Threads)
