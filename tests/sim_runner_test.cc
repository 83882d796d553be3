// The encounter runner: a scenario's WCERT table is looked up (and a table for the other
// maneuver refused), its options are checked, and the recorded and sampled modes agree.
#include <heliguard/sim/encounter_runner.h>

#include <gtest/gtest.h>

#include <cmath>

namespace heliguard::sim {
namespace {

TEST(RunnerTest, AScenariosWcertTableGivesItsReactionTime) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.compensate_drag = true;  // the shipped table is for the compensating maneuver
  s.hybrid.safety.reaction_time = 9.0;     // what the table must override
  s.wind_ned = {-5.0, -5.0, 0.0};          // cruise plus wind within the table's air speeds
  s.wcert_table = HELIGUARD_WCERT_TABLE;
  s.duration = 2.0;
  RunOptions options;
  options.baseline = Baseline::kNone;
  std::unique_ptr<HybridController> hc;
  RunEncounter(s, options, nullptr, &hc);
  const safety::WcertTable table = safety::WcertTable::Read(HELIGUARD_WCERT_TABLE);
  const double expected = table.Lookup(s.hybrid.safety.max_acceleration, s.WorstClosingSpeed(), LegAirspeed(s));
  EXPECT_EQ(hc->params().safety.reaction_time, expected);
  EXPECT_GT(expected, 0.0);
  EXPECT_LT(expected, 9.0);
  EXPECT_EQ(ReactionTimeFromTable(table, s, LegAirspeed(s)), expected);

  s.hybrid.safety.compensate_drag = false;
  try {
    RunEncounter(s, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("wcert_ri_drag.json"), std::string::npos) << what;
    EXPECT_NE(what.find("safety.compensate_drag"), std::string::npos) << what;
  }
  // Beyond the table's air speeds: an error naming the table and the value, not a guess.
  s.hybrid.safety.compensate_drag = true;
  s.wind_ned = {-10.0, -10.0, 0.0};
  try {
    RunEncounter(s, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("airspeed = 42.44"), std::string::npos) << e.what();
  }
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

}  // namespace
}  // namespace heliguard::sim
