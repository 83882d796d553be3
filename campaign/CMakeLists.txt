# heliguard::campaign: Monte Carlo encounter campaigns (encounter generation from the paper's
# assumption or the MIT LL rotorcraft encounter model, one row per encounter, statistics).
# Its results files (the row format from one field list, resume, identity), the parallel loop
# with its progress bar, the report (summary.json, plots), and an encounter's export as traffic
# (.daa). Depends on heliguard::sim, heliguard::traffic and heliguard::common; MPI stays in the
# campaign program.
heliguard_library(campaign
  SOURCES
    src/campaign.cc
    src/daa_export.cc
    src/encounter_model.cc
    src/fly_all.cc
    src/report.cc
    src/results.cc
    src/statistics.cc
  DEPENDS
    heliguard::common
    heliguard::sim
    heliguard::traffic)

# nlohmann-json (header-only, Debian nlohmann-json3-dev) for summary.json, private to report.cc.
find_package(nlohmann_json REQUIRED)
target_link_libraries(heliguard_campaign PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
