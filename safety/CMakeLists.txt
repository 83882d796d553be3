# heliguard::safety: the on-board detect-and-avoid logic, what would run on the drone: intruder
# tracks from ADS-B reports, guarded sets, the decision to maneuver and the maneuver's command,
# its heading checked under drag, the mode logic (a maneuver's start, its clear rule and exit
# check), and the WCERT table it takes its reaction time from. Depends on heliguard::dynamics (reports,
# parameters), heliguard::control (the maneuver's attitude command) and heliguard::reach.
heliguard_library(safety
  SOURCES
    src/intruder_track.cc
    src/maneuver_prediction.cc
    src/mode_logic.cc
    src/safety_controller.cc
    src/wcert_table.cc
  DEPENDS
    heliguard::control
    heliguard::dynamics
    heliguard::reach
  PRIVATE_DEPENDS
    heliguard::common)

# nlohmann-json (header-only, Debian nlohmann-json3-dev) for the table's metadata.
find_package(nlohmann_json REQUIRED)
target_link_libraries(heliguard_safety PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
