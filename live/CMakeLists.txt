# heliguard::live: what the detect-and-avoid service needs to run beside an autopilot and not in
# a simulation: UDP sockets (non-blocking, no allocation per datagram). POSIX only.
heliguard_library(live
  SOURCES
    src/udp.cc)
