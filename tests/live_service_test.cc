// The service's loop over loopback UDP: malformed datagrams counted and dropped without an
// allocation while it keeps deciding; the autopilot's heartbeat lost (said in the log, decisions
// go on); a clean stop on SIGINT with the log flushed. Bounded in count and time, loopback only.
#include <heliguard/live/service.h>

#include <heliguard/traffic/mavlink_autopilot.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "support/allocation_counter.h"

namespace heliguard::live {
namespace {

namespace mav = traffic::mavlink;

ServiceParams LoopbackParams(const Endpoint& autopilot) {
  ServiceParams p;
  p.daa.safety.track.latency_mode = safety::LatencyMode::kAddToReactionTime;
  p.gdl90_listen = Endpoint::Loopback(0);
  p.mavlink_listen = Endpoint::Loopback(0);
  p.autopilot = autopilot;
  p.status_period = 0.1;
  return p;
}

std::vector<std::uint8_t> Frame(const mav::FrameBytes& f, std::size_t n) { return {f.begin(), f.begin() + n}; }

std::vector<std::uint8_t> AutopilotHeartbeat() {
  mav::Heartbeat h;
  h.type = mav::kTypeQuadrotor;
  h.autopilot = 12;  // MAV_AUTOPILOT_PX4
  mav::FrameBytes f;
  return Frame(f, mav::Encode(h, {0, 1, 1}, f));
}

std::vector<std::uint8_t> OwnFix(std::uint32_t boot_ms) {
  mav::GlobalPositionInt g;
  g.time_boot_ms = boot_ms;
  g.lat_e7 = 483537000;
  g.lon_e7 = 117861000;
  g.alt_mm = 550000;
  mav::FrameBytes f;
  return Frame(f, mav::Encode(g, {0, 1, 1}, f));
}

// The log's text so far (the FILE is a tmpfile).
std::string Text(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) s.append(buffer, n);
  std::fseek(f, 0, SEEK_END);
  return s;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  for (std::size_t at = 0, end; (end = text.find('\n', at)) != std::string::npos; at = end + 1) {
    lines.push_back(text.substr(at, end - at));
  }
  return lines;
}

class ServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    log_ = std::tmpfile();
    ASSERT_NE(log_, nullptr);
  }
  void TearDown() override {
    if (log_) std::fclose(log_);
  }
  void Send(const Endpoint& to, const std::vector<std::uint8_t>& bytes) {
    ASSERT_TRUE(sender_.SendTo(bytes, Endpoint::Loopback(to.port)));
  }
  UdpSocket autopilot_ = UdpSocket::Bind(Endpoint::Loopback(0));
  UdpSocket sender_ = UdpSocket::Bind(Endpoint::Loopback(0));
  std::FILE* log_ = nullptr;
  std::atomic<bool> never_{false};
};

TEST_F(ServiceTest, MalformedDatagramsAreCountedAndDroppedWithoutAnAllocationWhileItKeepsDeciding) {
  Service service(LoopbackParams(autopilot_.local()), log_);
  // Warm-up: the first fix makes the ownship's frame (which allocates once), the log's buffer.
  Send(service.mavlink_local(), AutopilotHeartbeat());
  Send(service.mavlink_local(), OwnFix(1));
  service.Run(never_, 0.15);
  ASSERT_EQ(service.inputs().ownship_fixes, 1);
  const long decisions = service.counts().decisions;
  // 600 datagrams, random bytes, cut-short frames and valid fixes, a third each, to both ports,
  // in batches of 60 (well within the sockets' buffers) each taken by a 30 ms run.
  std::mt19937 rng(17);
  std::vector<std::vector<std::uint8_t>> junk;
  long valid_to_mavlink = 0;
  for (int i = 0; i < 600; ++i) {
    std::vector<std::uint8_t> d;
    if (i % 3 == 0) {
      d.resize(1 + rng() % 300);
      for (std::uint8_t& b : d) b = static_cast<std::uint8_t>(rng());
    } else {
      d = OwnFix(1000 + static_cast<std::uint32_t>(i));
      if (i % 3 == 1) d.resize(1 + rng() % (d.size() - 1));
      if (i % 3 == 2 && i % 2 == 0) ++valid_to_mavlink;
    }
    junk.push_back(std::move(d));
  }
  const std::size_t before = heliguard::testing::AllocationCount();
  for (std::size_t batch = 0; batch < junk.size(); batch += 60) {
    for (std::size_t i = batch; i < batch + 60; ++i) {
      Send(i % 2 == 0 ? service.mavlink_local() : service.gdl90_local(), junk[i]);
    }
    service.Run(never_, 0.03);
  }
  const std::size_t allocations = heliguard::testing::AllocationCount() - before;
  EXPECT_EQ(allocations, 0u) << "the loop allocated while taking datagrams and deciding";
  const InputCounts& in = service.inputs();
  EXPECT_EQ(in.mavlink_datagrams + in.gdl90_datagrams, 2 + 600);
  // Each valid fix sent to the MAVLink port is taken (their times increase); on the GDL90 port
  // a MAVLink frame is no GDL90 frame, and a cut-short frame or noise verifies nowhere.
  EXPECT_EQ(in.ownship_fixes, 1 + valid_to_mavlink);
  EXPECT_GT(in.datagrams_without_frame, 0);
  EXPECT_GT(service.counts().decisions, decisions + 5) << "the loop stopped deciding under the flood";
}

TEST_F(ServiceTest, TheAutopilotsHeartbeatLostIsSaidAndDecisionsGoOn) {
  ServiceParams p = LoopbackParams(autopilot_.local());
  p.link.lost_after = 0.3;
  p.ownship.stale_after = 5.0;
  Service service(p, log_);
  Send(service.mavlink_local(), AutopilotHeartbeat());
  Send(service.mavlink_local(), OwnFix(1));
  service.Run(never_, 0.15);
  EXPECT_TRUE(service.autopilot_link().alive(service.Now()));
  const long decisions = service.counts().decisions;
  service.Run(never_, 0.5);
  EXPECT_FALSE(service.autopilot_link().alive(service.Now()));
  EXPECT_EQ(service.counts().autopilot_losses, 1);
  EXPECT_GT(service.counts().decisions, decisions + 10);
  const std::string text = Text(log_);
  const std::size_t heard = text.find("\"event\":\"autopilot_heard\"");
  const std::size_t lost = text.find("\"event\":\"autopilot_lost\"");
  ASSERT_NE(heard, std::string::npos) << text;
  ASSERT_NE(lost, std::string::npos) << text;
  EXPECT_LT(heard, lost);
  // And the status lines say it too.
  EXPECT_NE(text.find("\"autopilot\":false,\"ownship\":true"), std::string::npos) << text;
}

std::atomic<bool> stop_on_signal{false};
extern "C" void StopOnSignal(int /*signal*/) { stop_on_signal.store(true); }

TEST_F(ServiceTest, SigintStopsItWithTheLogFlushed) {
  Service service(LoopbackParams(autopilot_.local()), log_);
  using Handler = void (*)(int);
  const Handler previous = std::signal(SIGINT, StopOnSignal);
  stop_on_signal.store(false);
  std::thread raiser([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::raise(SIGINT);
  });
  const auto start = std::chrono::steady_clock::now();
  // Bounded: were the signal not to stop it, the run would end after 10 s and fail below.
  service.Run(stop_on_signal, 10.0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  raiser.join();
  std::signal(SIGINT, previous);
  EXPECT_LT(took, 2.0) << "SIGINT did not stop the loop";
  const std::vector<std::string> lines = Lines(Text(log_));
  ASSERT_GE(lines.size(), 3u);
  EXPECT_NE(lines.front().find("\"event\":\"started\""), std::string::npos) << lines.front();
  EXPECT_NE(lines[lines.size() - 2].find("\"event\":\"status\""), std::string::npos) << lines[lines.size() - 2];
  EXPECT_NE(lines.back().find("\"event\":\"stopped\""), std::string::npos) << lines.back();
}

TEST(ServiceParamsTest, OutOfRangeFieldsAreNamed) {
  ServiceParams p = LoopbackParams(Endpoint::Loopback(14555));
  EXPECT_NO_THROW(p.Validate());
  p.tick_period = 0.0;
  try {
    p.Validate();
    ADD_FAILURE() << "tick_period 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tick_period"), std::string::npos) << e.what();
  }
  p = LoopbackParams(Endpoint::Loopback(14555));
  p.gdl90_listen = Endpoint::Loopback(4000);
  p.mavlink_listen = Endpoint::Loopback(4000);
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = LoopbackParams(Endpoint::Loopback(0));
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = LoopbackParams(Endpoint::Loopback(14555));
  p.max_datagrams_per_wake = 0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

TEST(LatencyRingTest, QuantilesOfItsSamplesAreNearestRank) {
  LatencyRing ring;
  EXPECT_EQ(NearestRankQuantile(ring.Values(), 0.5), 0.0);
  for (int i = 100; i >= 1; --i) ring.Add(i * 1e-3);
  EXPECT_DOUBLE_EQ(NearestRankQuantile(ring.Values(), 0.5), 0.050);
  EXPECT_DOUBLE_EQ(NearestRankQuantile(ring.Values(), 0.99), 0.099);
  EXPECT_DOUBLE_EQ(NearestRankQuantile(ring.Values(), 1.0), 0.100);
  EXPECT_DOUBLE_EQ(NearestRankQuantile(ring.Values(), 0.0), 0.001);
  // The ring keeps the newest kCapacity samples.
  for (std::size_t i = 0; i < LatencyRing::kCapacity; ++i) ring.Add(1.0);
  EXPECT_EQ(ring.size(), LatencyRing::kCapacity);
  EXPECT_DOUBLE_EQ(NearestRankQuantile(ring.Values(), 0.0), 1.0);
}

}  // namespace
}  // namespace heliguard::live
