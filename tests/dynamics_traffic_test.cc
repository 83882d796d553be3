// Intruders, wind, GPS noise and the ADS-B link.
#include <heliguard/dynamics/adsb_link.h>
#include <heliguard/dynamics/intruder.h>
#include <heliguard/dynamics/sensors.h>
#include <heliguard/dynamics/wind.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace heliguard::dynamics {
namespace {

TEST(IntruderTest, ConstantHeadingAndSpeed) {
  const auto heli = ConstantVelocityIntruder::FromHeading({1000, 0, -100}, std::numbers::pi / 2, 70.0);
  const IntruderState s = heli.StateAt(10.0);
  EXPECT_NEAR(s.velocity_ned[0], 0.0, 1e-12);
  EXPECT_NEAR(s.velocity_ned[1], 70.0, 1e-12);
  EXPECT_NEAR(s.position_ned[1], 700.0, 1e-9);
  EXPECT_NEAR(s.position_ned[2], -100.0, 1e-12);
  EXPECT_THROW(ConstantVelocityIntruder::FromHeading({0, 0, 0}, 0.0, -1.0), std::invalid_argument);
}

TEST(IntruderTest, RecordedTrackGaps) {
  // 0-1 s, a 9 s gap, an isolated sample at 10 s, another gap, 20-21 s.
  const RecordedTrack track({{0.0, {0, 0, 0}}, {1.0, {5, 0, 0}}, {10.0, {0, 90, 0}}, {20.0, {0, 0, 0}}, {21.0, {0, 7, 0}}},
                            5.0);
  EXPECT_FALSE(track.Covers(5.0));
  EXPECT_EQ(track.StateAt(1.0).velocity_ned, Eigen::Vector3d(5, 0, 0));    // before the gap
  EXPECT_EQ(track.StateAt(10.0).velocity_ned, Eigen::Vector3d::Zero());     // isolated
  EXPECT_EQ(track.StateAt(10.0).position_ned, Eigen::Vector3d(0, 90, 0));
  EXPECT_EQ(track.StateAt(20.0).velocity_ned, Eigen::Vector3d(0, 7, 0));    // after the gap
  EXPECT_THROW(RecordedTrack({{0.0, {0, 0, 0}}, {1.0, {1, 0, 0}}}, 0.0), std::invalid_argument);
}

TEST(IntruderTest, RecordedTrackInterpolatesLinearly) {
  const RecordedTrack track({{0.0, {0, 0, -100}}, {2.0, {100, 0, -100}}, {4.0, {100, 50, -110}}});
  const IntruderState mid = track.StateAt(1.0);
  EXPECT_NEAR(mid.position_ned[0], 50.0, 1e-12);
  EXPECT_NEAR(mid.velocity_ned[0], 50.0, 1e-12);
  const IntruderState at_sample = track.StateAt(2.0);  // later segment's slope
  EXPECT_NEAR(at_sample.position_ned[0], 100.0, 1e-12);
  EXPECT_NEAR(at_sample.velocity_ned[1], 25.0, 1e-12);
  EXPECT_NEAR(at_sample.velocity_ned[2], -5.0, 1e-12);
  EXPECT_NEAR(track.StateAt(4.0).position_ned[1], 50.0, 1e-12);
  EXPECT_FALSE(track.Covers(4.5));
  EXPECT_THROW(track.StateAt(4.5), std::out_of_range);
  EXPECT_THROW(track.StateAt(-0.1), std::out_of_range);
}

TEST(IntruderTest, BadTracksAreRejectedWithTheSampleIndex) {
  EXPECT_THROW(RecordedTrack({{0.0, {0, 0, 0}}}), std::invalid_argument);
  try {
    RecordedTrack({{0.0, {0, 0, 0}}, {1.0, {1, 0, 0}}, {1.0, {2, 0, 0}}});
    FAIL() << "repeated time accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RecordedTrack({{0.0, {0, 0, 0}}, {1.0, {NAN, 0, 0}}}), std::invalid_argument);
}

TEST(WindTest, ConstantAndGust) {
  const ConstantWind calm({-10, -10, 0});
  EXPECT_EQ(calm.VelocityAt(3.0, {1, 2, 3}), Eigen::Vector3d(-10, -10, 0));
  const DiscreteGustWind gust({-10, 0, 0}, {0, 6, 0}, 5.0, 2.0);
  EXPECT_EQ(gust.VelocityAt(4.0, {}), Eigen::Vector3d(-10, 0, 0));
  EXPECT_NEAR(gust.VelocityAt(6.0, {})[1], 6.0, 1e-12);  // peak halfway
  EXPECT_NEAR(gust.VelocityAt(5.5, {})[1], 3.0, 1e-12);
  EXPECT_EQ(gust.VelocityAt(7.0, {}), Eigen::Vector3d(-10, 0, 0));
  EXPECT_THROW(DiscreteGustWind({}, {}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(ConstantWind({INFINITY, 0, 0}), std::invalid_argument);
}

TEST(GpsSensorTest, SameSeedSameNoise) {
  GpsSensor a(5.0, 42), b(5.0, 42), c(5.0, 43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d p{10.0 * i, -3.0, -100.0};
    const Eigen::Vector3d ma = a.Measure(p), mb = b.Measure(p), mc = c.Measure(p);
    EXPECT_EQ(ma, mb);
    differs = differs || ma != mc;
    EXPECT_EQ(ma[2], p[2]);  // vertical untouched
  }
  EXPECT_TRUE(differs);
}

// N = 20000 samples per axis: the sample mean has standard error 5 / sqrt(N) = 0.035 m, the
// sample standard deviation about 5 / sqrt(2N) = 0.025 m. Bounds at 5 standard errors (the
// seed is fixed, so this is deterministic; the bound says the generator is right, not lucky).
TEST(GpsSensorTest, NoiseHasTheStatedSigma) {
  GpsSensor gps(5.0, 7);
  constexpr int kN = 20000;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero(), sum_sq = Eigen::Vector2d::Zero();
  for (int i = 0; i < kN; ++i) {
    const Eigen::Vector2d e = gps.Measure(Eigen::Vector3d::Zero()).head<2>();
    sum += e;
    sum_sq += e.cwiseAbs2();
  }
  const Eigen::Vector2d mean = sum / kN;
  const Eigen::Vector2d sigma = (sum_sq / kN - mean.cwiseAbs2()).cwiseSqrt();
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(mean[k], 0.0, 5 * 0.035);
    EXPECT_NEAR(sigma[k], 5.0, 5 * 0.025);
  }
  EXPECT_THROW(GpsSensor(-1.0), std::invalid_argument);
}

TEST(AdsbLinkTest, ReportsArriveAtTheRateAfterTheLatency) {
  const auto heli = ConstantVelocityIntruder::FromHeading({2000, 0, -100}, std::numbers::pi, 70.0);
  AdsbLinkParams params;  // 2 Hz, 2 s, no drops, 5 m noise
  AdsbLink link(params, {0xAB4549, "N825V"});
  std::vector<AdsbReport> got;
  EXPECT_EQ(link.Poll(1.99, heli, got), 0);  // nothing before the first latency has passed
  link.Poll(10.0, heli, got);
  ASSERT_EQ(got.size(), 17u);  // applicability 0, 0.5, ..., 8.0
  for (std::size_t k = 0; k < got.size(); ++k) {
    const AdsbReport& r = got[k];
    EXPECT_DOUBLE_EQ(r.time_of_applicability, 0.5 * k);
    EXPECT_DOUBLE_EQ(r.latency(), 2.0);
    EXPECT_EQ(r.address, 0xAB4549u);
    EXPECT_STREQ(r.callsign.data(), "N825V");
    const IntruderState truth = heli.StateAt(r.time_of_applicability);
    EXPECT_LT((r.position_ned - truth.position_ned).norm(), 30.0);  // 6 sigma of 5 m noise
    EXPECT_EQ(r.position_ned[2], truth.position_ned[2]);
    EXPECT_EQ(r.velocity_ned, truth.velocity_ned);
  }
  link.Poll(10.2, heli, got);
  EXPECT_EQ(got.size(), 17u);  // the next (8.5 s) arrives at 10.5 s
  EXPECT_THROW(link.Poll(5.0, heli, got), std::invalid_argument);
}

TEST(AdsbLinkTest, ZeroLatencyAndDrops) {
  const auto heli = ConstantVelocityIntruder::FromHeading({0, 0, -100}, 0.0, 50.0);
  AdsbLinkParams params;
  params.latency = 0.0;
  params.drop_probability = 0.3;
  AdsbLink link(params, {1, "HELI1"});
  std::vector<AdsbReport> got;
  link.Poll(5000.0, heli, got);
  // 10001 reports sent; the drop count is binomial with sd sqrt(n p (1-p)) = 46: allow 5 sd.
  EXPECT_EQ(link.sent(), 10001);
  EXPECT_EQ(static_cast<long>(got.size()) + link.dropped(), link.sent());
  EXPECT_NEAR(static_cast<double>(link.dropped()) / link.sent(), 0.3, 5 * 46.0 / 10001);
  for (const AdsbReport& r : got) EXPECT_EQ(r.latency(), 0.0);
}

TEST(AdsbLinkTest, SameSeedSameReportsHoweverPolled) {
  const auto heli = ConstantVelocityIntruder::FromHeading({0, 0, -100}, 1.0, 60.0);
  AdsbLinkParams params;
  params.drop_probability = 0.2;
  params.seed = 99;
  AdsbLink once(params, {7, ""}), often(params, {7, ""});
  std::vector<AdsbReport> a, b;
  once.Poll(60.0, heli, a);
  for (double t = 0.0; t <= 60.0; t += 0.01) often.Poll(t, heli, b);
  often.Poll(60.0, heli, b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position_ned, b[i].position_ned);
    EXPECT_EQ(a[i].time_of_applicability, b[i].time_of_applicability);
  }
}

TEST(AdsbLinkTest, NoReportWhereTheTrackIsUnknown) {
  const RecordedTrack track({{10.0, {0, 0, -100}}, {20.0, {700, 0, -100}}});
  AdsbLinkParams params;
  params.latency = 0.5;
  AdsbLink link(params, {3, "REC"});
  std::vector<AdsbReport> got;
  link.Poll(40.0, track, got);
  ASSERT_EQ(got.size(), 21u);  // 10.0, 10.5, ..., 20.0
  EXPECT_DOUBLE_EQ(got.front().time_of_applicability, 10.0);
  EXPECT_DOUBLE_EQ(got.back().time_of_applicability, 20.0);
}

TEST(AdsbLinkTest, BadParametersAndIdentityNameThemselves) {
  AdsbLinkParams params;
  params.drop_probability = 1.5;
  try {
    AdsbLink link(params, {1, "X"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("AdsbLinkParams.drop_probability = 1.5"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(AdsbLink({}, {0x1000000, "X"}), std::invalid_argument);
  EXPECT_THROW(AdsbLink({}, {1, "NINECHARS"}), std::invalid_argument);
  AdsbLinkParams slow;
  slow.report_rate = 0.0;
  EXPECT_THROW(AdsbLink(slow, {1, "X"}), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::dynamics
