# heliguard::reach: avoid sets (closed form, CGAL polygons, Ipopt validation). Empty so far.
heliguard_library(reach DEPENDS Eigen3::Eigen)
