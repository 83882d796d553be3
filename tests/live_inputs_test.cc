// The service's inputs: datagrams to traffic reports in the ownship's frame, ownship fixes and
// autopilot heartbeats, the rest counted by reason; a flood over loopback where every valid
// report is used, the rest counted, and dispatching allocates nothing.
#include <heliguard/live/inputs.h>

#include <heliguard/live/udp.h>
#include <heliguard/traffic/gdl90.h>
#include <heliguard/traffic/mavlink_autopilot.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "support/allocation_counter.h"

namespace heliguard::live {
namespace {

namespace mav = traffic::mavlink;
namespace gdl = traffic::gdl90;
using namespace std::chrono_literals;

struct Collect final : TrafficSink {
  std::vector<dynamics::AdsbReport> reports;
  long count = 0;
  bool keep = true;
  void OnReport(const dynamics::AdsbReport& r) override {
    ++count;
    if (keep) reports.push_back(r);
  }
};

std::vector<std::uint8_t> Bytes(const mav::FrameBytes& f, std::size_t n) { return {f.begin(), f.begin() + n}; }

std::vector<std::uint8_t> OwnFix() {
  mav::GlobalPositionInt g;
  g.time_boot_ms = 100;
  g.lat_e7 = 483537000;
  g.lon_e7 = 117861000;
  g.alt_mm = 550000;
  mav::FrameBytes f;
  return Bytes(f, mav::Encode(g, {0, 1, 1}, f));
}

gdl::TrafficReport Heli(std::uint32_t address, double north_deg) {
  gdl::TrafficReport t;
  t.address = address;
  t.latitude_deg = 48.3537 + north_deg;
  t.longitude_deg = 11.7861;
  t.pressure_altitude_ft = 1900.0;
  t.misc = 0x09;  // airborne, true track
  t.nic = 8;
  t.nacp = 8;
  t.horizontal_velocity_kt = 100.0;
  t.vertical_velocity_fpm = 0.0;
  t.track_deg = 180.0;
  t.emitter_category = 7;
  t.callsign = "HELI1";
  return t;
}

TEST(InputDispatcherTest, TrafficWaitsForTheOwnshipThenComesInItsFrame) {
  OwnshipTracker own{OwnshipParams{}};
  AutopilotLink link{AutopilotLinkParams{}};
  Collect sink;
  InputDispatcher in(own, link, sink, 0xC0FFEE);
  const std::vector<std::uint8_t> heli = gdl::Frame(gdl::EncodeTraffic(Heli(0xA00001, 0.01)));
  in.OnGdl90(heli, 1.0);
  EXPECT_EQ(in.counts().before_ownship, 1);
  in.OnMavlink(OwnFix(), 1.1);
  EXPECT_EQ(in.counts().ownship_fixes, 1);
  in.OnGdl90(heli, 1.2);
  ASSERT_EQ(sink.reports.size(), 1u);
  const dynamics::AdsbReport& r = sink.reports[0];
  EXPECT_EQ(r.address, 0xA00001u);
  EXPECT_STREQ(r.callsign.data(), "HELI1");
  EXPECT_EQ(r.time_of_receipt, 1.2);
  EXPECT_EQ(r.time_of_applicability, 1.2);
  EXPECT_NEAR(r.position_ned.x(), 1112.07, 2.5);  // 0.01 deg north (24-bit semicircles: 2.4 m steps)
  EXPECT_NEAR(r.velocity_ned.x(), -100.0 * 1852.0 / 3600.0, 0.01);  // 100 kt due south
  EXPECT_TRUE(r.pressure_altitude);
  EXPECT_EQ(r.emitter_category, 7);
  // The ownship's own transponder heard back is not traffic; a report without a track is left out.
  in.OnGdl90(gdl::Frame(gdl::EncodeTraffic(Heli(0xC0FFEE, 0.0))), 1.3);
  gdl::TrafficReport no_track = Heli(0xA00002, 0.02);
  no_track.horizontal_velocity_kt.reset();
  in.OnGdl90(gdl::Frame(gdl::EncodeTraffic(no_track)), 1.4);
  EXPECT_EQ(in.counts().own_address, 1);
  EXPECT_EQ(in.counts().without_velocity, 1);
  EXPECT_EQ(in.counts().reports, 1);
}

TEST(InputDispatcherTest, AutopilotMessagesReachTheTrackerAndTheLink) {
  OwnshipTracker own{OwnshipParams{}};
  AutopilotLink link{AutopilotLinkParams{}};
  Collect sink;
  InputDispatcher in(own, link, sink);
  mav::Heartbeat h;
  h.type = mav::kTypeQuadrotor;
  h.autopilot = 3;  // MAV_AUTOPILOT_ARDUPILOTMEGA
  mav::FrameBytes f;
  std::vector<std::uint8_t> d = Bytes(f, mav::Encode(h, {0, 1, 1}, f));
  const std::vector<std::uint8_t> fix = OwnFix();
  d.insert(d.end(), fix.begin(), fix.end());
  mav::Attitude a;
  a.yaw = 1.0F;
  const std::vector<std::uint8_t> att = Bytes(f, mav::Encode(a, {0, 1, 1}, f));
  d.insert(d.end(), att.begin(), att.end());
  mav::Collision c;  // verified, but not read by the service
  const std::vector<std::uint8_t> col = Bytes(f, mav::Encode(c, {0, 1, 1}, f));
  d.insert(d.end(), col.begin(), col.end());
  in.OnMavlink(d, 2.0);  // one datagram, four frames
  EXPECT_TRUE(link.alive(2.0));
  ASSERT_TRUE(own.At(2.0));
  EXPECT_EQ(own.At(2.0)->attitude->z(), 1.0);
  EXPECT_EQ(in.counts().autopilot_heartbeats, 1);
  EXPECT_EQ(in.counts().other_messages, 1);
  EXPECT_EQ(in.counts().skipped.total(), 0);
  // ADSB_VEHICLE forwarded by the autopilot is traffic.
  mav::AdsbVehicle v = mav::FromRecord(gdl::ToRecord(Heli(0xA00003, -0.01)));
  in.OnMavlink(Bytes(f, mav::Encode(v, f)), 2.1);
  ASSERT_EQ(sink.reports.size(), 1u);
  EXPECT_NEAR(sink.reports[0].position_ned.x(), -1112.07, 2.5);
  EXPECT_TRUE(sink.reports[0].pressure_altitude);  // GDL90's pressure altitude, sent as altitude_type 0
}

// 30,000 datagrams over loopback in bursts of 100: a third valid GDL90 traffic, a third random
// bytes, a third valid frames cut short. Every valid report is passed on, everything else is
// counted, and the dispatch allocates nothing. Seeded: random bytes never hold a frame whose
// CRC passes here (the count below would show it).
TEST(InputDispatcherTest, AFloodOfGoodBadAndCutDatagramsIsSortedWithoutAllocating) {
  OwnshipTracker own{OwnshipParams{}};
  AutopilotLink link{AutopilotLinkParams{}};
  Collect sink;
  sink.keep = false;
  InputDispatcher in(own, link, sink);
  in.OnMavlink(OwnFix(), 0.0);
  UdpSocket out = UdpSocket::Bind(Endpoint::Loopback(0));
  UdpSocket rx = UdpSocket::Bind(Endpoint::Loopback(0));
  std::mt19937 rng(18);
  std::vector<std::vector<std::uint8_t>> datagrams;
  long valid = 0;
  for (int i = 0; i < 30000; ++i) {
    const auto address = 0xA00000u + static_cast<std::uint32_t>(i % 50);
    std::vector<std::uint8_t> good = gdl::Frame(gdl::EncodeTraffic(Heli(address, 0.01)));
    if (i % 3 == 0) {
      datagrams.push_back(good);
      ++valid;
    } else if (i % 3 == 1) {
      std::vector<std::uint8_t> noise(1 + rng() % 120);
      for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
      datagrams.push_back(noise);
    } else {
      good.resize(1 + rng() % (good.size() - 2));  // cut before its closing flag
      datagrams.push_back(good);
    }
  }
  std::array<std::uint8_t, 2048> buffer{};
  long received = 0;
  const std::size_t before = heliguard::testing::AllocationCount();
  for (std::size_t burst = 0; burst < datagrams.size(); burst += 100) {
    for (std::size_t i = burst; i < burst + 100; ++i) ASSERT_TRUE(out.SendTo(datagrams[i], rx.local()));
    for (int got = 0; got < 100;) {
      std::array<UdpSocket*, 1> sockets{&rx};
      std::array<bool, 1> ready{};
      ASSERT_EQ(WaitReadable(sockets, 1000ms, ready), 1);
      while (const std::optional<UdpSocket::Received> r = rx.Receive(buffer)) {
        in.OnGdl90(std::span(buffer).first(r->size), 1.0);
        ++got;
        ++received;
      }
    }
  }
  EXPECT_EQ(heliguard::testing::AllocationCount() - before, 0u);
  EXPECT_EQ(received, 30000);
  EXPECT_EQ(sink.count, valid);
  EXPECT_EQ(in.counts().reports, valid);
  EXPECT_EQ(in.counts().gdl90_datagrams, 30000);
  // Every bad datagram, and only those, holds no frame whose CRC verifies; their broken frames are
  // counted by reason (random bytes mostly hold no flag at all, so no frame to count).
  EXPECT_EQ(in.counts().datagrams_without_frame, 30000 - valid);
  EXPECT_GT(in.counts().skipped[traffic::SkipReason::kTruncated], 10000 - 10000 / 50);
  EXPECT_GT(in.counts().skipped[traffic::SkipReason::kBadCrc], 0);
  for (int reason = 0; reason < static_cast<int>(traffic::SkipReason::kCount); ++reason) {
    const auto r = static_cast<traffic::SkipReason>(reason);
    RecordProperty(std::string("skipped_") + traffic::SkipReasonName(r), std::to_string(in.counts().skipped[r]));
  }
  RecordProperty("datagrams_without_frame", std::to_string(in.counts().datagrams_without_frame));
}

}  // namespace
}  // namespace heliguard::live
