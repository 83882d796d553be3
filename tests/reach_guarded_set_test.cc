// The guarded set: polygon area against the closed form, the early-reaction lift, the CGAL disk
// offset against the closed-form distance, rotated queries, no allocation.
#include <heliguard/reach/guarded_set.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/allocation_counter.h"

namespace heliguard::reach {
namespace {

struct Case {
  double a, v;
};
const Case kCases[] = {{2, 20}, {5, 50}, {5, 100}, {10, 70}, {15, 100}, {14, 98.3}, {10, 15}};

// An inscribed polygon loses O(h^2 curvature) of area per edge; with the default 64 samples per
// branch and on the half circle the loss is at most ~2.5e-4 relative over these cases, inside
// the 0.1 % the issue asks for (200 samples: ~2.5e-5).
TEST(GuardedSetTest, PolygonAreaIsWithinATenthOfAPercentOfTheExactArea) {
  for (const Case& c : kCases) {
    const AvoidSet avoid(c.a, 20.0);
    const GuardedSet set(avoid, c.v, 0.0, 0.0);
    EXPECT_NEAR(set.area() / avoid.Area(c.v), 1.0, 1e-3) << c.a << " " << c.v;
    EXPECT_GT(set.area(), 0.0);  // counter-clockwise
  }
}

// Raising the upper boundary by v tau over the width 2r adds exactly 2 r v tau.
TEST(GuardedSetTest, EarlyReactionAddsTheSweptStrip) {
  for (const Case& c : kCases) {
    const AvoidSet avoid(c.a, 20.0);
    const double tau = 0.65;
    const GuardedSet set(avoid, c.v, tau, 0.0);
    EXPECT_NEAR(set.area() / (avoid.Area(c.v) + 2.0 * 20.0 * c.v * tau), 1.0, 1e-3);
    // A point just above the apex is inside now, and just above the raised apex is not.
    EXPECT_TRUE(set.ContainsPoint({0.0, avoid.Wcmmd(c.v) + 0.5 * c.v * tau}));
    EXPECT_FALSE(set.ContainsPoint({0.0, avoid.Wcmmd(c.v) + c.v * tau + 0.5}));
  }
}

// Inflated by rho: a point is inside when its distance to K_h is below rho and outside when
// above, except within delta of the offset boundary. delta = 0.05 m covers CGAL's offset bound
// (1e-3 m), the arc flattening (1e-3 m) and the sagitta of the branch sampling (< 0.03 m for
// 64 samples: chords of <= 5 m on curvature radii >= 100 m).
TEST(GuardedSetTest, DiskOffsetMatchesTheClosedFormDistance) {
  std::mt19937_64 rng(21);
  for (const Case& c : kCases) {
    const AvoidSet avoid(c.a, 20.0);
    const double rho = 5.0;
    const GuardedSet set(avoid, c.v, 0.0, rho);
    const double top = avoid.Wcmmd(c.v) + 2 * rho;
    std::uniform_real_distribution<double> x(-30.0, 30.0), y(-30.0, top + 10.0);
    int checked = 0;
    for (int i = 0; i < 3000; ++i) {
      const Eigen::Vector2d p(x(rng), y(rng));
      const double d = avoid.SignedDistance({p, {0.0, -c.v}});
      if (std::abs(d - rho) < 0.05) continue;
      EXPECT_EQ(set.ContainsPoint(p), d < rho) << c.a << " " << c.v << " at " << p.transpose() << " d " << d;
      ++checked;
    }
    EXPECT_GT(checked, 2500);
  }
}

TEST(GuardedSetTest, RotatedQueryAgreesWithTheClosedForm) {
  std::mt19937_64 rng(8);
  const AvoidSet avoid(5.0, 20.0);
  const double v = 70.0;
  const GuardedSet set(avoid, v, 0.0, 0.0);
  std::uniform_real_distribution<double> x(-40.0, 40.0), y(-40.0, 600.0), ang(-3.1, 3.1);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d p_enc(x(rng), y(rng));
    const RelativeState enc{p_enc, {0.0, -v}};
    if (std::abs(avoid.SignedDistance(enc)) < 0.05) continue;
    // The same geometry in a world frame rotated by a random angle.
    const double alpha = ang(rng);
    const Eigen::Vector2d vel = v * Eigen::Vector2d(std::cos(alpha), std::sin(alpha));
    const RelativeState world{EncounterFrame::For(vel).ToWorld(p_enc), vel};
    EXPECT_EQ(set.Contains(world), avoid.Contains(enc)) << p_enc.transpose();
  }
}

TEST(GuardedSetTest, QueriesDoNotAllocate) {
  const GuardedSet set(AvoidSet(14.0, 20.0), 98.3, 0.1, 5.0);
  const RelativeState s{{3.0, 150.0}, {10.0, -98.0}};
  const std::size_t before = heliguard::testing::AllocationCount();
  bool any = false;
  for (int i = 0; i < 1000; ++i) any = any != set.Contains(s);
  EXPECT_EQ(heliguard::testing::AllocationCount(), before);
  (void)any;
}

TEST(GuardedSetTest, BadArgumentsNameThemselves) {
  const AvoidSet avoid(5.0, 20.0);
  try {
    GuardedSet(avoid, 50.0, -1.0, 0.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reaction_time = -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(GuardedSet(avoid, NAN, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(GuardedSet(avoid, 50.0, 0.0, -2.0), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::reach
