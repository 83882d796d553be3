// Replays a traffic file over UDP as a receiver (GDL90) or an autopilot (MAVLink 2 ADSB_VEHICLE)
// would send it, at real time or faster: ADS-B In for a detect-and-avoid service without a radio.
//
//   traffic_replay FILE [--format F] [--as gdl90|mavlink] [--to A.B.C.D:PORT] [--speed X] [--broadcast]
//
// One datagram per report, sent at its time after the first report's (divided by --speed); GDL90
// gets a Heartbeat each whole second, as a Stratux or a ping sends it. Ctrl-C (SIGINT) or SIGTERM
// stops it between datagrams. Prints what it sent.
#include <heliguard/live/replay.h>
#include <heliguard/live/udp.h>
#include <heliguard/traffic/traffic_log.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>

#include "support/cli.h"
#include "support/traffic_format.h"

namespace {

namespace ex = heliguard::examples;
namespace hl = heliguard::live;
namespace ht = heliguard::traffic;

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch a lock-free atomic");

extern "C" void OnSignal(int /*signal*/) { stop_requested.store(true); }

int Run(const ex::CommandLine& cli, const std::string& path) {
  const std::string as = cli.String("as");
  if (as != "gdl90" && as != "mavlink") throw ex::UsageError("--as = '" + as + "' must be gdl90 or mavlink");
  const hl::ReplayWire wire = as == "gdl90" ? hl::ReplayWire::kGdl90 : hl::ReplayWire::kMavlink;
  const std::string to_text = cli.String("to").empty() ? (as == "gdl90" ? "127.0.0.1:4000" : "127.0.0.1:14550")
                                                        : cli.String("to");
  const hl::Endpoint to = hl::Endpoint::Parse(to_text);
  const double speed = cli.Number("speed", 0.0, 1e6, true);
  const ht::Format format = ex::ChooseFormat(cli.String("format"), path);
  const ht::TrafficLog log = ht::ReadTrafficFile(path, format);
  const hl::ReplayPlan plan = hl::PlanReplay(log.records, wire);
  const double span = plan.datagrams.empty() ? 0.0 : plan.datagrams.back().at;
  std::printf("%s (%s): %zu reports, %zu datagrams over %.1f s to %s as %s at x%g\n", path.c_str(),
              ht::FormatName(format), log.records.size(), plan.datagrams.size(), span, to.ToString().c_str(),
              as.c_str(), speed);
  if (plan.without_time > 0) std::printf("left out: %ld reports without a time\n", plan.without_time);
  if (plan.ownship > 0) std::printf("left out: %ld Ownship Reports (ADSB_VEHICLE is for traffic)\n", plan.ownship);
  std::fflush(stdout);

  hl::UdpSocket socket = hl::UdpSocket::Bind({0, 0}, cli.Switch("broadcast"));
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const hl::ReplayResult r = hl::Replay(plan, socket, to, speed, &stop_requested);
  std::printf("sent %ld datagrams, %ld refused%s\n", r.sent, r.failed, r.stopped ? " (stopped)" : "");
  return r.failed > 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("traffic_replay");
  cli.AddPositional("FILE", "a traffic file: GDL90 capture, MAVLink .tlog, OpenSky CSV or DAIDALUS .daa");
  cli.AddValue("format", "", "the file's format: gdl90, mavlink, opensky or daa; empty: from its name, else its first bytes");
  cli.AddValue("as", "gdl90", "what to send: gdl90 (a receiver's stream) or mavlink (ADSB_VEHICLE, as an autopilot forwards it)");
  cli.AddValue("to", "", "where to send, A.B.C.D:PORT; empty: 127.0.0.1:4000 for gdl90, 127.0.0.1:14550 for mavlink");
  cli.AddValue("speed", "1", "speed-up factor (> 0): 10 sends a minute of traffic in 6 s");
  cli.AddSwitch("broadcast", "allow a broadcast address in --to (SO_BROADCAST)");
  return ex::RunProgram("traffic_replay", cli, argc, argv, [](const ex::CommandLine& c) { return Run(c, c.Positional()); });
}
