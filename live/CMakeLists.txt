# heliguard::live: what the detect-and-avoid service needs to run beside an autopilot and not in
# a simulation: UDP sockets (non-blocking, no allocation per datagram; POSIX), the ownship and
# the autopilot's presence from its messages, recorded traffic replayed over UDP. Depends on
# heliguard::traffic (the wire formats, WGS-84 to NED).
heliguard_library(live
  SOURCES
    src/autopilot_link.cc
    src/daa.cc
    src/inputs.cc
    src/outputs.cc
    src/ownship.cc
    src/replay.cc
    src/service.cc
    src/udp.cc
  DEPENDS
    heliguard::common
    heliguard::control
    heliguard::dynamics
    heliguard::safety
    heliguard::traffic
    Eigen3::Eigen)
