# heliguard::reach: avoid sets (closed form, CGAL polygons, Ipopt validation). CGAL and Ipopt are
# private: no public header includes them, and each is confined to one translation unit.
find_package(CGAL REQUIRED)

heliguard_library(reach
  SOURCES
    src/avoid_set.cc
    src/flat_polygon.cc
    src/guarded_set.cc
  DEPENDS
    Eigen3::Eigen)

# CGAL is header-only apart from GMP and MPFR. In the build tree link its imported target; an
# installed static heliguard_reach needs only the two shared libraries, found by name.
target_link_libraries(heliguard_reach PRIVATE
  $<BUILD_INTERFACE:CGAL::CGAL>
  $<INSTALL_INTERFACE:gmp>
  $<INSTALL_INTERFACE:mpfr>)
