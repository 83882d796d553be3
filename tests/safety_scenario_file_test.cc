// Scenario files: the shipped Fig. 6 file equals the built-in default; every bad key, value or
// syntax is rejected with its name.
#include <heliguard/safety/scenario_file.h>

#include <gtest/gtest.h>

#include <string>

namespace heliguard::safety {
namespace {

void ExpectError(const std::string& toml, const std::string& expected) {
  try {
    ParseScenario(toml, "test.toml");
    ADD_FAILURE() << "accepted:\n" << toml;
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(ScenarioFileTest, ShippedFig6FileIsTheDefault) {
  const Scenario file = LoadScenario(std::string(HELIGUARD_SCENARIO_DIR) + "/fig6.toml");
  const Scenario built_in = Fig6Scenario();
  EXPECT_EQ(file.name, built_in.name);
  EXPECT_EQ(file.waypoint_ned, built_in.waypoint_ned);
  EXPECT_EQ(file.wind_ned, built_in.wind_ned);
  EXPECT_EQ(file.hybrid.safety.reaction_time, built_in.hybrid.safety.reaction_time);
  EXPECT_EQ(file.hybrid.safety.max_acceleration, built_in.hybrid.safety.max_acceleration);
  EXPECT_EQ(file.link.latency, built_in.link.latency);
  EXPECT_EQ(file.link.seed, built_in.link.seed);
  ASSERT_EQ(file.intruders.size(), 1u);
  EXPECT_EQ(file.intruders[0].address, built_in.intruders[0].address);
  EXPECT_LT((file.intruders[0].velocity_ned - built_in.intruders[0].velocity_ned).norm(), 1e-12);
}

TEST(ScenarioFileTest, KeysLeftOutKeepTheDefaults) {
  const Scenario s = ParseScenario("[safety]\nwcert_s = 0.65\n", "test.toml");
  EXPECT_EQ(s.hybrid.safety.reaction_time, 0.65);
  EXPECT_EQ(s.waypoint_ned, Fig6Scenario().waypoint_ned);
}

TEST(ScenarioFileTest, TheCampaignsManeuverAndGpsErrorCanBeChosen) {
  const Scenario s = ParseScenario("[safety]\ncompensate_drag = true\n[sensors]\ngps_correlation_time_s = 60\n", "t.toml");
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

TEST(ScenarioFileTest, BadInputNamesTheKey) {
  ExpectError("[safety]\nwcert_s = -1\n", "key 'safety.wcert_s' = -1 is out of range: must be in [0, 60]");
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
  ExpectError("[adsb]\nlatency_s = 3\nlatency_mode = \"add\"\n[safety]\nmax_latency_s = 2\n", "max_latency");
  ExpectError("[safety\nwcert_s = 1\n", "test.toml:1:");
  ExpectError("[mission]\ncruise_speed_mps = \"fast\"\n", "key 'mission.cruise_speed_mps' must be a number");
  ExpectError("[safety]\ncompensate_drag = 1\n", "key 'safety.compensate_drag' must be true or false");
  ExpectError("[sensors]\ngps_correlation_time_s = -1\n", "key 'sensors.gps_correlation_time_s' = -1");
  EXPECT_THROW(LoadScenario("no/such/file.toml"), ScenarioError);
}

}  // namespace
}  // namespace heliguard::safety
