// The safety controller's guarded-set upkeep (rebuilds put off while the intruder is far, kept
// during the maneuver that avoids it) and the ownship's correlated GPS error.
#include <heliguard/safety/hybrid_controller.h>
#include <heliguard/safety/safety_controller.h>

#include <gtest/gtest.h>

#include <cmath>

namespace heliguard::safety {
namespace {

dynamics::AdsbReport Report(double t, const Eigen::Vector2d& position, const Eigen::Vector2d& velocity) {
  dynamics::AdsbReport r;
  r.address = 0xA00001;
  r.time_of_applicability = r.time_of_receipt = t;
  r.position_ned << position, -100.0;
  r.velocity_ned << velocity, 0.0;
  return r;
}

// A helicopter 3 km north, closing at 50 m/s on a hovering ownship: far beyond the set's reach
// (Extent(50) plus what 0.5 s of closing takes), so its set is put off; once it is near,
// Maintain() builds it, and the margin it reads is positive there (no guard crosses at the
// build). The eager overload builds at once.
TEST(SafetyControllerTest, AFarIntrudersSetIsBuiltWhenItComesNear) {
  SafetyParams p;
  SafetyController far(p);
  const Eigen::Vector2d own(0.0, 0.0), still(0.0, 0.0), heli_v(-50.0, 0.0);
  far.OnReport(Report(0.0, {3000.0, 0.0}, heli_v), own, still, 0.5);
  ASSERT_EQ(far.track_count(), 1u);
  EXPECT_EQ(far.guarded_set(0), nullptr);
  EXPECT_GT(far.Margin(0.0, own, still), 0.0);
  const double extent = far.Extent(50.0);
  EXPECT_GT(extent, 50.0 * std::sqrt(2.0 * 20.0 / 14.0));
  // Coasting (no report) to where the range is just inside the put-off threshold.
  const double threshold = extent + (50.0 + 20.0 * 0.5) * 0.5 + 50.0;
  const double t_near = (3000.0 - threshold + 1.0) / 50.0;
  far.Maintain(t_near - 1.0, own, still, 0.5);
  EXPECT_EQ(far.guarded_set(0), nullptr);
  far.Maintain(t_near, own, still, 0.5);
  ASSERT_NE(far.guarded_set(0), nullptr);
  EXPECT_GT(far.Margin(t_near, own, still), 0.0);

  SafetyController eager(p);
  eager.OnReport(Report(0.0, {3000.0, 0.0}, heli_v), still);
  EXPECT_NE(eager.guarded_set(0), nullptr);
}

// While frozen (a maneuver avoids it), the set stays for the speed it had, whatever the reports
// say; Refresh() brings it to the current speed.
TEST(SafetyControllerTest, AFrozenSetWaitsForRefresh) {
  SafetyController s{SafetyParams{}};
  const Eigen::Vector2d own(0.0, 0.0);
  s.OnReport(Report(0.0, {200.0, 0.0}, {-50.0, 0.0}), own, {0.0, 0.0}, 0.5);
  ASSERT_NE(s.guarded_set(0), nullptr);
  const reach::GuardedSet* before = s.guarded_set(0);
  s.Freeze(0xA00001);
  s.OnReport(Report(0.5, {175.0, 0.0}, {-50.0, 0.0}), own, {10.0, 0.0}, 0.5);  // 60 m/s now
  EXPECT_EQ(s.guarded_set(0), before);
  s.Freeze(-1);
  s.Refresh({10.0, 0.0});
  EXPECT_NE(s.guarded_set(0), before);
}

// The ownship's GPS error with a correlation time: a first-order Gauss-Markov process at the
// fix rate, of standard deviation gps_sigma. Hovering for 400 s at 5 Hz with tau = 1 s (2,000
// fixes, about 200 correlation times): the lag-one correlation is exp(-0.2 s / 1 s) = 0.819
// (its estimate's standard error is about sqrt((1 - phi^2) / n) = 0.013), the variance sigma^2
// within 20 % (about 2 standard errors of a variance from ~200 independent stretches). White
// (tau = 0), the lag-one correlation is 0 within 4 / sqrt(2000) = 0.09.
TEST(SafetyControllerTest, TheGpsErrorIsGaussMarkovWithItsSigma) {
  for (double tau : {1.0, 0.0}) {
    HybridParams p;
    p.gps_sigma = 3.0;
    p.gps_correlation_time = tau;
    p.seed = 7;
    p.record_steps = false;
    HybridController hc(p, {0.0, 0.0, -50.0});
    hc.Start(dynamics::RestState({0.0, 0.0, -50.0}));
    std::vector<double> e;
    for (int k = 1; k <= 2000; ++k) {
      hc.AdvanceTo(0.2 * k + 0.1);  // between fixes: the error of fix k
      e.push_back(hc.simulator().state().discrete[HybridController::kGpsError]);
    }
    double mean = 0.0;
    for (double v : e) mean += v / e.size();
    double var = 0.0, cov = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) {
      var += (e[i] - mean) * (e[i] - mean) / e.size();
      if (i > 0) cov += (e[i] - mean) * (e[i - 1] - mean) / (e.size() - 1);
    }
    SCOPED_TRACE(tau);
    if (tau > 0.0) {
      EXPECT_NEAR(cov / var, std::exp(-0.2 / tau), 0.05);
      EXPECT_NEAR(var, 9.0, 0.2 * 9.0);
    } else {
      EXPECT_NEAR(cov / var, 0.0, 0.09);
      EXPECT_NEAR(var, 9.0, 0.15 * 9.0);
    }
  }
}

}  // namespace
}  // namespace heliguard::safety
