# heliguard::traffic: ADS-B In from wire formats and recorded traffic (GDL90, MAVLink 2
# ADSB_VEHICLE, OpenSky state vectors), WGS-84 to local NED, recorded tracks for replay.
# Depends on heliguard::dynamics (RecordedTrack) and Eigen; GeographicLib is private to
# src/geodesy.cc.
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp)
find_library(GEOGRAPHICLIB_LIBRARY NAMES Geographic GeographicLib)
if(NOT GEOGRAPHICLIB_INCLUDE_DIR OR NOT GEOGRAPHICLIB_LIBRARY)
  message(FATAL_ERROR "GeographicLib not found: install Debian's libgeographiclib-dev (make deps does)")
endif()

heliguard_library(traffic
  SOURCES
    src/common.cc
    src/gdl90.cc
    src/gdl90_format.cc
    src/mavlink_format.cc
    src/opensky_format.cc
    src/wire_formats.cc
    src/geodesy.cc
    src/mavlink.cc
    src/opensky.cc
    src/traffic_log.cc
  DEPENDS
    heliguard::dynamics
    Eigen3::Eigen)
target_include_directories(heliguard_traffic SYSTEM PRIVATE ${GEOGRAPHICLIB_INCLUDE_DIR})
# The installed static library needs the shared GeographicLib, found by name.
target_link_libraries(heliguard_traffic PRIVATE
  $<BUILD_INTERFACE:${GEOGRAPHICLIB_LIBRARY}>
  $<INSTALL_INTERFACE:GeographicLib>)
