# Example programs: one small main() each, public API only.
heliguard_program(waypoint_flight waypoint_flight.cc LIBS heliguard::safety)
heliguard_program(custom_mode custom_mode.cc LIBS heliguard::automaton)
