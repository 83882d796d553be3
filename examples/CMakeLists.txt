# Example programs: one small main() each, public API only. Their command lines are parsed by
# CLI11 (Debian libcli11-dev, header-only) through support/cli.h.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)  # every JSON file the programs write
heliguard_program(waypoint_flight waypoint_flight.cc LIBS heliguard::sim)
heliguard_program(custom_mode custom_mode.cc LIBS heliguard::automaton)
heliguard_program(climb_mode climb_mode.cc LIBS heliguard::campaign CLI11::CLI11)
target_compile_definitions(climb_mode PRIVATE
  HELIGUARD_DEFAULT_WCERT_TABLE="${PROJECT_SOURCE_DIR}/campaign/data/wcert/wcert_ri_drag.json")
heliguard_program(avoid_set avoid_set.cc LIBS heliguard::reach heliguard::common CLI11::CLI11)
heliguard_program(hj_air3d hj_air3d.cc LIBS heliguard::reach heliguard::common CLI11::CLI11)
heliguard_program(hj_validate_avoid_set hj_validate_avoid_set.cc LIBS heliguard::reach heliguard::common CLI11::CLI11)
heliguard_program(hj_maneuvering_set hj_maneuvering_set.cc LIBS heliguard::reach heliguard::common CLI11::CLI11)
heliguard_program(validate_avoid_set validate_avoid_set.cc LIBS heliguard::reach heliguard::common CLI11::CLI11 nlohmann_json::nlohmann_json)
heliguard_program(encounter encounter.cc LIBS heliguard::sim heliguard::traffic nlohmann_json::nlohmann_json heliguard::common CLI11::CLI11)
target_compile_definitions(encounter PRIVATE
  HELIGUARD_DEFAULT_WCERT_TABLE="${PROJECT_SOURCE_DIR}/campaign/data/wcert/wcert_ri_drag.json"
  HELIGUARD_WIDENED_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/widened"
  HELIGUARD_OUT_OF_TRIM_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/out_of_trim")
heliguard_program(safety_response safety_response.cc LIBS heliguard::sim heliguard::common CLI11::CLI11 nlohmann_json::nlohmann_json)
heliguard_program(wcert_table wcert_table.cc LIBS heliguard::wcert heliguard::common CLI11::CLI11 nlohmann_json::nlohmann_json)
heliguard_program(wcert_out_of_trim wcert_out_of_trim.cc LIBS heliguard::wcert heliguard::common CLI11::CLI11
                  nlohmann_json::nlohmann_json)
heliguard_program(adsb_dump adsb_dump.cc LIBS heliguard::traffic CLI11::CLI11)
heliguard_program(traffic_synth traffic_synth.cc LIBS heliguard::traffic CLI11::CLI11)
heliguard_program(traffic_replay traffic_replay.cc LIBS heliguard::live heliguard::traffic CLI11::CLI11)
heliguard_program(wire_loop wire_loop.cc LIBS heliguard::sim heliguard::traffic heliguard::common CLI11::CLI11)
target_compile_definitions(wire_loop PRIVATE
  HELIGUARD_DEFAULT_WCERT_TABLE="${PROJECT_SOURCE_DIR}/campaign/data/wcert/wcert_ri_drag.json"
  HELIGUARD_WIDENED_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/widened"
  HELIGUARD_OUT_OF_TRIM_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/out_of_trim")

# The campaign runner: threads always, MPI ranks when OpenMPI is installed (make deps does).
# Ipopt's sequential MUMPS defines stand-in MPI functions (every rank would be rank 0): MPI is
# linked first, and --as-needed keeps Ipopt, which the campaign does not call, out of it.
find_package(Threads REQUIRED)
set(campaign_mpi "")
if(MPI_CXX_FOUND)
  set(campaign_mpi MPI::MPI_CXX)
endif()
heliguard_program(campaign campaign.cc LIBS ${campaign_mpi} heliguard::campaign heliguard::wcert Threads::Threads nlohmann_json::nlohmann_json heliguard::common CLI11::CLI11)
target_link_options(campaign PRIVATE -Wl,--as-needed)
target_compile_definitions(campaign PRIVATE
  HELIGUARD_DEFAULT_MODEL_FILE="${PROJECT_SOURCE_DIR}/campaign/data/encounter-model/uncor_1200only_rotorcraft_v1p2.txt"
  HELIGUARD_DEFAULT_WCERT_TABLE="${PROJECT_SOURCE_DIR}/campaign/data/wcert/wcert_ri_drag.json"
  HELIGUARD_WIDENED_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/widened"
  HELIGUARD_OUT_OF_TRIM_WCERT_DIR="${PROJECT_SOURCE_DIR}/campaign/data/wcert/out_of_trim"
  HELIGUARD_NMAC_WCERT_TABLE="${PROJECT_SOURCE_DIR}/campaign/data/wcert/nmac/wcert_ri_drag.json")
if(MPI_CXX_FOUND)
  target_compile_definitions(campaign PRIVATE HELIGUARD_HAVE_MPI)
endif()
