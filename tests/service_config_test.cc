// The service's configuration file: the shipped one parses into heliguard's configuration on
// the vehicle's table; keys are checked, unknown ones refused, and each error names its key.
#include <heliguard/service/config.h>

#include <gtest/gtest.h>

#include <string>

namespace heliguard::service {
namespace {

const std::string kShipped = HELIGUARD_SERVICE_DIR "/daa.toml";
// A key misspelt (checked_exit), beside a fixed reaction time that needs no table file.
const std::string kUnknownKey = "[safety]\nwcert_s = 0.3\ncheckedexit = 1\n";

// The message of the ConfigError that parsing `text` throws ("" if it does not).
std::string ErrorOf(const std::string& text) {
  try {
    ParseConfig(text, "test.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ServiceConfigTest, TheShippedFileIsHeliguardsConfigurationOnTheVehiclesTable) {
  const live::ServiceParams p = LoadConfig(kShipped);
  const safety::SafetyParams& s = p.daa.safety;
  EXPECT_EQ(s.track.latency_mode, safety::LatencyMode::kAddToReactionTime);
  EXPECT_TRUE(s.compensate_drag);
  EXPECT_TRUE(s.checked_exit);
  EXPECT_TRUE(s.widen_separation);
  EXPECT_TRUE(s.drag_limited_heading);
  EXPECT_TRUE(s.vertical.enabled);
  ASSERT_TRUE(s.wcert_table);
  EXPECT_EQ(s.widened_wcert_tables.size(), 5u);  // r_min + rho of 28 to 44 m
  ASSERT_EQ(s.out_of_trim_tables.size(), 8u);  // starts at 0.5 to 24 m/s^2
  EXPECT_EQ(s.out_of_trim_tables.front()->start_acceleration, 0.5);
  EXPECT_EQ(p.ownship.acceleration_window, 0.2);
  ASSERT_TRUE(p.daa.waypoint);
  EXPECT_DOUBLE_EQ(p.daa.waypoint->latitude_deg, 48.3545);
  ASSERT_TRUE(p.gdl90_listen);
  EXPECT_EQ(p.gdl90_listen->port, 4000);
  EXPECT_EQ(p.mavlink_listen.port, 14550);
  EXPECT_EQ(p.autopilot, live::Endpoint::Loopback(14555));
}

TEST(ServiceConfigTest, TheWireLoopsFileIsFig6sMission) {
  const live::ServiceParams p = LoadConfig(HELIGUARD_SERVICE_DIR "/daa_wire_loop.toml");
  EXPECT_FALSE(p.gdl90_listen);
  EXPECT_EQ(p.mavlink_listen, live::Endpoint::Loopback(14550));
  ASSERT_TRUE(p.ownship.reference);
  EXPECT_EQ(p.daa.gps_sigma, 0.0);
  // Fig. 6's waypoint, (500, 500, -100) m from the reference.
  const Eigen::Vector3d w = traffic::LocalNed(*p.ownship.reference).ToNed(*p.daa.waypoint);
  EXPECT_NEAR(w.x(), 500.0, 0.02);
  EXPECT_NEAR(w.y(), 500.0, 0.02);
  EXPECT_NEAR(w.z(), -100.0, 0.02);
}

TEST(ServiceConfigTest, KeysLeftOutKeepTheDefaults) {
  const live::ServiceParams p = ParseConfig("[safety]\nwcert_s = 0.3\nchecked_exit = false\n", "test.toml");
  const live::ServiceParams d = DefaultServiceParams();
  EXPECT_EQ(p.daa.safety.reaction_time, 0.3);
  EXPECT_FALSE(p.daa.safety.checked_exit);
  EXPECT_EQ(p.tick_period, d.tick_period);
  EXPECT_EQ(p.output.setpoint_period, d.output.setpoint_period);
  EXPECT_EQ(p.ownship.stale_after, d.ownship.stale_after);
  EXPECT_FALSE(p.own_address);
  EXPECT_FALSE(p.link.system_id);
}

TEST(ServiceConfigTest, EachErrorNamesItsKey) {
  const std::string fixed = "[safety]\nwcert_s = 0.3\nchecked_exit = false\n";
  EXPECT_NE(ErrorOf(kUnknownKey).find("'safety.checkedexit' is not a known service configuration key"),
            std::string::npos)
      << ErrorOf(kUnknownKey);
  EXPECT_NE(ErrorOf("[safety]\nchecked_exit = false\n").find("safety.wcert_table' is required"), std::string::npos);
  EXPECT_NE(ErrorOf("[safety]\nwcert_s = 0.3\nwcert_table = \"t.json\"\n").find("both given"), std::string::npos);
  EXPECT_NE(ErrorOf("[safety]\nwcert_table = \"missing.json\"\n").find("'safety.wcert_table' cannot be used"),
            std::string::npos);
  EXPECT_NE(ErrorOf(fixed + "out_of_trim_wcert_tables = [\"a.json\"]\n")
                .find("'safety.out_of_trim_wcert_tables' needs safety.wcert_table"),
            std::string::npos);
  EXPECT_NE(ErrorOf(fixed + "[ownship]\nacceleration_window_s = 0.0\n").find("'ownship.acceleration_window_s'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(fixed + "[inputs]\nmavlink_listen = \"1.2.3:99\"\n").find("'inputs.mavlink_listen'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(fixed + "[inputs]\nown_address = 0x1000000\n").find("'inputs.own_address'"), std::string::npos);
  EXPECT_NE(ErrorOf(fixed + "[outputs]\nsetpoint_period_s = 0.6\n").find("'outputs.setpoint_period_s' = 0.6"),
            std::string::npos);
  EXPECT_NE(ErrorOf(fixed + "[mission]\nwaypoint_latitude_deg = 48.0\n").find("mission.waypoint_*"),
            std::string::npos);
  // With the checked exit (the default) the waypoint is required.
  EXPECT_NE(ErrorOf("[safety]\nwcert_s = 0.3\n").find("waypoint is required"), std::string::npos)
      << ErrorOf("[safety]\nwcert_s = 0.3\n");
  EXPECT_NE(ErrorOf("[safety\n").find("test.toml:1:"), std::string::npos) << ErrorOf("[safety\n");
  // "" turns the GDL90 input off.
  EXPECT_FALSE(ParseConfig(fixed + "[inputs]\ngdl90_listen = \"\"\n", "test.toml").gdl90_listen);
}

TEST(ServiceConfigTest, AFileThatCannotBeReadIsNamed) {
  try {
    LoadConfig("no/such/daa.toml");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/daa.toml: cannot be read"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace heliguard::service
