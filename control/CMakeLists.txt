# heliguard::control: the quadrotor's flight control laws (the DSC position controller, the
# sliding-mode attitude and altitude controllers, the 500 Hz cascade that holds their motor
# command). Depends on heliguard::dynamics (parameters, state, motor mixer) and Eigen.
heliguard_library(control
  SOURCES
    src/flight_controller.cc
    src/position_controller.cc
    src/sliding_mode.cc
  DEPENDS
    heliguard::dynamics
    Eigen3::Eigen
  PRIVATE_DEPENDS
    heliguard::common)
