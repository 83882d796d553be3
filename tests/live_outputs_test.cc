// The service's messages to the autopilot over loopback: its HEARTBEAT at 1 Hz (critical while
// alerting), a COLLISION per threat at its period and at once on a change, the acceleration
// setpoint at its rate to the autopilot the link names, and none while that link is lost.
#include <heliguard/live/outputs.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <stdexcept>
#include <vector>

namespace heliguard::live {
namespace {

namespace mav = traffic::mavlink;
using namespace std::chrono_literals;

struct Heard {
  std::vector<mav::Heartbeat> heartbeats;
  std::vector<mav::Collision> collisions;
  std::vector<mav::SetPositionTargetLocalNed> setpoints;
  std::vector<std::uint8_t> sequences;
};

// Everything waiting on `rx`, decoded (each datagram one frame).
Heard Drain(UdpSocket& rx) {
  Heard h;
  std::array<std::uint8_t, 300> buffer{};
  std::array<UdpSocket*, 1> sockets{&rx};
  std::array<bool, 1> ready{};
  while (WaitReadable(sockets, 20ms, ready) > 0) {
    while (const auto r = rx.Receive(buffer)) {
      mav::DatagramReader reader{std::span<const std::uint8_t>(buffer.data(), r->size)};
      traffic::SkipCounts skipped;
      while (const auto f = reader.Next(skipped)) {
        traffic::SkipReason reason{};
        h.sequences.push_back(f->header.sequence);
        EXPECT_EQ(f->header.component_id, mav::kComponentOnboardComputer);
        if (f->id == mav::kHeartbeatId) h.heartbeats.push_back(*mav::DecodeHeartbeat(f->payload, reason));
        if (f->id == mav::kCollisionId) h.collisions.push_back(*mav::DecodeCollision(f->payload, reason));
        if (f->id == mav::kSetPositionTargetLocalNedId) {
          h.setpoints.push_back(*mav::DecodeSetPositionTargetLocalNed(f->payload, reason));
        }
      }
      EXPECT_EQ(skipped.total(), 0);
    }
  }
  return h;
}

AutopilotLink AliveLink(double at) {
  AutopilotLink link{AutopilotLinkParams{}};
  mav::Heartbeat h;
  h.type = mav::kTypeQuadrotor;
  h.autopilot = 12;
  link.OnHeartbeat({0, 4, 1}, h, at);
  return link;
}

TEST(AutopilotOutputTest, HeartbeatsAndCollisionsComeAtTheirPeriodsAndChangesAtOnce) {
  UdpSocket out = UdpSocket::Bind(Endpoint::Loopback(0));
  UdpSocket rx = UdpSocket::Bind(Endpoint::Loopback(0));
  AutopilotOutput o(OutputParams{}, out, rx.local());
  const AutopilotLink link = AliveLink(0.0);
  Threat a;
  a.address = 0xA00001;
  a.time_to_closest_approach = 12.5;
  a.horizontal_miss = 8.0;
  a.level = mav::ThreatLevel::kLow;
  for (int k = 0; k <= 25; ++k) {  // 0 .. 2.5 s in 0.1 s steps
    const double t = 0.1 * k;
    if (k == 5) a.level = mav::ThreatLevel::kHigh;  // reported at once, not at 1.0 s
    o.Update(t, std::span(&a, 1), std::nullopt, k >= 20, link, static_cast<std::uint32_t>(100 * k));
  }
  const Heard h = Drain(rx);
  ASSERT_EQ(h.heartbeats.size(), 3u);  // at 0, 1 and 2 s
  EXPECT_EQ(h.heartbeats[0].system_status, mav::kStateActive);
  EXPECT_EQ(h.heartbeats[2].system_status, mav::kStateCritical);  // alerting from 2.0 s
  EXPECT_EQ(h.heartbeats[0].type, mav::kTypeOnboardController);
  // COLLISIONs at 0 (low), 0.5 (high: a change), 1.5 and 2.5 (the period, from 0.5).
  ASSERT_EQ(h.collisions.size(), 4u);
  EXPECT_EQ(h.collisions[0].threat_level, mav::ThreatLevel::kLow);
  EXPECT_EQ(h.collisions[1].threat_level, mav::ThreatLevel::kHigh);
  EXPECT_EQ(h.collisions[1].id, 0xA00001u);
  EXPECT_EQ(h.collisions[1].time_to_minimum_delta, 12.5F);
  EXPECT_EQ(h.setpoints.size(), 0u);
  // One sequence counter for the link, in the order sent.
  for (std::size_t i = 1; i < h.sequences.size(); ++i) {
    EXPECT_EQ(h.sequences[i], static_cast<std::uint8_t>(h.sequences[i - 1] + 1));
  }
  EXPECT_EQ(o.counts().collisions, 4);
}

TEST(AutopilotOutputTest, SetpointsGoAtTheirRateToTheAutopilotAndNotWhenItIsLost) {
  UdpSocket out = UdpSocket::Bind(Endpoint::Loopback(0));
  UdpSocket rx = UdpSocket::Bind(Endpoint::Loopback(0));
  AutopilotOutput o(OutputParams{}, out, rx.local());
  const AutopilotLink link = AliveLink(0.0);
  const Eigen::Vector3d a(-7.5, 3.25, 0.0);
  for (int k = 0; k < 20; ++k) o.Update(0.01 * k, {}, a, false, link, 0);  // 0 .. 0.19 s at 100 Hz
  Heard h = Drain(rx);
  ASSERT_EQ(h.setpoints.size(), 4u);  // at 0, 0.05, 0.10, 0.15 s (20 Hz)
  EXPECT_EQ(h.setpoints[0].afx, -7.5F);
  EXPECT_EQ(h.setpoints[0].afy, 3.25F);
  EXPECT_EQ(h.setpoints[0].type_mask, mav::kAccelerationOnly);
  EXPECT_EQ(h.setpoints[0].target_system, 4);
  EXPECT_EQ(h.setpoints[0].target_component, 1);
  // The link's last heartbeat was at 0 s: from 3 s on it is lost, and nothing is commanded.
  for (int k = 0; k < 10; ++k) o.Update(3.5 + 0.05 * k, {}, a, true, link, 0);
  h = Drain(rx);
  EXPECT_EQ(h.setpoints.size(), 0u);
  EXPECT_EQ(o.counts().setpoints_withheld, 10);
  EXPECT_EQ(o.counts().setpoints, 4);
}

TEST(AutopilotOutputTest, ThreatsBeyondCapacityAreCountedAndBadPeriodsNamed) {
  UdpSocket out = UdpSocket::Bind(Endpoint::Loopback(0));
  UdpSocket rx = UdpSocket::Bind(Endpoint::Loopback(0));
  AutopilotOutput o(OutputParams{}, out, rx.local());
  std::vector<Threat> many(AutopilotOutput::kMaxThreats + 1);
  for (std::size_t i = 0; i < many.size(); ++i) many[i].address = 0xB00000u + static_cast<std::uint32_t>(i);
  o.Update(0.0, many, std::nullopt, false, AliveLink(0.0), 0);
  EXPECT_EQ(o.counts().collisions, static_cast<long>(AutopilotOutput::kMaxThreats));
  EXPECT_EQ(o.counts().threats_over_capacity, 1);
  OutputParams p;
  p.setpoint_period = 0.0;
  try {
    AutopilotOutput bad(p, out, rx.local());
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("setpoint_period"), std::string::npos);
  }
}

}  // namespace
}  // namespace heliguard::live
