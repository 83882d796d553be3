// The live service's cost per traffic datagram: decoding an ADSB_VEHICLE, the track update, the
// decision and the messages to the autopilot (ServiceCore::OnDatagram), with 1 to 16 aircraft
// in the air; and a tick without traffic. The latency over the wire (loopback UDP, two threads)
// is examples/wire_loop --udp's to measure.
#include <heliguard/live/service.h>
#include <heliguard/traffic/geodesy.h>
#include <heliguard/traffic/mavlink.h>
#include <heliguard/traffic/mavlink_autopilot.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

namespace {

namespace hl = heliguard::live;
namespace mav = heliguard::traffic::mavlink;
namespace ht = heliguard::traffic;

struct Discard final : hl::DatagramSink {
  bool Send(std::span<const std::uint8_t>) override { return true; }
};

const ht::Geodetic kOrigin{48.3537, 11.7861, 450.0};

std::vector<std::uint8_t> Frame(const mav::FrameBytes& f, std::size_t n) { return {f.begin(), f.begin() + n}; }

// A service with the autopilot heard and the ownship hovering 100 m up at the origin, and the
// ADSB_VEHICLE datagrams of `aircraft` helicopters at 2 Hz for `seconds`, in time order: each
// crossing at 50 m/s, 300 to 1,800 m abeam, at the ownship's height, 6 km in 120 s.
struct Setup {
  Setup(int aircraft, double seconds, double track_stale_after = 5.0) {
    hl::ServiceParams p;
    p.daa.safety.track.latency_mode = heliguard::safety::LatencyMode::kAddToReactionTime;
    p.daa.safety.track.stale_after = track_stale_after;
    p.ownship.stale_after = 1e6;  // one fix for the whole run
    p.ownship.reference = kOrigin;
    p.gdl90_listen.reset();
    p.autopilot = hl::Endpoint::Loopback(9);
    core = std::make_unique<hl::ServiceCore>(p, sink, nullptr);
    mav::FrameBytes f;
    mav::Heartbeat h;
    h.type = mav::kTypeQuadrotor;
    h.autopilot = 12;
    core->OnDatagram(Frame(f, mav::Encode(h, {0, 1, 1}, f)), false, 0.0);
    const ht::LocalNed frame(kOrigin);
    const ht::Geodetic own = frame.ToGeodetic({0.0, 0.0, -100.0});
    mav::GlobalPositionInt g;
    g.time_boot_ms = 1;
    g.lat_e7 = static_cast<std::int32_t>(std::lround(own.latitude_deg * 1e7));
    g.lon_e7 = static_cast<std::int32_t>(std::lround(own.longitude_deg * 1e7));
    g.alt_mm = static_cast<std::int32_t>(std::lround(own.height_m * 1e3));
    core->OnDatagram(Frame(f, mav::Encode(g, {0, 1, 1}, f)), false, 0.0);
    for (double t = 0.0; t < seconds; t += 0.5) {
      for (int k = 0; k < aircraft; ++k) {
        // A pass every 120 s, each by a new aircraft (the last one's track goes stale).
        const int pass = static_cast<int>(t / 120.0);
        const double abeam = 300.0 + 100.0 * k;
        const Eigen::Vector3d p_ned(-3000.0 + 50.0 * (t - 120.0 * pass), abeam * (k % 2 == 0 ? 1.0 : -1.0), -100.0);
        const ht::Geodetic at = frame.ToGeodetic(p_ned);
        ht::TrafficRecord r;
        r.address = 0xA00000u + static_cast<std::uint32_t>(k + 16 * pass);
        r.callsign = "HELI";
        r.latitude_deg = at.latitude_deg;
        r.longitude_deg = at.longitude_deg;
        r.altitude_m = at.height_m;
        r.ground_speed_mps = 50.0;
        r.track_deg = 0.0;
        r.vertical_rate_mps = 0.0;
        r.emitter_category = 7;
        times.push_back(t + 1e-3 * k);
        datagrams.push_back(mav::EncodeAdsbVehicle(mav::FromRecord(r)));
      }
    }
  }
  Discard sink;
  std::unique_ptr<hl::ServiceCore> core;
  std::vector<double> times;
  std::vector<std::vector<std::uint8_t>> datagrams;
};

void BM_TrafficDatagramToDecision(benchmark::State& state) {
  const int aircraft = static_cast<int>(state.range(0));
  // 3,840 datagrams a set-up, whatever the number of aircraft (few pauses to rebuild it).
  const double seconds = 120.0 * 16 / aircraft;
  auto setup = std::make_unique<Setup>(aircraft, seconds);
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == setup->datagrams.size()) {
      state.PauseTiming();
      setup = std::make_unique<Setup>(aircraft, seconds);
      i = 0;
      state.ResumeTiming();
    }
    setup->core->OnDatagram(setup->datagrams[i], false, setup->times[i]);
    ++i;
  }
  // Of the last set-up's run: each report decided on.
  state.counters["reports"] = static_cast<double>(setup->core->inputs().reports);
  state.counters["decisions"] = static_cast<double>(setup->core->counts().decisions);

}
BENCHMARK(BM_TrafficDatagramToDecision)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMicrosecond);

// The tracks built over the first 30 s, then a decision each tick (50 Hz) with no more traffic:
// the tracks are kept (stale after an hour here) and flown on by their filters.
std::unique_ptr<Setup> Ticking(int aircraft) {
  auto setup = std::make_unique<Setup>(aircraft, 30.0, 3600.0);
  for (std::size_t i = 0; i < setup->datagrams.size(); ++i) {
    setup->core->OnDatagram(setup->datagrams[i], false, setup->times[i]);
  }
  return setup;
}

void BM_TickWithoutTraffic(benchmark::State& state) {
  const int aircraft = static_cast<int>(state.range(0));
  std::unique_ptr<Setup> setup = Ticking(aircraft);
  double now = 30.0;
  for (auto _ : state) {
    setup->core->Tick(now);
    now += 0.02;
    if (now > 600.0) {
      state.PauseTiming();
      setup = Ticking(aircraft);
      now = 30.0;
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_TickWithoutTraffic)->Arg(1)->Arg(16)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
