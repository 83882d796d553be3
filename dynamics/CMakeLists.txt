# heliguard::dynamics: the quadrotor plant and its motor mixer, intruders, wind, sensors, the
# ADS-B link. Depends on Eigen only.
heliguard_library(dynamics
  SOURCES
    src/adsb_link.cc
    src/intruder.cc
    src/motor_mixer.cc
    src/quadrotor_params.cc
    src/quadrotor_plant.cc
    src/random.cc
    src/sensors.cc
    src/wind.cc
  DEPENDS
    Eigen3::Eigen
  PRIVATE_DEPENDS
    heliguard::common)
