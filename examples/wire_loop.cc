// The closed loop over the wire: the live detect-and-avoid service (heliguard::live) commands the
// simulated quadrotor (the 6-DOF plant and flight controller playing the autopilot) over MAVLink,
// against a scenario's traffic, and the same scenario is flown in-process by the hybrid
// controller (the encounter program's run) beside it, for comparison.
//
//   wire_loop [--scenario FILE.toml] [--udp [--time-scale X]] [--out DIR]
//   wire_loop [--scenario FILE.toml] --autopilot-for A.B.C.D:PORT [--listen A.B.C.D:PORT]
//
// The scenario starts from heliguard's configuration (hsim::HeliguardScenario(), the Fig. 6
// mission), its keys over it; recorded traffic ([traffic] file) replaces its intruders. Both
// runs fly it with the ADS-B latency added to the reaction time (the service cannot know a
// report's age; a scenario that propagates by age is switched, its latency within
// max_latency) and without GPS error (the wire's quantization is the fix's error: 1e-7 deg,
// 1 mm, 1 cm/s). In memory (the default) the autopilot and the service share one simulated
// clock and pass their datagrams in memory: deterministic. With --udp they talk over loopback
// UDP, the service on a thread of its own at --time-scale times real time (default 1; the
// Fig. 6 encounter then takes 90 s). With --autopilot-for it plays the autopilot alone, in real
// time, for a heliguard_daa running elsewhere and configured for the same scenario (SIGINT stops
// it). Prints each side's maneuvers and separations; with --out,
// writes comparison.csv and the service's log, service.jsonl, there.
#include <heliguard/safety/wcert_table.h>
#include <heliguard/sim/encounter_runner.h>
#include <heliguard/sim/scenario_file.h>
#include <heliguard/sim/wire_loop.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "support/cli.h"
#include "support/output.h"
#include "support/traffic_replay.h"

namespace {

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch a lock-free atomic");
extern "C" void OnSignal(int /*signal*/) { stop_requested.store(true); }

namespace ex = heliguard::examples;
namespace hl = heliguard::live;
namespace hs = heliguard::safety;
namespace hsim = heliguard::sim;
namespace ht = heliguard::traffic;

constexpr double kDeg = 180.0 / 3.141592653589793;

int Run(const ex::CommandLine& cli) {
  const hsim::Scenario base =
      hsim::HeliguardScenario(HELIGUARD_DEFAULT_WCERT_TABLE, hs::WcertTableFiles(HELIGUARD_WIDENED_WCERT_DIR),
                              hs::WcertTableFiles(HELIGUARD_OUT_OF_TRIM_WCERT_DIR));
  hsim::Scenario sc = cli.String("scenario").empty() ? base : hsim::LoadScenario(cli.String("scenario"), base);
  std::string traffic;
  if (!sc.traffic.file.empty()) traffic = ex::LoadTraffic(sc);
  hs::SafetyParams& safety = sc.hybrid.safety;
  if (safety.track.latency_mode != hs::LatencyMode::kAddToReactionTime) {
    if (sc.link.latency > safety.max_latency) {
      throw ex::UsageError("the scenario's ADS-B latency " + std::to_string(sc.link.latency) +
                           " s is above its max_latency " + std::to_string(safety.max_latency) +
                           " s: the service adds max_latency to the reaction time, so it must cover the link's");
    }
    safety.track.latency_mode = hs::LatencyMode::kAddToReactionTime;
  }
  sc.hybrid.gps_sigma = 0.0;
  safety.wind_bound = sc.wind_bound.value_or(sc.wind_ned.head<2>().norm());
  if (!sc.wcert_table.empty()) hsim::ApplyWcertTable(sc);
  sc.Validate();

  hsim::SimulatedAutopilotParams autopilot;
  if (sc.traffic.reference) {
    autopilot.reference = {sc.traffic.reference->x(), sc.traffic.reference->y(), sc.traffic.reference->z()};
  }
  const hl::ServiceParams service = hsim::ServiceParamsFor(sc, autopilot.reference);

  std::unique_ptr<hsim::HybridController> hc;
  const hsim::EncounterResult in_process = hsim::RunEncounter(sc, {.baseline = hsim::Baseline::kNone}, nullptr, &hc);
  const bool alone = !cli.String("autopilot-for").empty();
  const bool udp = cli.Switch("udp") || alone;
  const double scale = cli.Number("time-scale", 0.0, 100.0, true);
  // The service's log goes to DIR/service.jsonl (written in place: a log, not a result).
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(nullptr, &std::fclose);
  if (!cli.String("out").empty()) {
    std::filesystem::create_directories(cli.String("out"));
    const std::string path = (std::filesystem::path(cli.String("out")) / "service.jsonl").string();
    log.reset(std::fopen(path.c_str(), "w"));
    if (!log) throw std::runtime_error("cannot write " + path);
  }
  hsim::WireLoopResult wire;
  if (alone) {
    // The autopilot for a service elsewhere: it must be configured for this scenario (its
    // waypoint, its tables) and send to --listen.
    hl::UdpSocket socket = hl::UdpSocket::Bind(hl::Endpoint::Parse(cli.String("listen")));
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const ht::Geodetic w = ht::LocalNed(autopilot.reference).ToGeodetic(sc.waypoint_ned);
    std::printf("wire loop: the autopilot alone on %s for the service at %s; the service's waypoint must be "
                "%.7f, %.7f, %.2f m, its cruise_speed_mps %.3f, its wind_bound_mps %.3f\n",
                socket.local().ToString().c_str(), cli.String("autopilot-for").c_str(), w.latitude_deg,
                w.longitude_deg, w.height_m, service.daa.position.cruise_speed, service.daa.safety.wind_bound);
    std::fflush(stdout);
    wire = hsim::FlyAutopilotOverUdp(sc, autopilot, socket, hl::Endpoint::Parse(cli.String("autopilot-for")), scale,
                                     &stop_requested);
  } else {
    wire = udp ? hsim::FlyOverUdp(sc, service, autopilot, scale, log.get())
               : hsim::FlyInMemory(sc, service, autopilot, log.get());
  }

  std::printf("wire loop: %s, %.0f s, %s\n", sc.name.c_str(), sc.duration,
              alone ? "the autopilot over UDP, the service elsewhere"
              : udp ? "over loopback UDP"
                    : "in memory on one clock");
  std::printf("%s", traffic.c_str());
  if (udp) std::printf("  time scale x%g\n", scale);
  if (alone) {
    std::printf("  the autopilot: %ld reports forwarded, %ld setpoints taken\n", wire.reports_sent, wire.setpoints);
  } else {
    std::printf("  the service: %ld MAVLink datagrams, %ld reports, %ld fixes, %ld setpoints and %ld COLLISION sent\n",
                wire.inputs.mavlink_datagrams, wire.inputs.reports, wire.inputs.ownship_fixes, wire.outputs.setpoints,
                wire.outputs.collisions);
  }
  std::printf("  %-34s %12s %12s\n", "", "in-process", "over wire");
  const std::size_t n = std::max(in_process.activations.size(), wire.maneuvers.size());
  std::vector<const hl::DaaEvent*> starts;
  for (const hl::DaaEvent& e : wire.events) {
    if (e.kind == hl::DaaEvent::Kind::kConflict || e.kind == hl::DaaEvent::Kind::kRetarget) starts.push_back(&e);
  }
  const auto cell = [](bool have, double v) {
    char text[32];
    if (have) {
      std::snprintf(text, sizeof text, "%12.3f", v);
    } else {
      std::snprintf(text, sizeof text, "%12s", "-");
    }
    return std::string(text);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const bool a = i < in_process.activations.size(), b = i < wire.maneuvers.size(), d = i < starts.size();
    std::printf("  maneuver %zu: decided, s %*s %s %s\n", i + 1, 12, "",
                cell(a, a ? in_process.activations[i].on : 0.0).c_str(), cell(d, d ? starts[i]->time : 0.0).c_str());
    std::printf("  maneuver %zu: flown from, s %*s %s %s\n", i + 1, 11, "",
                cell(a, a ? in_process.activations[i].on : 0.0).c_str(),
                cell(b, b ? wire.maneuvers[i].start : 0.0).c_str());
    std::printf("  maneuver %zu: heading, deg %*s %s %s\n", i + 1, 11, "",
                cell(a, a ? hc->activations()[i].heading * kDeg : 0.0).c_str(),
                cell(d, d ? starts[i]->heading * kDeg : 0.0).c_str());
    std::printf("  maneuver %zu: ended, s %*s %s %s\n", i + 1, 15, "",
                cell(a && in_process.activations[i].off >= 0.0, a ? in_process.activations[i].off : 0.0).c_str(),
                cell(b && wire.maneuvers[i].end >= 0.0, b ? wire.maneuvers[i].end : 0.0).c_str());
  }
  std::printf("  %-34s %s %s\n", "minimum separation, m", cell(true, in_process.min_separation).c_str(),
              cell(true, wire.min_separation).c_str());
  std::printf("  %-34s %s %s\n", "  at, s", cell(true, in_process.min_separation_time).c_str(),
              cell(true, wire.min_separation_time).c_str());
  std::printf("  %-34s %s %s\n", "arrival, s", cell(in_process.flight_time >= 0.0, in_process.flight_time).c_str(),
              cell(wire.arrival_time >= 0.0, wire.arrival_time).c_str());
  if (udp && !alone) {
    // Nearest-rank quantiles of the monotonic clock's latencies, us.
    const auto line = [](const char* what, const std::vector<double>& l) {
      if (l.empty()) {
        std::printf("  %-44s none measured\n", what);
        return;
      }
      std::printf("  %-44s n %5zu  median %8.1f us  p99 %8.1f us  max %8.1f us\n", what, l.size(),
                  1e6 * hl::NearestRankQuantile(l, 0.5), 1e6 * hl::NearestRankQuantile(l, 0.99),
                  1e6 * hl::NearestRankQuantile(l, 1.0));
    };
    line("traffic datagram off the socket -> decided", wire.decision_latency);
    line("ADSB_VEHICLE sent -> decided", wire.send_to_decision);
    line("decided -> setpoint sent", wire.setpoint_latency);
  }
  if (!cli.String("out").empty()) {
    ex::OutputDir out(cli.String("out"));
    std::ofstream& csv = out.Open("comparison.csv");
    csv << "quantity,in_process,wire\n";
    for (std::size_t i = 0; i < n; ++i) {
      const bool a = i < in_process.activations.size(), b = i < wire.maneuvers.size(), d = i < starts.size();
      csv << "maneuver_" << i + 1 << "_decided_s," << (a ? std::to_string(in_process.activations[i].on) : "")
          << "," << (d ? std::to_string(starts[i]->time) : "") << "\n";
      csv << "maneuver_" << i + 1 << "_flown_from_s," << (a ? std::to_string(in_process.activations[i].on) : "")
          << "," << (b ? std::to_string(wire.maneuvers[i].start) : "") << "\n";
      csv << "maneuver_" << i + 1 << "_ended_s," << (a ? std::to_string(in_process.activations[i].off) : "") << ","
          << (b ? std::to_string(wire.maneuvers[i].end) : "") << "\n";
    }
    csv << "min_separation_m," << in_process.min_separation << "," << wire.min_separation << "\n";
    csv << "arrival_s," << in_process.flight_time << "," << wire.arrival_time << "\n";
    out.Commit();
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("wire_loop");
  cli.AddValue("scenario", "", "a scenario file (examples/scenarios/), its keys over heliguard's configuration");
  cli.AddSwitch("udp", "over loopback UDP with the service on its own thread, in real time (x --time-scale)");
  cli.AddValue("time-scale", "1", "with --udp: how many times faster than real time (> 0)");
  cli.AddValue("out", "", "a directory for comparison.csv and service.jsonl");
  cli.AddValue("autopilot-for", "", "play the autopilot alone, in real time (x --time-scale), for the service at "
               "A.B.C.D:PORT (heliguard_daa configured for the scenario: service/daa_wire_loop.toml is Fig. 6's)");
  cli.AddValue("listen", "127.0.0.1:14555", "with --autopilot-for: where the autopilot hears the service");
  return ex::RunProgram("wire_loop", cli, argc, argv, [](const ex::CommandLine& c) { return Run(c); });
}
