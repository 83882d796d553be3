// The closed loop over the wire: the live service commanding the simulated quadrotor over
// MAVLink flies what the hybrid controller flies in-process, to within what the wire adds (the
// decision's tick, the setpoint's hold, the quantization); in memory on one clock, and briefly
// over loopback UDP.
#include <heliguard/safety/wcert_table.h>
#include <heliguard/sim/encounter_runner.h>
#include <heliguard/sim/wire_loop.h>
#include <heliguard/traffic/traffic_log.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace heliguard::sim {
namespace {

constexpr double kDeg = 180.0 / 3.141592653589793;

// heliguard's configuration, as both sides can fly it: the latency added to the reaction time
// (the service cannot know a report's age), no GPS error (the wire's quantization is the
// fix's error), the tables applied.
Scenario Flyable(Scenario s) {
  s.hybrid.safety.track.latency_mode = safety::LatencyMode::kAddToReactionTime;
  s.hybrid.gps_sigma = 0.0;
  s.hybrid.safety.wind_bound = s.wind_bound.value_or(s.wind_ned.head<2>().norm());
  ApplyWcertTable(s);
  return s;
}

Scenario Heliguard() {
  return Flyable(HeliguardScenario(HELIGUARD_WCERT_TABLE, safety::WcertTableFiles(HELIGUARD_WIDENED_WCERT_DIR)));
}

// examples/scenarios/recorded_helicopter.toml: the helicopter that turns across the route and an
// aeroplane, from the synthetic MAVLink log, as the encounter program replays it.
Scenario RecordedHelicopter() {
  Scenario s = HeliguardScenario(HELIGUARD_WCERT_TABLE, safety::WcertTableFiles(HELIGUARD_WIDENED_WCERT_DIR));
  s.link.latency = 0.0;
  s.intruders.clear();
  const traffic::Geodetic reference{48.3537, 11.7861, 450.0};
  s.traffic.reference = Eigen::Vector3d(reference.latitude_deg, reference.longitude_deg, reference.height_m);
  const traffic::TrafficLog log =
      traffic::ReadTrafficFile(HELIGUARD_TRAFFIC_DIR "/heli_turn.tlog", traffic::Format::kMavlink);
  const traffic::TrackSet set = traffic::BuildTracks(log.records, traffic::LocalNed(reference));
  for (const traffic::AircraftTrack& a : set.aircraft) {
    s.recorded_intruders.push_back({a.callsign.substr(0, 8), a.address,
                                    std::make_shared<const dynamics::RecordedTrack>(a.track), a.pressure_altitude,
                                    a.outliers, a.emitter_category});
  }
  return Flyable(s);
}

struct Both {
  EncounterResult in_process;
  std::unique_ptr<HybridController> controller;
  WireLoopResult wire;
  live::ServiceParams service;
};

Both FlyBoth(const Scenario& s) {
  Both b;
  const SimulatedAutopilotParams autopilot;
  b.service = ServiceParamsFor(s, autopilot.reference);
  b.in_process = RunEncounter(s, {.baseline = Baseline::kNone}, nullptr, &b.controller);
  b.wire = FlyInMemory(s, b.service, autopilot);
  return b;
}

// The wire's bounds for the first maneuver, against the in-process run:
// - the decision: the guard is sampled at the service's tick (20 ms) where the simulation finds
//   its crossing, and the autopilot takes the setpoint at its next controller tick (2 ms);
// - the heading: eq. 6 at a state up to one tick later, the fix to 1e-7 deg and 1 cm/s: under
//   0.1 deg where the geometry is not degenerate;
// - the separation: the maneuver starts up to a tick later, so where the ownship is at the
//   closest approach moves by at most a_max (t_closest - t_start) times that tick; 0.2 m more for
//   the held and predicted force (mid-hold, from 50 Hz velocities) and the quantization;
// - the end: at a fix in both (5 Hz), one fix apart where the clear rule turns within the wire's
//   error of a fix time, and the autopilot resumes after its setpoint timeout (0.15 s).
void ExpectTheWireFliesTheSame(const Scenario& s, const Both& b) {
  ASSERT_FALSE(b.in_process.activations.empty());
  ASSERT_FALSE(b.wire.maneuvers.empty());
  const double tick = b.service.tick_period, control = 1.0 / s.hybrid.control.rate_hz;
  const double on = b.in_process.activations[0].on;
  EXPECT_GE(b.wire.maneuvers[0].start, on - 1e-9);
  EXPECT_LE(b.wire.maneuvers[0].start, on + tick + control);
  const live::DaaEvent* conflict = nullptr;
  for (const live::DaaEvent& e : b.wire.events) {
    if (e.kind == live::DaaEvent::Kind::kConflict && !conflict) conflict = &e;
  }
  ASSERT_NE(conflict, nullptr);
  EXPECT_NEAR(conflict->heading * kDeg, b.controller->activations()[0].heading * kDeg, 0.1);
  const double shift = s.hybrid.safety.max_acceleration * (b.in_process.min_separation_time - on) * tick;
  EXPECT_NEAR(b.wire.min_separation, b.in_process.min_separation, shift + 0.2);
  ASSERT_GE(b.in_process.activations[0].off, 0.0);
  ASSERT_GE(b.wire.maneuvers[0].end, 0.0);
  EXPECT_NEAR(b.wire.maneuvers[0].end, b.in_process.activations[0].off, 1.0 / s.hybrid.gps_rate + 0.15 + tick);
  EXPECT_EQ(b.wire.maneuvers.size(), b.in_process.activations.size());
  // Every report the autopilot forwarded reached the logic, every fix was taken.
  EXPECT_EQ(b.wire.inputs.reports, b.wire.reports_sent);
  EXPECT_EQ(b.wire.inputs.ownship_fixes, std::lround(s.duration * s.hybrid.gps_rate) + 1);
  EXPECT_EQ(b.wire.inputs.skipped.total(), 0);
}

TEST(WireLoopTest, Fig6OverTheWireFliesWhatTheHybridControllerFlies) {
  const Scenario s = Heliguard();
  const Both b = FlyBoth(s);
  ExpectTheWireFliesTheSame(s, b);
  EXPECT_GT(b.wire.setpoints, 0);
  EXPECT_EQ(b.wire.outputs.setpoints_withheld, 0);
}

TEST(WireLoopTest, RecordedTrafficOverTheWireFliesWhatTheHybridControllerFlies) {
  const Scenario s = RecordedHelicopter();
  const Both b = FlyBoth(s);
  ExpectTheWireFliesTheSame(s, b);
  // The same aircraft avoided (the turning helicopter).
  for (const live::DaaEvent& e : b.wire.events) {
    if (e.kind != live::DaaEvent::Kind::kConflict) continue;
    EXPECT_EQ(e.address, b.controller->activations()[0].intruder);
    break;
  }
}

TEST(WireLoopTest, TheLoopRunsOverLoopbackUdp) {
  // Fig. 6 for 7 s at 4 times real time (1.75 s of the wall clock): the maneuver at 5 s.
  Scenario s = Heliguard();
  s.duration = 7.0;
  const SimulatedAutopilotParams autopilot;
  const WireLoopResult r = FlyOverUdp(s, ServiceParamsFor(s, autopilot.reference), autopilot, 4.0);
  ASSERT_EQ(r.maneuvers.size(), 1u);
  // The scheduling of two threads on a shared machine adds its jitter, times the scale: 25 ms
  // of the wall clock allowed, 0.1 s of the scenario's.
  EXPECT_NEAR(r.maneuvers[0].start, 5.0, 0.1 + 0.02);
  EXPECT_GT(r.setpoints, 10);
  EXPECT_EQ(r.inputs.reports, r.reports_sent);
  EXPECT_EQ(r.inputs.skipped.total(), 0);
  EXPECT_FALSE(r.decision_latency.empty());
}

}  // namespace
}  // namespace heliguard::sim
