// Scenario files: every key is stored in its own field, the shipped Fig. 6 file equals the
// built-in default in every field, and every bad key, value or syntax is rejected with its name.
#include <heliguard/sim/scenario_file.h>

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace heliguard::sim {
namespace {

// Field-by-field comparison of two scenarios, down to the last controller gain, each failure
// naming its field ("scenario.hybrid.safety.track.stale_after"). Doubles may differ by
// `tolerance` (0: exactly equal). Each struct's overload opens with a structured binding of all
// its fields: adding a field to the struct stops it compiling, so this list cannot silently fall
// behind the struct.
void ExpectSame(const std::string& what, double actual, double expected, double tolerance) {
  EXPECT_NEAR(actual, expected, tolerance) << what;
}
void ExpectSame(const std::string& what, const Eigen::Vector3d& actual, const Eigen::Vector3d& expected,
                double tolerance) {
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), tolerance)
      << what << " = [" << actual.transpose() << "], expected [" << expected.transpose() << "]";
}
void ExpectSame(const std::string& what, const std::string& actual, const std::string& expected, double) {
  EXPECT_EQ(actual, expected) << what;
}
void ExpectSame(const std::string& what, bool actual, bool expected, double) { EXPECT_EQ(actual, expected) << what; }
void ExpectSame(const std::string& what, std::uint64_t actual, std::uint64_t expected, double) {
  EXPECT_EQ(actual, expected) << what;
}
void ExpectSame(const std::string& what, std::uint32_t actual, std::uint32_t expected, double) {
  EXPECT_EQ(actual, expected) << what;
}
void ExpectSame(const std::string& what, std::uint8_t actual, std::uint8_t expected, double) {
  EXPECT_EQ(int{actual}, int{expected}) << what;
}
void ExpectSame(const std::string& what, safety::LatencyMode actual, safety::LatencyMode expected, double) {
  EXPECT_EQ(static_cast<int>(actual), static_cast<int>(expected))
      << what << " (" << static_cast<int>(safety::LatencyMode::kAddToReactionTime) << ": add, "
      << static_cast<int>(safety::LatencyMode::kPropagateByAge) << ": propagate)";
}
template <typename T>
void ExpectSame(const std::string& what, const std::optional<T>& actual, const std::optional<T>& expected,
                double tolerance) {
  ASSERT_EQ(actual.has_value(), expected.has_value()) << what << " is set in one scenario only";
  if (actual) ExpectSame(what, *actual, *expected, tolerance);
}

#define HELIGUARD_EXPECT_SAME_FIELD(field) ExpectSame(what + "." #field, actual.field, expected.field, tolerance)

void ExpectSame(const std::string& what, const dynamics::QuadrotorParams& actual,
                const dynamics::QuadrotorParams& expected, double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(mass);
  HELIGUARD_EXPECT_SAME_FIELD(inertia_x);
  HELIGUARD_EXPECT_SAME_FIELD(inertia_y);
  HELIGUARD_EXPECT_SAME_FIELD(inertia_z);
  HELIGUARD_EXPECT_SAME_FIELD(rotor_inertia);
  HELIGUARD_EXPECT_SAME_FIELD(thrust_coefficient);
  HELIGUARD_EXPECT_SAME_FIELD(torque_coefficient);
  HELIGUARD_EXPECT_SAME_FIELD(arm_length);
  HELIGUARD_EXPECT_SAME_FIELD(translational_drag);
  HELIGUARD_EXPECT_SAME_FIELD(rotational_drag);
  HELIGUARD_EXPECT_SAME_FIELD(gravity);
  HELIGUARD_EXPECT_SAME_FIELD(max_motor_speed);
}

void ExpectSame(const std::string& what, const control::PositionControllerParams& actual,
                const control::PositionControllerParams& expected, double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(cruise_speed);
  HELIGUARD_EXPECT_SAME_FIELD(max_vertical_speed);
  HELIGUARD_EXPECT_SAME_FIELD(position_gain);
  HELIGUARD_EXPECT_SAME_FIELD(velocity_gain);
  HELIGUARD_EXPECT_SAME_FIELD(velocity_integral_gain);
  HELIGUARD_EXPECT_SAME_FIELD(integral_limit);
  HELIGUARD_EXPECT_SAME_FIELD(velocity_filter_time);
  HELIGUARD_EXPECT_SAME_FIELD(attitude_filter_time);
  HELIGUARD_EXPECT_SAME_FIELD(vertical_gain);
  HELIGUARD_EXPECT_SAME_FIELD(vertical_filter_time);
  HELIGUARD_EXPECT_SAME_FIELD(max_vertical_acceleration);
  HELIGUARD_EXPECT_SAME_FIELD(thrust_margin);
  HELIGUARD_EXPECT_SAME_FIELD(max_tilt);
}

void ExpectSame(const std::string& what, const control::SlidingModeGains& actual,
                const control::SlidingModeGains& expected, double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(lambda);
  HELIGUARD_EXPECT_SAME_FIELD(k);
  HELIGUARD_EXPECT_SAME_FIELD(boundary);
}

void ExpectSame(const std::string& what, const control::AttitudeControllerGains& actual,
                const control::AttitudeControllerGains& expected, double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(roll);
  HELIGUARD_EXPECT_SAME_FIELD(pitch);
  HELIGUARD_EXPECT_SAME_FIELD(yaw);
}

void ExpectSame(const std::string& what, const control::FlightControllerParams& actual,
                const control::FlightControllerParams& expected, double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(rate_hz);
  HELIGUARD_EXPECT_SAME_FIELD(position);
  HELIGUARD_EXPECT_SAME_FIELD(attitude);
  HELIGUARD_EXPECT_SAME_FIELD(altitude);
}

void ExpectSame(const std::string& what, const safety::TrackParams& actual, const safety::TrackParams& expected,
                double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4, f5, f6, f7] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(position_sigma);
  HELIGUARD_EXPECT_SAME_FIELD(velocity_sigma);
  HELIGUARD_EXPECT_SAME_FIELD(acceleration_psd);
  HELIGUARD_EXPECT_SAME_FIELD(stale_after);
  HELIGUARD_EXPECT_SAME_FIELD(latency_mode);
  HELIGUARD_EXPECT_SAME_FIELD(innovation_gate);
  HELIGUARD_EXPECT_SAME_FIELD(velocity_tolerance);
  HELIGUARD_EXPECT_SAME_FIELD(velocity_window);
}

void ExpectSame(const std::string& what, const safety::VerticalParams& actual, const safety::VerticalParams& expected,
                double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(enabled);
  HELIGUARD_EXPECT_SAME_FIELD(threshold);
  HELIGUARD_EXPECT_SAME_FIELD(rate_margin);
  HELIGUARD_EXPECT_SAME_FIELD(horizon_margin);
  HELIGUARD_EXPECT_SAME_FIELD(pressure_uncertainty);
}

void ExpectSame(const std::string& what, const safety::SafetyParams& actual, const safety::SafetyParams& expected,
                double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15, f16, f17,
                                f18, f19, f20, f21, f22, f23, f24, f25] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(max_acceleration);
  HELIGUARD_EXPECT_SAME_FIELD(min_separation);
  HELIGUARD_EXPECT_SAME_FIELD(reaction_time);
  EXPECT_EQ(actual.wcert_table, expected.wcert_table)
      << what << ".wcert_table (the runner sets it, from Scenario::wcert_table)";
  EXPECT_EQ(actual.widened_wcert_tables, expected.widened_wcert_tables)
      << what << ".widened_wcert_tables (the runner sets them, from Scenario::widened_wcert_tables)";
  EXPECT_EQ(actual.out_of_trim_tables, expected.out_of_trim_tables)
      << what << ".out_of_trim_tables (the runner sets them, from Scenario::out_of_trim_tables)";
  HELIGUARD_EXPECT_SAME_FIELD(wind_bound);
  HELIGUARD_EXPECT_SAME_FIELD(envelope_protection);
  HELIGUARD_EXPECT_SAME_FIELD(envelope_margin);
  HELIGUARD_EXPECT_SAME_FIELD(max_latency);
  HELIGUARD_EXPECT_SAME_FIELD(inflation);
  HELIGUARD_EXPECT_SAME_FIELD(speed_quantum);
  HELIGUARD_EXPECT_SAME_FIELD(compensate_drag);
  HELIGUARD_EXPECT_SAME_FIELD(track);
  HELIGUARD_EXPECT_SAME_FIELD(vertical);
  EXPECT_EQ(actual.avoid_set, expected.avoid_set) << what << ".avoid_set (no key sets it)";
  EXPECT_EQ(actual.maneuvering, expected.maneuvering) << what << ".maneuvering (no key sets it)";
  HELIGUARD_EXPECT_SAME_FIELD(maneuvering_for_unknown);
  HELIGUARD_EXPECT_SAME_FIELD(maneuvering_clear);
  HELIGUARD_EXPECT_SAME_FIELD(checked_exit);
  HELIGUARD_EXPECT_SAME_FIELD(widen_separation);
  HELIGUARD_EXPECT_SAME_FIELD(drag_limited_heading);
  HELIGUARD_EXPECT_SAME_FIELD(heading_margin);
  HELIGUARD_EXPECT_SAME_FIELD(return_margin);
  HELIGUARD_EXPECT_SAME_FIELD(risk_budget);
  HELIGUARD_EXPECT_SAME_FIELD(own_position_sigma);
}

void ExpectSame(const std::string& what, const HybridParams& actual, const HybridParams& expected, double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(quad);
  HELIGUARD_EXPECT_SAME_FIELD(control);
  HELIGUARD_EXPECT_SAME_FIELD(safety);
  HELIGUARD_EXPECT_SAME_FIELD(step);
  HELIGUARD_EXPECT_SAME_FIELD(gps_rate);
  HELIGUARD_EXPECT_SAME_FIELD(gps_sigma);
  HELIGUARD_EXPECT_SAME_FIELD(gps_correlation_time);
  HELIGUARD_EXPECT_SAME_FIELD(track_check_period);
  HELIGUARD_EXPECT_SAME_FIELD(telemetry_period);
  HELIGUARD_EXPECT_SAME_FIELD(seed);
  HELIGUARD_EXPECT_SAME_FIELD(record_steps);
}

void ExpectSame(const std::string& what, const dynamics::AdsbLinkParams& actual,
                const dynamics::AdsbLinkParams& expected, double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4, f5] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(report_rate);
  HELIGUARD_EXPECT_SAME_FIELD(latency);
  HELIGUARD_EXPECT_SAME_FIELD(drop_probability);
  HELIGUARD_EXPECT_SAME_FIELD(position_sigma);
  HELIGUARD_EXPECT_SAME_FIELD(first_report_time);
  HELIGUARD_EXPECT_SAME_FIELD(seed);
}

void ExpectSame(const std::string& what, const IntruderSpec& actual, const IntruderSpec& expected, double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4, f5] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(callsign);
  HELIGUARD_EXPECT_SAME_FIELD(address);
  HELIGUARD_EXPECT_SAME_FIELD(position_ned);
  HELIGUARD_EXPECT_SAME_FIELD(velocity_ned);
  HELIGUARD_EXPECT_SAME_FIELD(pressure_altitude);
  HELIGUARD_EXPECT_SAME_FIELD(emitter_category);
}

void ExpectSame(const std::string& what, const RecordedIntruderSpec& actual, const RecordedIntruderSpec& expected,
                double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4, f5] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(callsign);
  HELIGUARD_EXPECT_SAME_FIELD(address);
  HELIGUARD_EXPECT_SAME_FIELD(pressure_altitude);
  HELIGUARD_EXPECT_SAME_FIELD(emitter_category);
  EXPECT_EQ(actual.track.get(), expected.track.get()) << what << ".track";  // shared, so the same track
  ASSERT_EQ(actual.outliers.size(), expected.outliers.size()) << what << ".outliers";
  for (std::size_t i = 0; i < actual.outliers.size(); ++i) {
    EXPECT_EQ(actual.outliers[i].t, expected.outliers[i].t) << what << ".outliers[" << i << "]";
    EXPECT_EQ(actual.outliers[i].position_ned, expected.outliers[i].position_ned) << what << ".outliers[" << i << "]";
  }
}

// After the element overloads, which it must see (they are not found by argument lookup here).
template <typename T>
void ExpectSame(const std::string& what, const std::vector<T>& actual, const std::vector<T>& expected,
                double tolerance) {
  ASSERT_EQ(actual.size(), expected.size()) << what << ".size()";
  for (std::size_t i = 0; i < actual.size(); ++i) {
    ExpectSame(what + "[" + std::to_string(i) + "]", actual[i], expected[i], tolerance);
  }
}

void ExpectSame(const std::string& what, const TrafficSource& actual, const TrafficSource& expected,
                double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(file);
  HELIGUARD_EXPECT_SAME_FIELD(format);
  HELIGUARD_EXPECT_SAME_FIELD(reference);
  HELIGUARD_EXPECT_SAME_FIELD(start_time);
  HELIGUARD_EXPECT_SAME_FIELD(max_gap);
}

void ExpectSame(const std::string& what, const Scenario& actual, const Scenario& expected, double tolerance) {
  [[maybe_unused]] const auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14] = actual;
  HELIGUARD_EXPECT_SAME_FIELD(name);
  HELIGUARD_EXPECT_SAME_FIELD(start_ned);
  HELIGUARD_EXPECT_SAME_FIELD(start_velocity_ned);
  HELIGUARD_EXPECT_SAME_FIELD(waypoint_ned);
  HELIGUARD_EXPECT_SAME_FIELD(wind_ned);
  HELIGUARD_EXPECT_SAME_FIELD(duration);
  HELIGUARD_EXPECT_SAME_FIELD(hybrid);
  HELIGUARD_EXPECT_SAME_FIELD(link);
  HELIGUARD_EXPECT_SAME_FIELD(intruders);
  HELIGUARD_EXPECT_SAME_FIELD(recorded_intruders);
  HELIGUARD_EXPECT_SAME_FIELD(traffic);
  HELIGUARD_EXPECT_SAME_FIELD(wcert_table);
  HELIGUARD_EXPECT_SAME_FIELD(widened_wcert_tables);
  HELIGUARD_EXPECT_SAME_FIELD(out_of_trim_tables);
  HELIGUARD_EXPECT_SAME_FIELD(wind_bound);
}

#undef HELIGUARD_EXPECT_SAME_FIELD

void ExpectSameScenario(const Scenario& actual, const Scenario& expected, double tolerance = 0.0) {
  ExpectSame("scenario", actual, expected, tolerance);
}

void ExpectError(const std::string& toml, const std::string& expected) {
  try {
    ParseScenario(toml, "test.toml");
    ADD_FAILURE() << "accepted:\n" << toml;
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

// Every key the parser accepts, each set to a value unlike its default and unlike every other
// key's value, so that a key read but not stored (its field keeps the default) and a key stored
// into another field (that field loses its default, this one keeps it) both fail; every field
// without a key must keep Fig6Scenario()'s value. The values are exact in binary, so the
// comparison is exact.
TEST(ScenarioFileTest, EveryKeyIsStoredInItsOwnField) {
  const Scenario s = ParseScenario(R"(
name = "every key"
duration_s = 47.25

[mission]
start_ned_m = [3.5, -4.25, -6.75]
waypoint_ned_m = [611.5, -422.75, -88.25]
cruise_speed_mps = 23.75

[air]
wind_ned_mps = [2.125, -7.375, 0.625]

[sensors]
gps_sigma_m = 3.25
gps_rate_hz = 8.5
gps_correlation_time_s = 42.5
seed = 1234

[adsb]
rate_hz = 1.75
latency_s = 0.375
drop_probability = 0.125
position_sigma_m = 6.5
latency_mode = "add"
seed = 5678

[safety]
max_acceleration_mps2 = 11.5
min_separation_m = 27.5
wcert_s = 0.8125
max_latency_s = 1.625
inflation_m = 4.75
stale_after_s = 9.25
innovation_gate = 50.5
compensate_drag = true
wind_bound_mps = 9.375
envelope_protection = true
envelope_margin_mps = 2.25
vertical = true
vertical_threshold_m = 30.5
vertical_rate_margin_mps = 3.25
vertical_horizon_margin_s = 12.5
pressure_uncertainty_m = 250.5
wcert_table = "tables/wcert.json"

[traffic]
file = "recordings/heli.tlog"
format = "opensky"
reference_latitude_deg = 47.125
reference_longitude_deg = 8.5625
reference_height_m = 512.5
start_time_s = 1700000123.5
max_gap_s = 17.75

[[intruder]]
callsign = "GLIDER7"
address = 0x3C4D5E
position_ned_m = [-210.5, 330.25, -120.5]
velocity_ned_mps = [12.5, -31.25, 1.5]
pressure_altitude = true
emitter_category = 9

[[intruder]]
address = 0xABCDEF
position_ned_m = [905.5, -640.25, -150.5]
velocity_ned_mps = [-18.5, 22.25, -0.5]
)",
                                   "test.toml");

  Scenario expected = Fig6Scenario();
  expected.name = "every key";
  expected.duration = 47.25;
  expected.start_ned = {3.5, -4.25, -6.75};
  expected.waypoint_ned = {611.5, -422.75, -88.25};
  expected.hybrid.control.position.cruise_speed = 23.75;
  expected.wind_ned = {2.125, -7.375, 0.625};
  expected.hybrid.gps_sigma = 3.25;
  expected.hybrid.gps_rate = 8.5;
  expected.hybrid.gps_correlation_time = 42.5;
  expected.hybrid.seed = 1234;
  expected.link.report_rate = 1.75;
  expected.link.latency = 0.375;
  expected.link.drop_probability = 0.125;
  expected.link.position_sigma = 6.5;
  expected.hybrid.safety.track.latency_mode = safety::LatencyMode::kAddToReactionTime;
  expected.link.seed = 5678;
  expected.hybrid.safety.max_acceleration = 11.5;
  expected.hybrid.safety.min_separation = 27.5;
  expected.hybrid.safety.reaction_time = 0.8125;
  expected.hybrid.safety.max_latency = 1.625;
  expected.hybrid.safety.inflation = 4.75;
  expected.hybrid.safety.track.stale_after = 9.25;
  expected.hybrid.safety.track.innovation_gate = 50.5;
  expected.hybrid.safety.compensate_drag = true;
  expected.wind_bound = 9.375;
  expected.hybrid.safety.envelope_protection = true;
  expected.hybrid.safety.envelope_margin = 2.25;
  expected.hybrid.safety.vertical = {true, 30.5, 3.25, 12.5, 250.5};
  expected.wcert_table = "tables/wcert.json";  // relative to test.toml's (empty) directory
  expected.traffic.file = "recordings/heli.tlog";
  expected.traffic.format = "opensky";
  expected.traffic.reference = Eigen::Vector3d(47.125, 8.5625, 512.5);
  expected.traffic.start_time = 1700000123.5;
  expected.traffic.max_gap = 17.75;
  // The file's intruders replace Fig. 6's helicopter, in the file's order; the second one's
  // callsign is left out and becomes its address in hexadecimal.
  expected.intruders = {{"GLIDER7", 0x3C4D5E, {-210.5, 330.25, -120.5}, {12.5, -31.25, 1.5}, true, 9},
                        {"ABCDEF", 0xABCDEF, {905.5, -640.25, -150.5}, {-18.5, 22.25, -0.5}}};
  ExpectSameScenario(s, expected);
}

// The shipped file spells out the built-in default, every field of it. The parser starts from
// Fig6Scenario(), so this test alone cannot tell a key that is stored from one that is dropped
// (the default fills in either way): EveryKeyIsStoredInItsOwnField is what proves each key is
// stored. This one proves that the file's values are the paper's and that none of its keys lands
// in a field whose default differs.
TEST(ScenarioFileTest, ShippedFig6FileIsTheDefault) {
  const Scenario file = LoadScenario(std::string(HELIGUARD_SCENARIO_DIR) + "/fig6.toml");
  // The file writes the helicopter's velocity, 70/sqrt(2) m/s per axis, in 16 significant
  // digits, one ulp (7.1e-15 m/s) from the value Fig6Scenario() computes; every other value is
  // exact in both, and 1e-13 is far below any value a wrong key could put there.
  ExpectSameScenario(file, Fig6Scenario(), 1e-13);
  // The same from heliguard's configuration: the file spells out every choice of the paper's.
  ExpectSameScenario(LoadScenario(std::string(HELIGUARD_SCENARIO_DIR) + "/fig6.toml", HeliguardScenario("t.json")),
                     Fig6Scenario(), 1e-13);
}

// Heliguard's configuration is Fig. 6's mission with its own choices; a file that gives a fixed
// reaction time flies it instead of the base's table; the paper's configuration undoes them.
TEST(ScenarioFileTest, HeliguardsConfigurationIsTheProgramsBase) {
  const Scenario h = HeliguardScenario("tables/t.json");
  EXPECT_TRUE(h.hybrid.safety.compensate_drag);
  EXPECT_TRUE(h.hybrid.safety.envelope_protection);
  EXPECT_TRUE(h.hybrid.safety.vertical.enabled);
  EXPECT_TRUE(h.hybrid.safety.checked_exit);
  EXPECT_TRUE(h.hybrid.safety.widen_separation);
  EXPECT_EQ(h.wcert_table, "tables/t.json");
  EXPECT_EQ(h.waypoint_ned, Fig6Scenario().waypoint_ned);
  EXPECT_EQ(h.wind_ned, Fig6Scenario().wind_ned);
  const Scenario fixed = ParseScenario("[safety]\nwcert_s = 0.65\n", "t.toml", h);
  EXPECT_TRUE(fixed.wcert_table.empty());
  EXPECT_EQ(fixed.hybrid.safety.reaction_time, 0.65);
  EXPECT_TRUE(fixed.hybrid.safety.compensate_drag);
  EXPECT_EQ(ParseScenario("[mission]\ncruise_speed_mps = 20\n", "t.toml", h).wcert_table, "tables/t.json");
  EXPECT_TRUE(ParseScenario("[safety]\nwcert_table = \"\"\n", "t.toml", h).wcert_table.empty());
  Scenario paper = WithPapersConfiguration(h);
  paper.name = Fig6Scenario().name;
  paper.duration = Fig6Scenario().duration;
  ExpectSameScenario(paper, Fig6Scenario());
}

TEST(ScenarioFileTest, KeysLeftOutKeepTheDefaults) {
  ExpectSameScenario(ParseScenario("", "test.toml"), Fig6Scenario());
  Scenario expected = Fig6Scenario();
  expected.hybrid.safety.reaction_time = 0.65;
  ExpectSameScenario(ParseScenario("[safety]\nwcert_s = 0.65\n", "test.toml"), expected);
}

TEST(ScenarioFileTest, TheCampaignsManeuverAndGpsErrorCanBeChosen) {
  const Scenario s =
      ParseScenario("[safety]\ncompensate_drag = true\n[sensors]\ngps_correlation_time_s = 60\n", "t.toml");
  EXPECT_TRUE(s.hybrid.safety.compensate_drag);
  EXPECT_EQ(s.hybrid.gps_correlation_time, 60.0);
  EXPECT_FALSE(Fig6Scenario().hybrid.safety.compensate_drag);  // the paper's maneuver by default
  EXPECT_EQ(Fig6Scenario().hybrid.gps_correlation_time, 0.0);
}

TEST(ScenarioFileTest, WcertTablePathIsRelativeToTheScenarioFile) {
  const Scenario s = ParseScenario("[safety]\nwcert_table = \"tables/wcert_ri_drag.json\"\n", "cases/s.toml");
  EXPECT_EQ(s.wcert_table, "cases/tables/wcert_ri_drag.json");
  EXPECT_NEAR(s.WorstClosingSpeed(), 28.3 + 70.0, 1e-9);  // cruise + the Fig. 6 helicopter
}

// The widened sets' tables: relative to the file too; a file that sets its own reaction time
// or table drops the base's (they were for the base's table); not an array of strings: an error.
TEST(ScenarioFileTest, WidenedTablesAreTheFilesOrTheBases) {
  const Scenario s = ParseScenario(
      "[safety]\nwcert_table = \"t.json\"\nwidened_wcert_tables = [\"w/r28.json\", \"/abs/r44.json\"]\n",
      "cases/s.toml");
  EXPECT_EQ(s.widened_wcert_tables, (std::vector<std::string>{"cases/w/r28.json", "/abs/r44.json"}));
  const Scenario h = HeliguardScenario("tables/t.json", {"tables/r28.json"});
  EXPECT_EQ(ParseScenario("[mission]\ncruise_speed_mps = 20\n", "t.toml", h).widened_wcert_tables,
            h.widened_wcert_tables);
  EXPECT_TRUE(ParseScenario("[safety]\nwcert_s = 0.65\n", "t.toml", h).widened_wcert_tables.empty());
  EXPECT_TRUE(ParseScenario("[safety]\nwcert_table = \"u.json\"\n", "t.toml", h).widened_wcert_tables.empty());
  EXPECT_TRUE(WithPapersConfiguration(h).widened_wcert_tables.empty());
  for (const char* bad :
       {"[safety]\nwidened_wcert_tables = \"r28.json\"\n", "[safety]\nwidened_wcert_tables = [1]\n"}) {
    try {
      ParseScenario(bad, "t.toml");
      ADD_FAILURE() << bad;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("safety.widened_wcert_tables"), std::string::npos) << e.what();
    }
  }
  Scenario orphan = Fig6Scenario();
  orphan.widened_wcert_tables = {"r28.json"};
  EXPECT_THROW(orphan.Validate(), std::invalid_argument);
}

// The out-of-trim tables: as the widened ones (relative to the file, dropped with the base's
// table, an error without a table).
TEST(ScenarioFileTest, OutOfTrimTablesAreTheFilesOrTheBases) {
  const Scenario s = ParseScenario(
      "[safety]\nwcert_table = \"t.json\"\nout_of_trim_wcert_tables = [\"o/a4.json\", \"/abs/a8.json\"]\n",
      "cases/s.toml");
  EXPECT_EQ(s.out_of_trim_tables, (std::vector<std::string>{"cases/o/a4.json", "/abs/a8.json"}));
  const Scenario h = HeliguardScenario("tables/t.json", {}, {"tables/a4.json"});
  EXPECT_EQ(ParseScenario("[mission]\ncruise_speed_mps = 20\n", "t.toml", h).out_of_trim_tables,
            h.out_of_trim_tables);
  EXPECT_TRUE(ParseScenario("[safety]\nwcert_s = 0.65\n", "t.toml", h).out_of_trim_tables.empty());
  EXPECT_TRUE(ParseScenario("[safety]\nwcert_table = \"u.json\"\n", "t.toml", h).out_of_trim_tables.empty());
  EXPECT_TRUE(WithPapersConfiguration(h).out_of_trim_tables.empty());
  ExpectError("[safety]\nout_of_trim_wcert_tables = \"a4.json\"\n", "safety.out_of_trim_wcert_tables");
  Scenario orphan = Fig6Scenario();
  orphan.out_of_trim_tables = {"a4.json"};
  EXPECT_THROW(orphan.Validate(), std::invalid_argument);
}

TEST(ScenarioFileTest, TrafficTable) {
  const Scenario s = ParseScenario(
      "[traffic]\nfile = \"rec/heli.tlog\"\nformat = \"mavlink\"\nreference_latitude_deg = 48.5\n"
      "reference_longitude_deg = 11.25\nreference_height_m = 450.0\nstart_time_s = 1700000010.0\nmax_gap_s = 12.0\n",
      "cases/s.toml");
  EXPECT_EQ(s.traffic.file, "cases/rec/heli.tlog");  // relative to the scenario file
  EXPECT_EQ(s.traffic.format, "mavlink");
  ASSERT_TRUE(s.traffic.reference);
  EXPECT_EQ(*s.traffic.reference, Eigen::Vector3d(48.5, 11.25, 450.0));
  EXPECT_EQ(s.traffic.start_time, 1700000010.0);
  EXPECT_EQ(s.traffic.max_gap, 12.0);
  const Scenario none = ParseScenario("", "s.toml");
  EXPECT_TRUE(none.traffic.file.empty());
  EXPECT_FALSE(none.traffic.reference || none.traffic.start_time);
  ExpectError("[traffic]\nformat = \"asterix\"\n", "traffic.format");
  ExpectError("[traffic]\nreference_latitude_deg = 48.0\n", "all three");
  ExpectError("[traffic]\nreference_latitude_deg = 91.0\n", "traffic.reference_latitude_deg");
  ExpectError("[traffic]\nmax_gap_s = 0.0\n", "traffic.max_gap_s");
  ExpectError("[traffic]\nfiles = \"x\"\n", "traffic.files");
}

TEST(ScenarioFileTest, ShippedRecordedHelicopterScenario) {
  const Scenario s = LoadScenario(std::string(HELIGUARD_SCENARIO_DIR) + "/recorded_helicopter.toml");
  EXPECT_NE(s.traffic.file.find("heli_turn.tlog"), std::string::npos);
  EXPECT_TRUE(s.traffic.reference);
}

TEST(ScenarioFileTest, AMissingCallsignIsTheAddressInHexadecimal) {
  const Scenario s = ParseScenario(
      "[[intruder]]\naddress = 0xC0FFEE\nposition_ned_m = [0, 0, 0]\nvelocity_ned_mps = [1, 0, 0]\n"
      "[[intruder]]\naddress = 0x00002A\ncallsign = \"N42\"\nposition_ned_m = [9, 0, 0]\nvelocity_ned_mps = [1, 0, "
      "0]\n",
      "s.toml");
  ASSERT_EQ(s.intruders.size(), 2u);
  EXPECT_EQ(s.intruders[0].callsign, "C0FFEE");
  EXPECT_EQ(s.intruders[1].callsign, "N42");
}

TEST(ScenarioFileTest, LatencyModeLeftOutKeepsTheDefaultsMode) {
  // Without adsb.latency_mode the Fig. 6 default's mode stays (and "add" then checks the latency).
  EXPECT_EQ(ParseScenario("[adsb]\nlatency_s = 1.5\n", "s.toml").hybrid.safety.track.latency_mode,
            Fig6Scenario().hybrid.safety.track.latency_mode);
}

TEST(ScenarioFileTest, BadInputNamesTheKey) {
  ExpectError("[safety]\nwcert_s = -1\n", "key 'safety.wcert_s' = -1 is out of range: must be in [0, 60]");
  ExpectError("[safety]\ninnovation_gate = 0\n",
              "key 'safety.innovation_gate' = 0 is out of range: must be in (0, 1e+09]");
  ExpectError("[safety]\nwcert = 1\n", "key 'safety.wcert' is not a known scenario key");
  ExpectError("durration_s = 3\n", "key 'durration_s' is not a known scenario key");
  ExpectError("[air]\nwind_ned_mps = [1, 2]\n", "key 'air.wind_ned_mps' must be an array of 3 numbers");
  ExpectError("[adsb]\nlatency_mode = \"late\"\n", "key 'adsb.latency_mode'");
  ExpectError("[adsb]\ndrop_probability = 1.5\n", "key 'adsb.drop_probability' = 1.5");
  const std::string heli = "position_ned_m = [0, 0, 0]\nvelocity_ned_mps = [1, 0, 0]\n";
  ExpectError("[[intruder]]\naddress = 0x1000000\n" + heli, "intruder[0].address");
  ExpectError("[[intruder]]\naddress = 1\nspeed = 3\n" + heli, "intruder[0].speed' is not a known intruder key");
  ExpectError("[[intruder]]\n" + heli, "key 'intruder[0].address' is required");
  ExpectError("[[intruder]]\naddress = 7\n" + heli + "[[intruder]]\naddress = 7\n" + heli, "its own ICAO address");
  ExpectError("[[intruder]]\naddress = true\n" + heli, "intruder[0].address");
  ExpectError("[sensors]\nseed = 3.0\n", "key 'sensors.seed' must be an integer");
  // The newcomer's case: both keys named, with their values.
  ExpectError("[adsb]\nlatency_s = 3\nlatency_mode = \"add\"\n[safety]\nmax_latency_s = 1\n",
              "key 'adsb.latency_s' = 3 s is above safety.max_latency_s = 1 s");
  ExpectError("[safety\nwcert_s = 1\n", "test.toml:1:");
  ExpectError("[mission]\ncruise_speed_mps = \"fast\"\n", "key 'mission.cruise_speed_mps' must be a number");
  ExpectError("[safety]\ncompensate_drag = 1\n", "key 'safety.compensate_drag' must be true or false");
  ExpectError("[sensors]\ngps_correlation_time_s = -1\n", "key 'sensors.gps_correlation_time_s' = -1");
  EXPECT_THROW(LoadScenario("no/such/file.toml"), ScenarioError);
}

}  // namespace
}  // namespace heliguard::sim
