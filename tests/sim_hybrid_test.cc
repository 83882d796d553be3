// The hybrid controller end to end: the guard against the closed-form crossing, the paper's
// Fig. 6 with and without the reaction time it needs, noise, latency, stale tracks, two
// helicopters, a user mode, determinism.
#include <heliguard/dynamics/intruder.h>
#include <heliguard/reach/avoid_set.h>
#include <heliguard/sim/encounter_runner.h>
#include <heliguard/sim/scenario.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>

namespace heliguard::sim {
namespace {

namespace hd = heliguard::dynamics;
namespace ha = heliguard::automaton;
namespace hctl = heliguard::control;

// Our 6-DOF model with the paper's drag needs this early reaction for Fig. 6 (the encounter
// program reports 24.6 m at 0.6 s and 19.7 m at 0.5 s); the tests use a little margin.
constexpr double kWcertFig6 = 0.7;

EncounterResult Fly(const Scenario& s, std::unique_ptr<HybridController>* keep = nullptr) {
  std::unique_ptr<HybridController> hc;
  EncounterResult r = RunEncounter(s, {.baseline = Baseline::kNone}, nullptr, &hc);
  if (keep) *keep = std::move(hc);
  return r;
}

// A hovering quadrotor, a helicopter passing 8 m to its side at 50 m/s, no noise and no delay:
// the conflict fires when the relative position reaches the raised boundary,
// y = Y(8 m) + v WCERT, i.e. at t* = (d0 - Y(8) - v WCERT) / v. The guarded set is a polygon
// (64 points per branch: < 3 cm of chord error, 0.6 ms at 50 m/s), and the hover is exact.
TEST(HybridControllerTest, GuardFiresAtTheClosedFormCrossing) {
  Scenario s;
  s.start_ned = s.waypoint_ned = {0.0, 0.0, -50.0};
  s.duration = 10.0;
  s.hybrid.safety.reaction_time = 0.3;
  s.hybrid.safety.inflation = 0.0;
  s.hybrid.gps_sigma = 0.0;
  s.link.position_sigma = 0.0;
  s.link.latency = 0.0;
  const double v = 50.0, d0 = 400.0, offset = 8.0;
  s.intruders.push_back({"HELI1", 0xA00001, {d0, offset, -50.0}, {-v, 0.0, 0.0}});
  std::unique_ptr<HybridController> hc;
  const EncounterResult r = Fly(s, &hc);
  ASSERT_GE(r.activations.size(), 1u);
  const reach::AvoidSet avoid(s.hybrid.safety.max_acceleration, s.hybrid.safety.min_separation);
  // Ownship minus helicopter is at -8 m laterally in the encounter frame: |x| = 8 m.
  const double expected = (d0 - avoid.UpperBoundary(offset, v) - v * s.hybrid.safety.reaction_time) / v;
  EXPECT_NEAR(r.activations.front().on, expected, 1e-3);
}

TEST(HybridControllerTest, Fig6WithTheWcertItNeedsKeepsTheSeparation) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.reaction_time = kWcertFig6;
  const EncounterResult r = Fly(s);
  EXPECT_GE(r.min_separation, s.hybrid.safety.min_separation);
  EXPECT_FALSE(r.separation_violated);
  ASSERT_EQ(r.activations.size(), 1u);
  EXPECT_GT(r.activations.front().off, r.activations.front().on);
}

// Without early reaction (and without inflation) the closed-form boundary is only right for
// the kinematic model: the 6-DOF vehicle, slowed by rotational inertia and drag, intrudes.
TEST(HybridControllerTest, Fig6WithThePurelyKinematicBoundaryIntrudes) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.reaction_time = 0.0;
  s.hybrid.safety.inflation = 0.0;
  const EncounterResult r = Fly(s);
  EXPECT_LT(r.min_separation, s.hybrid.safety.min_separation);
  EXPECT_TRUE(r.separation_violated);
  EXPECT_EQ(r.activations.size(), 1u);  // it did react, on the kinematic boundary
}

TEST(HybridControllerTest, OneActivationPerEncounterUnderNoise) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Scenario s = Fig6Scenario();
    s.hybrid.safety.reaction_time = kWcertFig6;
    s.hybrid.seed = seed;
    s.link.seed = 100 + seed;
    const EncounterResult r = Fly(s);
    EXPECT_EQ(r.activations.size(), 1u) << "seed " << seed;
  }
}

// 2 s of ADS-B latency: filtering each report at its time of applicability, or using it as if
// current and reacting 2 s earlier (the paper's way), both keep the separation.
TEST(HybridControllerTest, BothLatencyModesAreSafeAtTwoSecondsOfLatency) {
  for (safety::LatencyMode mode : {safety::LatencyMode::kPropagateByAge, safety::LatencyMode::kAddToReactionTime}) {
    Scenario s = Fig6Scenario();
    s.hybrid.safety.reaction_time = kWcertFig6;
    s.link.latency = 2.0;
    s.hybrid.safety.max_latency = 2.0;
    s.hybrid.safety.track.latency_mode = mode;
    const EncounterResult r = Fly(s);
    EXPECT_GE(r.min_separation, s.hybrid.safety.min_separation)
        << (mode == safety::LatencyMode::kPropagateByAge ? "propagate" : "add");
    EXPECT_EQ(r.activations.size(), 1u);
  }
}

TEST(HybridControllerTest, StaleTracksAreDropped) {
  HybridParams p;
  HybridController hc(p, {0.0, 0.0, -50.0});
  RunRecorder recorder;
  hc.AddObserver(recorder);
  hc.Start(hd::RestState({0.0, 0.0, -50.0}));
  // A distant helicopter heard for 2 s only.
  const hd::ConstantVelocityIntruder heli({3000.0, 0.0, -50.0}, {-50.0, 0.0, 0.0});
  hd::AdsbLinkParams lp;
  lp.latency = 0.0;
  hd::AdsbLink link(lp, {0xABCDEF, "GONE"});
  std::vector<hd::AdsbReport> reports;
  link.Poll(2.0, heli, reports);
  for (const auto& r : reports) hc.Deliver(r);
  hc.AdvanceTo(3.0);
  EXPECT_EQ(hc.safety().track_count(), 1u);
  hc.AdvanceTo(8.0);  // last report at 2 s, stale after 5 s, checked every 0.5 s
  EXPECT_EQ(hc.safety().track_count(), 0u);
  ASSERT_FALSE(recorder.log.empty());
  EXPECT_NE(recorder.log.back().text.find("ABCDEF dropped"), std::string::npos) << recorder.log.back().text;
  EXPECT_GT(recorder.log.back().time, 7.0);
}

// Fig. 6 heard through a link that glitches: one report in eight is off by 1 km (in a direction
// that turns from one glitch to the next). The glitches are rejected, counted and logged, no
// track restarts, and the encounter flies as with clean reports: one activation, separation kept.
// Without the innovation gate the same reports pull the track away and the helicopter passes
// unavoided.
TEST(HybridControllerTest, GlitchingReportsAreRejectedAndTheSeparationHolds) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.reaction_time = kWcertFig6;
  const std::vector<IntruderTruth> truth = s.Intruders();
  ASSERT_EQ(truth.size(), 1u);
  auto fly = [&](bool glitch, RunRecorder& recorder) {
    auto hc = std::make_unique<HybridController>(s.hybrid, s.waypoint_ned, std::make_shared<hd::ConstantWind>(s.wind_ned));
    hc->AddObserver(recorder);
    hc->Start(StartState(s));
    dynamics::AdsbLinkParams link = s.link;
    hd::AdsbLink adsb(link, {truth[0].address, truth[0].callsign});
    std::vector<hd::AdsbReport> reports;
    adsb.Poll(s.duration, *truth[0].motion, reports);
    long glitches = 0;
    for (std::size_t k = 0; k < reports.size(); ++k) {
      hd::AdsbReport r = reports[k];
      if (glitch && k % 8 == 3) {
        const double a = 0.9 * static_cast<double>(k);
        r.position_ned += Eigen::Vector3d(1000.0 * std::cos(a), 1000.0 * std::sin(a), 0.0);
        ++glitches;
      }
      hc->Deliver(r);
    }
    hc->AdvanceTo(s.duration);
    double separation = std::numeric_limits<double>::infinity();
    const ha::Trajectory& tr = hc->simulator().trajectory();
    for (std::size_t i = 0; i < tr.size(); ++i) {
      const Eigen::Vector3d d = tr.state(i).head<3>() - truth[0].motion->StateAt(tr.time(i)).position_ned;
      separation = std::min(separation, d.head<2>().norm());
    }
    return std::make_tuple(std::move(hc), glitches, separation);
  };
  RunRecorder clean_log, glitchy_log, ungated_log;
  const auto [clean, none, clean_separation] = fly(false, clean_log);
  const auto [hc, glitches, separation] = fly(true, glitchy_log);
  ASSERT_GT(glitches, 5);
  EXPECT_EQ(none, 0);
  EXPECT_EQ(clean->run().reports_rejected, 0);
  EXPECT_EQ(hc->run().reports_rejected, glitches);
  EXPECT_EQ(hc->run().track_restarts, 0);
  long logged = 0;
  for (const LogEntry& l : glitchy_log.log) logged += l.text.find("A00001 rejected") != std::string::npos;
  EXPECT_EQ(logged, glitches);
  EXPECT_EQ(hc->activations().size(), 1u);
  EXPECT_GE(separation, s.hybrid.safety.min_separation);
  EXPECT_NEAR(separation, clean_separation, 2.0);  // the glitches' only effect: reports not used

  s.hybrid.safety.track.innovation_gate = std::numeric_limits<double>::infinity();
  const auto [ungated, also_glitches, ungated_separation] = fly(true, ungated_log);
  EXPECT_EQ(ungated->run().reports_rejected, 0);
  EXPECT_LT(ungated_separation, s.hybrid.safety.min_separation);
}

// Two helicopters: Fig. 6's, then a second one from the east that flies over the delivery
// point at t = 50 s, where the quadrotor hovers. Each is avoided, each with its own activation.
TEST(HybridControllerTest, TwoHelicopters) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.reaction_time = kWcertFig6;
  s.intruders.push_back({"HELI2", 0xA00002, {500.0, 500.0 + 60.0 * 50.0, -100.0}, {0.0, -60.0, 0.0}});
  std::unique_ptr<HybridController> hc;
  const EncounterResult r = Fly(s, &hc);
  EXPECT_GE(r.min_separation, s.hybrid.safety.min_separation);
  EXPECT_EQ(r.activations.size(), 2u);
  EXPECT_EQ(hc->safety().track_count(), 2u);
  ASSERT_EQ(hc->activations().size(), 2u);
  EXPECT_EQ(hc->activations()[0].intruder, 0xA00001u);
  EXPECT_EQ(hc->activations()[1].intruder, 0xA00002u);
}

// A second helicopter whose set is reached while the first maneuver is still on: the maneuver
// re-targets to it (it would otherwise stay disarmed at the return and pass within metres).
TEST(HybridControllerTest, ManeuverRetargetsToASecondHelicopter) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.reaction_time = kWcertFig6;
  // From the west along the point the quadrotor passes at 14.5 s after the first maneuver.
  s.intruders.push_back({"HELI2", 0xA00002, {152.2, -89.0 - 60.0 * 14.5, -100.0}, {0.0, 60.0, 0.0}});
  std::unique_ptr<HybridController> hc;
  const EncounterResult r = Fly(s, &hc);
  EXPECT_GE(r.min_separation, s.hybrid.safety.min_separation);
  ASSERT_GE(hc->activations().size(), 2u);
  EXPECT_EQ(hc->activations()[0].intruder, 0xA00001u);
  EXPECT_EQ(hc->activations()[1].intruder, 0xA00002u);
  EXPECT_EQ(hc->simulator().automaton().transitions()[hc->simulator().events().transition(1)].name, "retarget");
}

// A user mode added from outside safety/: "hold" hovers in place; entered at t = 3 s by a guard
// on time, it brings the vehicle to rest.
TEST(HybridControllerTest, UserDefinedModeRunsWithoutTouchingSafety) {
  HybridController hc(HybridParams{}, {500.0, 500.0, -100.0});
  hc.AddMode("hold", [](double, const hd::QuadrotorState& x, hctl::FlightController& fc, ha::Vector& d) {
    hctl::AttitudeReference level;
    level.angles << 0.0, 0.0, 0.0;
    HybridController::SetMotors(fc.TrackAttitudeHoldingAltitude(x, level, x[2]).motors, d);
  });
  hc.AddTransition({.name = "hold_now", .source = "position", .target = "hold",
                    .guard = {[](double t, const ha::Vector&, const ha::Vector&) { return 3.0 - t; }}});
  hc.Start(hd::RestState());
  hc.AdvanceTo(20.0);
  ASSERT_EQ(hc.simulator().events().size(), 1u);
  EXPECT_NEAR(hc.simulator().events().time(0), 3.0, 1e-8);
  EXPECT_EQ(hc.simulator().automaton().mode(hc.simulator().state().mode).name(), "hold");
  EXPECT_LT(hd::Velocity(hc.state()).norm(), 0.5);  // drag and a level attitude stop it
}

TEST(HybridControllerTest, FixedSeedSameSummary) {
  Scenario s = Fig6Scenario();
  const EncounterResult a = Fly(s), b = Fly(s);
  EXPECT_EQ(a.min_separation, b.min_separation);
  EXPECT_EQ(a.min_separation_time, b.min_separation_time);
  ASSERT_EQ(a.activations.size(), b.activations.size());
  for (std::size_t i = 0; i < a.activations.size(); ++i) {
    EXPECT_EQ(a.activations[i].on, b.activations[i].on);
    EXPECT_EQ(a.activations[i].off, b.activations[i].off);
  }
}

// The Fig. 6 helicopter as a recorded track (two samples on its straight line) flies the same
// encounter as the constant-velocity one: the link samples the same positions (to rounding)
// and draws the same noise, so the runs agree to far below a metre.
TEST(HybridControllerTest, RecordedTrackFliesLikeTheConstantVelocityIntruder) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.reaction_time = kWcertFig6;
  const EncounterResult constant = Fly(s);
  const IntruderSpec heli = s.intruders.at(0);
  s.intruders.clear();
  const std::vector<hd::TrackSample> samples = {{0.0, heli.position_ned},
                                                {s.duration, heli.position_ned + s.duration * heli.velocity_ned}};
  s.recorded_intruders.push_back({heli.callsign, heli.address, std::make_shared<hd::RecordedTrack>(samples)});
  EXPECT_NEAR(s.WorstClosingSpeed(), Fig6Scenario().WorstClosingSpeed(), 1e-9);
  const EncounterResult recorded = Fly(s);
  EXPECT_NEAR(recorded.min_separation, constant.min_separation, 1e-6);
  ASSERT_EQ(recorded.activations.size(), constant.activations.size());
  EXPECT_NEAR(recorded.activations[0].on, constant.activations[0].on, 1e-9);
}

// A recorded aircraft is only an intruder while its track covers the time: one that lands
// (its track ends) before the quadrotor gets near is never a conflict, and the separation is
// measured only while it is known.
TEST(HybridControllerTest, RecordedIntruderOnlyWhileItsTrackCovers) {
  Scenario s = Fig6Scenario();
  s.intruders.clear();
  const std::vector<hd::TrackSample> samples = {{0.0, {550.0, 550.0, -100.0}}, {5.0, {520.0, 520.0, -100.0}}};
  s.recorded_intruders.push_back({"GONE", 0xA00009, std::make_shared<hd::RecordedTrack>(samples)});
  const EncounterResult r = Fly(s);
  EXPECT_TRUE(r.activations.empty());
  EXPECT_EQ(r.reports_delivered, 11);  // 2 Hz from t = 0 to 5 s
  EXPECT_GT(r.min_separation, 500.0);   // measured over the first 5 s only

  s.recorded_intruders.push_back({"GONE2", 0xA00009, std::make_shared<hd::RecordedTrack>(samples)});
  EXPECT_THROW(s.Validate(), std::invalid_argument);  // the same address twice
  s.recorded_intruders.pop_back();
  s.recorded_intruders.push_back({"NULL", 0xA0000A, nullptr});
  EXPECT_THROW(s.Validate(), std::invalid_argument);
}

TEST(HybridControllerTest, BadScenarioFieldsNameThemselves) {
  Scenario s = Fig6Scenario();
  s.duration = -1.0;
  try {
    s.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Scenario.duration"), std::string::npos) << e.what();
  }
  s = Fig6Scenario();
  s.hybrid.safety.max_acceleration = 0.0;
  try {
    s.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SafetyParams.max_acceleration = 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace heliguard::sim
