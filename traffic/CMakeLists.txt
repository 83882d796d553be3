# heliguard::traffic: ADS-B In from wire formats and recorded traffic (GDL90, MAVLink 2
# ADSB_VEHICLE, OpenSky state vectors), WGS-84 to local NED, recorded tracks for replay.
# Depends on heliguard::dynamics (RecordedTrack) and Eigen; GeographicLib is private to
# src/geodesy.cc.
include(${PROJECT_SOURCE_DIR}/cmake/heliguardGeographicLib.cmake)

heliguard_library(traffic
  SOURCES
    src/common.cc
    src/daa.cc
    src/gdl90.cc
    src/gdl90_format.cc
    src/mavlink_format.cc
    src/opensky_format.cc
    src/wire_formats.cc
    src/geodesy.cc
    src/mavlink.cc
    src/mavlink_autopilot.cc
    src/opensky.cc
    src/traffic_log.cc
  DEPENDS
    heliguard::dynamics
    Eigen3::Eigen)
target_link_libraries(heliguard_traffic PRIVATE heliguard_deps::GeographicLib)
