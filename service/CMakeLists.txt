# heliguard::service: the detect-and-avoid service a companion computer runs beside the autopilot
# (heliguard_daa), configured by a TOML file; heliguard::live is its loop. toml++ is private to
# config.cc.
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
heliguard_library(service
  SOURCES
    src/config.cc
  DEPENDS
    heliguard::live
  PRIVATE_DEPENDS
    heliguard::common
    tomlplusplus::tomlplusplus)
heliguard_program(heliguard_daa src/heliguard_daa.cc LIBS heliguard::service CLI11::CLI11)
