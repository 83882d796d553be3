# heliguard::reach: avoid sets (closed form, CGAL polygons, Ipopt validation). CGAL and Ipopt are
# private: no public header includes them.
heliguard_library(reach
  SOURCES
    src/avoid_set.cc
  DEPENDS
    Eigen3::Eigen)
