# heliguard::reach: avoid sets (closed form, guarded-set polygons, Ipopt validation) and a
# Hamilton-Jacobi level-set solver (hj/). CGAL and Ipopt are private: no public header includes
# them; each is in one translation unit (hj_slice.cc, ipopt_validation.cc).
find_package(CGAL REQUIRED)

heliguard_library(reach
  SOURCES
    src/avoid_set.cc
    src/flat_polygon.cc
    src/guarded_set.cc
    src/hj_encounter_tube.cc
    src/hj_games.cc
    src/hj_grid.cc
    src/hj_slice.cc
    src/hj_solver.cc
    src/hj_value_function.cc
    src/maneuvering_set.cc
  DEPENDS
    Eigen3::Eigen
  PRIVATE_DEPENDS
    heliguard::common)

# CGAL's imported target (GMP and MPFR through it); the installed package finds CGAL again.
target_link_libraries(heliguard_reach PRIVATE CGAL::CGAL)

# Ipopt through pkg-config (Debian's coinor-libipopt-dev), likewise private.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
target_sources(heliguard_reach PRIVATE src/ipopt_validation.cc)
target_link_libraries(heliguard_reach PRIVATE PkgConfig::IPOPT)

# The level-set sweeps are compiled for two instruction sets (target_clones in hj_solver.cc);
# without FMA contraction both clones round alike, so a value function is the same bits on
# every x86-64 machine.
set_property(SOURCE src/hj_solver.cc src/hj_games.cc APPEND PROPERTY COMPILE_OPTIONS "-ffp-contract=off")
