# heliguard::campaign: Monte Carlo encounter campaigns (encounter generation from the paper's
# assumption or the MIT LL rotorcraft encounter model, one row per encounter, statistics).
# Depends on heliguard::safety; MPI stays in the campaign program.
heliguard_library(campaign
  SOURCES
    src/campaign.cc
    src/encounter_model.cc
    src/statistics.cc
  DEPENDS
    heliguard::safety)
