// Recorded traffic replayed over loopback UDP: the plan's datagrams decode to the records (GDL90
// with its Heartbeats, MAVLink ADSB_VEHICLE), in time order from the earliest, and the replay sends
// none early; a stop ends it; bad records and speeds are named.
#include <heliguard/live/replay.h>

#include <heliguard/traffic/gdl90.h>
#include <heliguard/traffic/mavlink_autopilot.h>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace heliguard::live {
namespace {

using namespace std::chrono_literals;

// Two aircraft, reports every 0.5 s from UNIX time 1.7e9, given out of time order, with one
// report lacking a time and a GDL90 Ownship Report.
std::vector<traffic::TrafficRecord> Records() {
  std::vector<traffic::TrafficRecord> records;
  for (int k = 5; k >= 0; --k) {
    for (std::uint32_t address : {0xA00001u, 0xA00002u}) {
      traffic::TrafficRecord r;
      r.time_s = 1.7e9 + 0.5 * k;
      r.address = address;
      r.latitude_deg = 48.35 + 1e-4 * k;
      r.longitude_deg = 11.78 + (address & 0xF) * 1e-3;
      r.altitude_m = 300.0;
      r.ground_speed_mps = 40.0;
      r.track_deg = 90.0;
      r.emitter_category = 7;
      records.push_back(r);
    }
  }
  traffic::TrafficRecord untimed = records.front();
  untimed.time_s.reset();
  records.push_back(untimed);
  traffic::TrafficRecord own = records.front();
  own.ownship = true;
  own.address = 0xC0FFEE;
  records.push_back(own);
  return records;
}

TEST(ReplayTest, GdlNinetyDatagramsCarryTheReportsInTimeOrderWithTheirHeartbeats) {
  const ReplayPlan plan = PlanReplay(Records(), ReplayWire::kGdl90);
  EXPECT_EQ(plan.without_time, 1);
  EXPECT_EQ(plan.ownship, 0);
  ASSERT_EQ(plan.datagrams.size(), 13u);  // 12 traffic reports and the Ownship Report
  long heartbeats = 0, reports = 0;
  double last = -1.0;
  for (const ReplayDatagram& d : plan.datagrams) {
    EXPECT_GE(d.at, last);
    last = d.at;
    traffic::gdl90::DatagramReader reader(d.bytes);
    traffic::SkipCounts skipped;
    while (const auto m = reader.Next(skipped)) {
      traffic::SkipReason reason{};
      if ((*m)[0] == traffic::gdl90::kHeartbeat) {
        ASSERT_TRUE(traffic::gdl90::DecodeHeartbeat(*m, reason));
        ++heartbeats;
      } else {
        const auto r = traffic::gdl90::DecodeTraffic(*m, reason);
        ASSERT_TRUE(r);
        // 24-bit semicircles: one step is 180 / 2^23 = 2.1e-5 deg.
        EXPECT_NEAR(r->latitude_deg, 48.35 + 1e-4 * (d.at / 0.5), 180.0 / (1 << 23));
        ++reports;
      }
    }
    EXPECT_EQ(skipped.total(), 0);
  }
  EXPECT_EQ(reports, 13);
  EXPECT_EQ(heartbeats, 3);  // one for each whole second the reports span (0, 1, 2 s after 1.7e9)
  EXPECT_EQ(plan.datagrams.front().at, 0.0);
  EXPECT_EQ(plan.datagrams.back().at, 2.5);
}

TEST(ReplayTest, MavlinkDatagramsAreOneAdsbVehicleEachAndLeaveTheOwnshipOut) {
  const ReplayPlan plan = PlanReplay(Records(), ReplayWire::kMavlink);
  EXPECT_EQ(plan.ownship, 1);
  ASSERT_EQ(plan.datagrams.size(), 12u);
  for (std::size_t i = 0; i < plan.datagrams.size(); ++i) {
    traffic::mavlink::DatagramReader reader(plan.datagrams[i].bytes);
    traffic::SkipCounts skipped;
    const auto f = reader.Next(skipped);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->id, traffic::mavlink::kAdsbVehicleId);
    EXPECT_EQ(f->header.sequence, static_cast<std::uint8_t>(i));
    traffic::SkipReason reason{};
    const auto v = traffic::mavlink::DecodeAdsbVehicle(f->payload, reason);
    ASSERT_TRUE(v);
    EXPECT_EQ(v->hor_velocity_cms, 4000);
    EXPECT_EQ(v->heading_cdeg, 9000);
  }
}

TEST(ReplayTest, NothingIsSentEarlyAndEverythingArrives) {
  ReplayPlan plan = PlanReplay(Records(), ReplayWire::kMavlink);
  UdpSocket out = UdpSocket::Bind(Endpoint::Loopback(0));
  UdpSocket in = UdpSocket::Bind(Endpoint::Loopback(0));
  const auto start = std::chrono::steady_clock::now();
  const ReplayResult r = Replay(plan, out, in.local(), 25.0);  // 2.5 s of traffic in 0.1 s
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(r.sent, 12);
  EXPECT_EQ(r.failed, 0);
  EXPECT_FALSE(r.stopped);
  EXPECT_GE(took, 100ms);  // the last datagram is due 2.5 / 25 s after the start, and never sent early
  std::array<std::uint8_t, 300> buffer{};
  int got = 0;
  while (in.Receive(buffer)) ++got;
  EXPECT_EQ(got, 12);
}

TEST(ReplayTest, AStopEndsTheReplayAndBadInputIsNamed) {
  const ReplayPlan plan = PlanReplay(Records(), ReplayWire::kGdl90);
  UdpSocket out = UdpSocket::Bind(Endpoint::Loopback(0));
  UdpSocket in = UdpSocket::Bind(Endpoint::Loopback(0));
  std::atomic<bool> stop{true};
  const ReplayResult r = Replay(plan, out, in.local(), 1.0, &stop);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.sent, 0);
  EXPECT_THROW(Replay(plan, out, in.local(), 0.0), std::invalid_argument);

  std::vector<traffic::TrafficRecord> records = Records();
  records[3].ground_speed_mps = 1e4;  // 10 km/s: beyond ADSB_VEHICLE's 16 bits of cm/s
  try {
    PlanReplay(records, ReplayWire::kMavlink);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("record 3 (address A00002)"), std::string::npos) << what;
    EXPECT_NE(what.find("ground_speed_mps"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace heliguard::live
