// The encounter runner: a scenario's WCERT table reaches the safety logic (a table for the other
// maneuver refused, points outside it flown and counted), its options are checked, the recorded
// and sampled modes agree, and ASTM F3442's events are measured, unmitigated flights included.
#include <heliguard/safety/wcert_table.h>
#include <heliguard/sim/encounter_runner.h>
#include <heliguard/sim/scenario_file.h>
#include <heliguard/traffic/traffic_log.h>

#include <gtest/gtest.h>

#include <cmath>

namespace heliguard::sim {
namespace {

TEST(RunnerTest, AScenariosWcertTableGivesEachSetItsReactionTime) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.compensate_drag = true;  // the shipped table is for the compensating maneuver
  s.hybrid.safety.reaction_time = 9.0;     // what the table replaces
  s.wind_ned = {-5.0, -5.0, 0.0};
  s.wcert_table = HELIGUARD_WCERT_TABLE;
  s.duration = 12.0;
  RunOptions options;
  options.baseline = Baseline::kNone;
  std::unique_ptr<HybridController> hc;
  const EncounterResult r = RunEncounter(s, options, nullptr, &hc);
  const safety::SafetyParams& flown = hc->params().safety;
  ASSERT_NE(flown.wcert_table, nullptr);
  EXPECT_NEAR(flown.wind_bound, std::sqrt(50.0), 1e-12);  // the scenario's wind, without a bound of its own
  ASSERT_FALSE(hc->activations().empty());
  // The set entered took the table's time at its speed, for an air-speed bound between the
  // hover's (the wind alone) and the cruise's plus the wind's.
  const ActivationRecord& a = hc->activations().front();
  const safety::WcertTable table = safety::WcertTable::Read(HELIGUARD_WCERT_TABLE);
  const double amax = s.hybrid.safety.max_acceleration;
  EXPECT_GE(a.reaction_time, table.Lookup(amax, a.set_speed, std::sqrt(50.0)));
  EXPECT_LE(a.reaction_time, table.Lookup(amax, a.set_speed, 28.3 * 1.05 + std::sqrt(50.0)));
  EXPECT_LT(a.reaction_time, 9.0);
  EXPECT_EQ(r.outside_envelope, 0);
  EXPECT_FALSE(r.separation_violated);

  Scenario bounded = s;
  bounded.wind_bound = 12.0;
  std::unique_ptr<HybridController> hb;
  RunEncounter(bounded, options, nullptr, &hb);
  EXPECT_EQ(hb->params().safety.wind_bound, 12.0);

  s.hybrid.safety.compensate_drag = false;
  try {
    RunEncounter(s, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("wcert_ri_drag.json"), std::string::npos) << what;
    EXPECT_NE(what.find("compensate_drag"), std::string::npos) << what;
  }
}

// Fig. 6 in heliguard's configuration: the conflict comes 5 s into the flight, while the
// quadrotor still accelerates from rest toward its cruise. With the out-of-trim tables the set
// entered was built for that acceleration (the hybrid controller feeds the plant's), and its
// reaction time is above the one the same run takes with every start in trim (3.30 s against
// 2.95 s; one search step, 0.05 s, is what the smallest out-of-trim table can add).
TEST(RunnerTest, AStartWhileAcceleratingTakesTheOutOfTrimReactionTime) {
  const std::vector<std::string> widened = safety::WcertTableFiles(HELIGUARD_WIDENED_WCERT_DIR);
  const Scenario out_of_trim =
      HeliguardScenario(HELIGUARD_WCERT_TABLE, widened, safety::WcertTableFiles(HELIGUARD_OUT_OF_TRIM_WCERT_DIR));
  const Scenario in_trim = HeliguardScenario(HELIGUARD_WCERT_TABLE, widened);
  RunOptions options;
  options.baseline = Baseline::kNone;
  std::unique_ptr<HybridController> a, b;
  const EncounterResult ra = RunEncounter(out_of_trim, options, nullptr, &a);
  const EncounterResult rb = RunEncounter(in_trim, options, nullptr, &b);
  ASSERT_FALSE(a->activations().empty());
  ASSERT_FALSE(b->activations().empty());
  EXPECT_FALSE(a->params().safety.out_of_trim_tables.empty());
  const ActivationRecord& first = a->activations().front();
  EXPECT_GT(first.reaction_time, b->activations().front().reaction_time + 0.04);
  // No earlier than in trim: the larger set is entered first.
  EXPECT_LE(first.time, b->activations().front().time);
  EXPECT_FALSE(ra.separation_violated);
  EXPECT_FALSE(rb.separation_violated);
}

// Beyond the table's air speeds (cruise 28.3 plus 14.1 m/s of wind, over its 38.5 m/s) the run
// flies, by the out-of-grid policy, and says so.
TEST(RunnerTest, AirSpeedsBeyondTheTableFlyAndAreCounted) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.compensate_drag = true;
  s.wcert_table = HELIGUARD_WCERT_TABLE;
  s.duration = 20.0;  // the maneuver takes the ground speed to 65 m/s
  RunOptions options;
  options.baseline = Baseline::kNone;
  const EncounterResult r = RunEncounter(s, options);
  EXPECT_GT(r.outside_envelope, 0);
  EXPECT_FALSE(r.activations.empty());
}

// In the paper's wind (14.1 m/s) the cruise plus the wind (42.4 m/s) would leave the table's
// 38.5 m/s of air speed; with the envelope protection the cruise is capped at 38.5 - 14.1 - 1
// m/s, the run keeps its separation, and every set built before the maneuver is in the grid.
TEST(RunnerTest, TheEnvelopeProtectionCapsTheCruiseInThePapersWind) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.compensate_drag = true;
  s.hybrid.safety.envelope_protection = true;
  s.wcert_table = HELIGUARD_WCERT_TABLE;
  RunOptions options;
  options.baseline = Baseline::kNone;
  std::unique_ptr<HybridController> hc;
  const EncounterResult r = RunEncounter(s, options, nullptr, &hc);
  const double wind = std::sqrt(200.0);
  EXPECT_NEAR(hc->params().control.position.cruise_speed, 38.5 - wind - 1.0, 1e-12);
  EXPECT_EQ(s.hybrid.control.position.cruise_speed, 28.3);
  ASSERT_FALSE(r.activations.empty());
  EXPECT_FALSE(r.separation_violated);
  // The activation's set was built within the grid: its reaction time is the table's.
  const ActivationRecord& a = hc->activations().front();
  const safety::WcertTable table = safety::WcertTable::Read(HELIGUARD_WCERT_TABLE);
  EXPECT_LE(a.reaction_time, table.Lookup(s.hybrid.safety.max_acceleration, a.set_speed, 38.5));

  // The cap is the table's to give: none without protection, or for a table at rest alone;
  // a wind that alone leaves the envelope leaves the slowest cruise.
  safety::SafetyParams p = hc->params().safety;
  EXPECT_NEAR(p.CruiseCap(), 38.5 - wind - 1.0, 1e-12);
  p.wind_bound = 40.0;
  EXPECT_EQ(p.CruiseCap(), safety::SafetyParams::kSlowestCruise);
  p.envelope_protection = false;
  EXPECT_EQ(p.CruiseCap(), INFINITY);
  p.envelope_protection = true;
  auto at_rest = std::make_shared<safety::WcertTable>(*p.wcert_table);
  at_rest->grid.s_max = 0.0;
  p.wcert_table = at_rest;
  EXPECT_EQ(p.CruiseCap(), INFINITY);
  p.wcert_table.reset();
  EXPECT_EQ(p.CruiseCap(), INFINITY);
}

// Fig. 6 in 3-D, with the vertical screening on: the helicopter 1,000 m above the quadrotor's
// cruise is no threat and the quadrotor flies its route (the baseline's time); 10 m above it
// is, as in the horizontal logic. With the quadrotor cruising at 300 m, a helicopter 150 m
// below flying level is no threat, and one climbing at 10 m/s, which reaches 300 m 15 s into
// the encounter, is. The same 300 m above, reported barometric: a threat, by the wider
// threshold for an altitude the quadrotor cannot relate to its GNSS height.
TEST(RunnerTest, TheVerticalScreeningFliesFig6In3D) {
  auto fly = [](double above, double climb, double cruise_altitude = 100.0, bool pressure = false) {
    Scenario s = Fig6Scenario();
    s.hybrid.safety.reaction_time = 0.6;  // what this model needs for Fig. 6
    s.hybrid.safety.vertical.enabled = true;
    s.start_ned.z() = cruise_altitude > 100.0 ? -cruise_altitude : 0.0;
    s.waypoint_ned.z() = -cruise_altitude;
    s.intruders[0].position_ned.z() = -cruise_altitude - above;
    s.intruders[0].velocity_ned.z() = -climb;
    s.intruders[0].pressure_altitude = pressure;
    RunOptions options;
    options.baseline = Baseline::kAlways;
    return RunEncounter(s, options);
  };
  const EncounterResult high = fly(1000.0, 0.0);
  EXPECT_TRUE(high.activations.empty());
  EXPECT_NEAR(high.flight_time, high.baseline_flight_time, 0.01);
  EXPECT_GT(high.min_separation_3d, 900.0);
  const EncounterResult close = fly(10.0, 0.0);
  ASSERT_FALSE(close.activations.empty());
  EXPECT_FALSE(close.separation_violated);
  EXPECT_GT(close.flight_time, close.baseline_flight_time + 1.0);

  EXPECT_TRUE(fly(-150.0, 0.0, 300.0).activations.empty());
  const EncounterResult climbing = fly(-150.0, 10.0, 300.0);
  ASSERT_FALSE(climbing.activations.empty());
  EXPECT_FALSE(climbing.separation_violated);

  EXPECT_TRUE(fly(300.0, 0.0).activations.empty());
  EXPECT_FALSE(fly(300.0, 0.0, 100.0, true).activations.empty());
}

// With the latency added to the reaction time (the paper's way) a report is used as current,
// so the intruder is up to 2 s of its own motion ahead of its track. The lift by the relative
// velocity covers that only along the relative velocity; with the ownship moving, the rest
// (its own motion during the latency) shifts the miss distance sideways. The shipped scenario,
// seed 4 (the encounter program's --seed 4): heliguard's first maneuver leaves the quadrotor on
// its way back to the waypoint at 23.4 m/s when the second helicopter crosses it head-on; its
// track then misses by 40 m where the helicopter misses by 6 m, and without the inflation by the
// ownship's speed times the latency the helicopter passes at 0.1 m.
TEST(RunnerTest, LatencyAddedToTheReactionTimeCoversTheOwnshipsMotion) {
  Scenario s = LoadScenario(std::string(HELIGUARD_SCENARIO_DIR) + "/two_helicopters_adsb.toml",
                            HeliguardScenario(HELIGUARD_WCERT_TABLE));
  ASSERT_EQ(s.hybrid.safety.track.latency_mode, safety::LatencyMode::kAddToReactionTime);
  s.link.seed = 4 * 2 + 7;
  s.hybrid.seed = 4 * 2 + 1;
  s.duration = 80.0;
  RunOptions options;
  options.baseline = Baseline::kNone;
  std::unique_ptr<HybridController> hc;
  const EncounterResult r = RunEncounter(s, options, nullptr, &hc);
  ASSERT_EQ(r.activations.size(), 2u);
  EXPECT_FALSE(r.separation_violated);
  EXPECT_GT(r.per_intruder.at(1).min_separation, 2.0 * s.hybrid.safety.min_separation);
  // The second set was inflated by the ownship's speed then, rounded up to 5 m/s, times 2 s.
  const ActivationRecord& second = hc->activations().at(1);
  const std::optional<std::size_t> heli2 = hc->safety().FindTrack(0xA00002);
  ASSERT_TRUE(heli2.has_value());
  EXPECT_EQ(second.intruder, 0xA00002u);
  const double own_speed = (second.relative.velocity + hc->safety().track(*heli2).velocity()).norm();
  EXPECT_GE(own_speed, 5.0);
  const safety::SafetyParams& p = hc->params().safety;
  EXPECT_EQ(p.InflationFor(0.0), p.inflation);
  EXPECT_EQ(p.InflationFor(20.0), p.inflation + 2.0 * 20.0);
  EXPECT_EQ(p.InflationFor(20.5), p.inflation + 2.0 * 25.0);
  safety::SafetyParams propagated = p;
  propagated.track.latency_mode = safety::LatencyMode::kPropagateByAge;
  EXPECT_EQ(propagated.InflationFor(20.0), p.inflation);
}

// Recorded traffic with outliers: Fig. 6's helicopter written as 1 Hz reports with two of them
// 1 km off, replayed as the encounter program does (BuildTracks, then the link). The run flies
// with the table, the glitches are set apart from the motion, heard, rejected by the track's
// gate and counted, and the separation holds.
TEST(RunnerTest, RecordedTrafficWithGlitchesFliesAndRejectsThem) {
  const traffic::LocalNed frame({48.3537, 11.7861, 450.0});
  const Eigen::Vector3d start(550.0, 550.0, -100.0), velocity(-70.0 / std::sqrt(2.0), -70.0 / std::sqrt(2.0), 0.0);
  std::vector<traffic::TrafficRecord> records;
  for (int k = 0; k <= 30; ++k) {
    Eigen::Vector3d p = start + k * velocity;
    if (k == 3 || k == 6) p.x() += 1000.0;
    const traffic::Geodetic g = frame.ToGeodetic(p);
    traffic::TrafficRecord r;
    r.time_s = 1000.0 + k;
    r.address = 0xA00001;
    r.callsign = "HELI1";
    r.latitude_deg = g.latitude_deg;
    r.longitude_deg = g.longitude_deg;
    r.altitude_m = g.height_m;
    records.push_back(r);
  }
  const traffic::TrackSet set = traffic::BuildTracks(records, frame);
  ASSERT_EQ(set.aircraft.size(), 1u);
  EXPECT_EQ(set.outliers, 2);
  Scenario s = Fig6Scenario();
  s.hybrid.safety.compensate_drag = true;
  s.wcert_table = HELIGUARD_WCERT_TABLE;
  s.wind_ned = {-5.0, -5.0, 0.0};
  s.duration = 25.0;
  s.intruders.clear();
  const traffic::AircraftTrack& a = set.aircraft[0];
  s.recorded_intruders.push_back({a.callsign, a.address, std::make_shared<const dynamics::RecordedTrack>(a.track), a.pressure_altitude,
                                  a.outliers});
  RunOptions options;
  options.baseline = Baseline::kNone;
  const EncounterResult r = RunEncounter(s, options);
  EXPECT_EQ(r.reports_rejected, 2);
  EXPECT_EQ(r.track_restarts, 0);
  ASSERT_FALSE(r.activations.empty());
  EXPECT_FALSE(r.separation_violated);
  EXPECT_GT(r.min_separation, 2.0 * s.hybrid.safety.min_separation);
}

TEST(RunnerTest, OptionsAreChecked) {
  RunOptions bad;
  bad.sample_period = -0.01;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  RunOptions early;
  early.stop_early = true;  // needs sampling
  EXPECT_THROW(early.Validate(), std::invalid_argument);
}

TEST(RunnerTest, TheRecordedAndTheSampledRunTellTheSameStory) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.reaction_time = 0.7;
  RunOptions recorded;
  recorded.baseline = Baseline::kNone;
  RunOptions sampled = recorded;
  sampled.sample_period = 0.01;
  const EncounterResult a = RunEncounter(s, recorded), b = RunEncounter(s, sampled);
  ASSERT_EQ(a.activations.size(), b.activations.size());
  for (std::size_t i = 0; i < a.activations.size(); ++i) EXPECT_EQ(a.activations[i].on, b.activations[i].on);
  // Fig. 6 closes at up to ~100 m/s: 10 ms samples miss the closest approach by at most
  // sqrt(d^2 + 0.5^2) - d (half a spacing of 1 m, across it).
  const double d = a.min_separation;
  EXPECT_NEAR(b.min_separation, d, std::sqrt(d * d + 0.25) - d + 1e-9);
  ASSERT_EQ(a.per_intruder.size(), 1u);
  EXPECT_EQ(a.per_intruder[0].callsign, "HELI1");
  EXPECT_EQ(a.per_intruder[0].min_separation, a.min_separation);
  double total = 0.0;
  for (const auto& [mode, seconds] : a.time_in_mode) total += seconds;
  EXPECT_NEAR(total, s.duration, 1e-9);
}

// A leg due north from rest, 800 m, without wind or position error (its line held to 0.2 m, the
// take-off's transient), and a helicopter flying the opposite way at `speed`, `lateral` m to the
// east and `above` m higher.
Scenario Passing(double lateral, double above, double speed = 40.0) {
  Scenario s = Fig6Scenario();
  s.name = "passing";
  s.waypoint_ned = {800.0, 0.0, -100.0};
  s.wind_ned.setZero();
  s.hybrid.gps_sigma = 0.0;
  s.link.position_sigma = 0.0;
  s.duration = 40.0;
  s.intruders = {{"HELI1", 0xA00001, {1200.0, lateral, -100.0 - above}, {-speed, 0.0, 0.0}}};
  return s;
}

TEST(RunnerTest, NearMidAirCollisionAndWellClearAreAstmsCylinders) {
  RunOptions unmitigated;
  unmitigated.baseline = Baseline::kNone;
  unmitigated.sample_period = 0.01;
  unmitigated.hear_traffic = false;
  struct Case {
    double lateral, above;
    bool nmac, well_clear_lost;
  };
  // Inside both; between the two horizontal radii; beyond both; overhead but above the NMAC's
  // 30.48 m and within well clear's 76.2 m; overhead above both.
  for (const Case c : {Case{100.0, 0.0, true, true}, Case{300.0, 0.0, false, true}, Case{700.0, 0.0, false, false},
                       Case{0.0, 40.0, false, true}, Case{0.0, 80.0, false, false}}) {
    const EncounterResult r = RunEncounter(Passing(c.lateral, c.above), unmitigated);
    EXPECT_EQ(r.reports_delivered, 0);
    EXPECT_TRUE(r.activations.empty());
    EXPECT_EQ(r.near_mid_air_collision, c.nmac) << c.lateral << " m beside, " << c.above << " m above";
    EXPECT_EQ(r.well_clear_lost, c.well_clear_lost) << c.lateral << " m beside, " << c.above << " m above";
    // Unmitigated, the closest approach is the geometry's: the leg's line is held to 0.2 m, and
    // 10 ms samples at up to 68 m/s of closing pass at most 0.34 m before or after the closest
    // point: sqrt(0.2^2 + 0.34^2) < 0.4 m.
    EXPECT_NEAR(r.min_separation, c.lateral, 0.4) << c.lateral << " m beside, " << c.above << " m above";
  }
  // Heard, a helicopter 10 m beside is avoided, beyond r_min: hear_traffic alone turned that off.
  RunOptions mitigated = unmitigated;
  mitigated.hear_traffic = true;
  const Scenario close = Passing(10.0, 0.0);
  EXPECT_NEAR(RunEncounter(close, unmitigated).min_separation, 10.0, 0.4);
  const EncounterResult heard = RunEncounter(close, mitigated);
  EXPECT_GT(heard.reports_delivered, 0);
  EXPECT_FALSE(heard.activations.empty());
  EXPECT_GT(heard.min_separation, close.hybrid.safety.min_separation);
}

TEST(RunnerTest, AnEarlyStopWaitsForWellClearToBeDecided) {
  // 500 m beside: never near enough for a guarded set (farther than FarRange from the leg), so
  // without the well-clear rule the sampled run would stop at its first check, before the
  // helicopter comes within 609.6 m.
  Scenario s = Passing(500.0, 0.0, 15.0);
  s.hybrid.control.position.cruise_speed = 10.0;
  s.duration = 90.0;
  ASSERT_LT(FarRange(s), 500.0);
  RunOptions early;
  early.baseline = Baseline::kNone;
  early.sample_period = 0.01;
  early.stop_early = true;
  RunOptions whole = early;
  whole.stop_early = false;
  const EncounterResult a = RunEncounter(s, early), b = RunEncounter(s, whole);
  EXPECT_TRUE(b.well_clear_lost);
  EXPECT_TRUE(a.well_clear_lost);
  // The separation itself is measured whole only within FarRange: the early run stops once well
  // clear is lost, before the helicopter's closest 500 m.
  EXPECT_LT(a.min_separation, kWellClear.horizontal);
  EXPECT_NEAR(b.min_separation, 500.0, 0.4);
}

}  // namespace
}  // namespace heliguard::sim
