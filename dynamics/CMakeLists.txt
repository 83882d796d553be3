# heliguard::dynamics: quadrotor plant, intruders, wind, sensors, ADS-B link, flight controllers.
# Depends on Eigen only.
heliguard_library(dynamics
  SOURCES
    src/adsb_link.cc
    src/flight_controller.cc
    src/intruder.cc
    src/motor_mixer.cc
    src/position_controller.cc
    src/quadrotor_params.cc
    src/quadrotor_plant.cc
    src/random.cc
    src/sensors.cc
    src/sliding_mode.cc
    src/wind.cc
  DEPENDS
    Eigen3::Eigen
  PRIVATE_DEPENDS
    heliguard::common)

# The wire formats, in a folder of their own: they need GeographicLib, the plant does not.
add_subdirectory(traffic)
