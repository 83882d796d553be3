// The autopilot's link from its HEARTBEATs: who it is, armed or not, lost after its silence;
// ground stations, companions and other systems are not taken for it.
#include <heliguard/live/autopilot_link.h>

#include <gtest/gtest.h>

#include <stdexcept>

namespace heliguard::live {
namespace {

namespace mav = traffic::mavlink;

mav::Heartbeat Autopilot(bool armed) {
  mav::Heartbeat h;
  h.type = mav::kTypeQuadrotor;
  h.autopilot = 12;  // MAV_AUTOPILOT_PX4
  h.base_mode = armed ? 0x80 | 0x01 : 0x01;
  return h;
}

TEST(AutopilotLinkTest, TheFirstAutopilotHeardIsTheOneAndItsSilenceLosesTheLink) {
  AutopilotLink link{AutopilotLinkParams{}};
  EXPECT_FALSE(link.alive(0.0));
  EXPECT_FALSE(link.system_id());
  mav::Heartbeat gcs;
  gcs.type = 6;  // MAV_TYPE_GCS
  gcs.autopilot = mav::kAutopilotInvalid;
  EXPECT_FALSE(link.OnHeartbeat({0, 255, 190}, gcs, 0.5));
  EXPECT_FALSE(link.OnHeartbeat({0, 1, mav::kComponentOnboardComputer}, mav::Heartbeat{}, 0.6));  // a companion
  ASSERT_TRUE(link.OnHeartbeat({0, 1, 1}, Autopilot(false), 1.0));
  EXPECT_EQ(link.system_id(), 1);
  EXPECT_EQ(link.component_id(), 1);
  EXPECT_FALSE(link.armed());
  EXPECT_TRUE(link.alive(4.0));
  EXPECT_FALSE(link.alive(4.01));  // lost_after (3 s) without its heartbeat
  EXPECT_FALSE(link.alive(0.9));   // before it
  // Another vehicle's autopilot on the same network is not this one's.
  EXPECT_FALSE(link.OnHeartbeat({0, 2, 1}, Autopilot(true), 4.5));
  EXPECT_FALSE(link.alive(4.5));
  ASSERT_TRUE(link.OnHeartbeat({1, 1, 1}, Autopilot(true), 5.0));
  EXPECT_TRUE(link.alive(5.0));
  EXPECT_TRUE(link.armed());
  EXPECT_EQ(link.heartbeats(), 2);
}

TEST(AutopilotLinkTest, AConfiguredSystemIsTheOnlyOneHeard) {
  AutopilotLinkParams p;
  p.system_id = 7;
  AutopilotLink link{p};
  EXPECT_FALSE(link.OnHeartbeat({0, 1, 1}, Autopilot(true), 0.0));
  EXPECT_TRUE(link.OnHeartbeat({0, 7, 1}, Autopilot(true), 0.1));
  EXPECT_EQ(link.system_id(), 7);
  p.lost_after = -1.0;
  EXPECT_THROW(AutopilotLink{p}, std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::live
