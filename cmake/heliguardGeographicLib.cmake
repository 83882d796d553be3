# GeographicLib as the imported target heliguard_deps::GeographicLib (Debian's
# libgeographiclib-dev ships no CMake package of its own). Included by the build and by the
# installed package's configuration, so that both link it the same way.
if(NOT TARGET heliguard_deps::GeographicLib)
  find_path(HELIGUARD_GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp)
  find_library(HELIGUARD_GEOGRAPHICLIB_LIBRARY NAMES Geographic GeographicLib)
  if(NOT HELIGUARD_GEOGRAPHICLIB_INCLUDE_DIR OR NOT HELIGUARD_GEOGRAPHICLIB_LIBRARY)
    message(FATAL_ERROR "GeographicLib not found: install Debian's libgeographiclib-dev (make deps does)")
  endif()
  add_library(heliguard_deps::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(heliguard_deps::GeographicLib PROPERTIES
    IMPORTED_LOCATION "${HELIGUARD_GEOGRAPHICLIB_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${HELIGUARD_GEOGRAPHICLIB_INCLUDE_DIR}")
endif()
