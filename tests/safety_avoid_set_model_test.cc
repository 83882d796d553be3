// An avoid-set shape of the user's plugs in through reach::AvoidSetModel: the guarded set is
// built from its boundary, the safety controller decides with its heading and puts rebuilds off
// by its extent, and the campaign's far-range test grows with its top.
#include <heliguard/reach/guarded_set.h>
#include <heliguard/safety/safety_controller.h>
#include <heliguard/sim/encounter_runner.h>

#include <gtest/gtest.h>

#include <cmath>

namespace heliguard::safety {
namespace {

// A deliberately simple shape: the square |x|, |y| < half (m) at every speed, whose heading is
// always `heading` and whose extent is the square's half-diagonal.
class SquareSet final : public reach::AvoidSetModel {
 public:
  SquareSet(double a, double r, double half, double heading) : a_(a), r_(r), half_(half), heading_(heading) {}
  double max_acceleration() const override { return a_; }
  double min_separation() const override { return r_; }
  std::vector<Eigen::Vector2d> CircumscribedBoundary(double, double lift, int) const override {
    return {{half_, -half_}, {half_, half_ + lift}, {-half_, half_ + lift}, {-half_, -half_}};
  }
  double Extent(double) const override { return std::sqrt(2.0) * half_; }
  double Wcmmd(double) const override { return half_; }
  double OptimalHeading(const reach::RelativeState&) const override { return heading_; }

 private:
  double a_, r_, half_, heading_;
};

dynamics::AdsbReport Report(const Eigen::Vector2d& position, const Eigen::Vector2d& velocity) {
  dynamics::AdsbReport r;
  r.address = 0xA00001;
  r.position_ned << position, -100.0;
  r.velocity_ned << velocity, 0.0;
  return r;
}

TEST(AvoidSetModelTest, TheGuardedSetIsBuiltFromTheModelsBoundary) {
  const SquareSet square(10.0, 20.0, 100.0, 0.0);
  const reach::GuardedSet g(square, 50.0, 0.2, 0.0);  // lifted by 50 m/s * 0.2 s = 10 m
  EXPECT_TRUE(g.ContainsPoint({99.0, 109.0}));
  EXPECT_FALSE(g.ContainsPoint({101.0, 0.0}));
  EXPECT_FALSE(g.ContainsPoint({0.0, 111.0}));
  EXPECT_NEAR(g.area(), 200.0 * 210.0, 1e-9);
}

TEST(AvoidSetModelTest, TheSafetyControllerDecidesWithTheModel) {
  SafetyParams p;
  p.inflation = 0.0;
  p.avoid_set = std::make_shared<SquareSet>(p.max_acceleration, p.min_separation, 150.0, 1.25);
  SafetyController s(p);
  EXPECT_NEAR(s.Extent(40.0), std::sqrt(2.0) * 150.0 + 40.0 * p.EffectiveReactionTime(), 1e-12);
  // Ownship at rest at the origin, helicopter 120 m north closing south at 40 m/s: inside the
  // square (the closed form's set at 40 m/s is narrower than 150 m across but this is not it).
  s.OnReport(Report({120.0, 0.0}, {-40.0, 0.0}), Eigen::Vector2d::Zero());
  const SafetyDecision d = s.Decide(0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  EXPECT_TRUE(d.inside);
  EXPECT_EQ(d.heading, 1.25);
  // 60 m to the side, where the closed form is outside (|x| > r) but the square is not.
  EXPECT_LT(s.Margin(0.0, {0.0, 60.0}, Eigen::Vector2d::Zero()), 0.0);
}

TEST(AvoidSetModelTest, AModelForOtherParametersIsRefused) {
  SafetyParams p;
  p.avoid_set = std::make_shared<SquareSet>(p.max_acceleration + 1.0, p.min_separation, 100.0, 0.0);
  try {
    SafetyController s(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SafetyParams.avoid_set"), std::string::npos) << e.what();
  }
}

TEST(AvoidSetModelTest, TheFarRangeGrowsWithTheModelsTop) {
  sim::Scenario sc = sim::Fig6Scenario();
  const double closed_form = sim::FarRange(sc);
  sc.hybrid.safety.avoid_set = std::make_shared<SquareSet>(sc.hybrid.safety.max_acceleration,
                                                           sc.hybrid.safety.min_separation, 2000.0, 0.0);
  const double square = sim::FarRange(sc);
  const auto closed = AvoidSetOf(sim::Fig6Scenario().hybrid.safety);
  // The square's top is 2000 m (its WCMMD); the closed form's is its WCMMD; both plus r.
  EXPECT_NEAR(square - closed_form, 2.0 * (2000.0 - closed->Wcmmd(sc.WorstClosingSpeed())), 1e-9);
}

}  // namespace
}  // namespace heliguard::safety
