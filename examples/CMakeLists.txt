# Example programs: one small main() each, public API only.
heliguard_program(waypoint_flight waypoint_flight.cc LIBS heliguard::safety)
heliguard_program(custom_mode custom_mode.cc LIBS heliguard::automaton)
heliguard_program(avoid_set avoid_set.cc LIBS heliguard::reach)
heliguard_program(validate_avoid_set validate_avoid_set.cc LIBS heliguard::reach)
heliguard_program(encounter encounter.cc LIBS heliguard::safety)
heliguard_program(safety_response safety_response.cc LIBS heliguard::safety)
heliguard_program(wcert_table wcert_table.cc LIBS heliguard::safety)
