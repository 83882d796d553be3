// The guarded set: polygon area against the closed form, the early-reaction lift, the disk
// offset against the closed-form distance, the widened separation against the disk offset and
// the estimate's error, rotated queries, no allocation.
#include <heliguard/reach/guarded_set.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "support/allocation_counter.h"

namespace heliguard::reach {
namespace {

struct Case {
  double a, v;
};
const Case kCases[] = {{2, 20}, {5, 50}, {5, 100}, {10, 70}, {15, 100}, {14, 98.3}, {10, 15}};

// The polygon circumscribes K_h, so its area is above the exact one, by O(h^2 curvature) per
// edge: with the default 64 samples per branch and on the half circle, 4.5e-5 to 1.2e-4
// relative over these cases, inside the 0.1 % asked for.
TEST(GuardedSetTest, PolygonAreaIsWithinATenthOfAPercentOfTheExactArea) {
  for (const Case& c : kCases) {
    const AvoidSet avoid(c.a, 20.0);
    const GuardedSet set(avoid, c.v, 0.0, 0.0);
    EXPECT_GE(set.area() / avoid.Area(c.v), 1.0) << c.a << " " << c.v;
    EXPECT_LE(set.area() / avoid.Area(c.v), 1.0 + 1e-3) << c.a << " " << c.v;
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
// above, except within delta of the offset boundary. delta = 0.05 m covers the arc flattening
// (1e-3 m) and the sagitta of the branch sampling (< 0.03 m for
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

// The exact guarded set G = K_h (+) [0, L] e_y (+) disk(rho), L = v tau, is convex (the outward
// normal turns monotonically: (cos th, sin th) along the branches, a corner at the apex, the
// lower half circle), so its boundary is the set of points B + rho n over the boundary points B
// of K_h (+) [0, L] e_y with their outward normals n. Boundary() lists them, with n, piece by
// piece, from the closed form alone (eq. 7): nothing of the polygon's construction is reused.
struct BoundaryPoint {
  Eigen::Vector2d point, normal;
  bool corner = false;  // on the arc around the apex: with rho = 0, the apex alone
  double to_apex = INFINITY;  // m, for points of the branches
};
double CriticalAngle(double a, double r, double v) {
  return v * v <= 2.0 * a * r ? M_PI / 2 : std::asin(std::sqrt(2.0 * a * r) / v);
}
std::vector<BoundaryPoint> Boundary(double a, double r, double v, double lift, double rho) {
  const double k = v * v / (2.0 * a);
  const double th_c = CriticalAngle(a, r, v);
  auto unit = [](double phi) { return Eigen::Vector2d(std::cos(phi), std::sin(phi)); };
  auto branch = [&](double th) {  // right branch; th in [0, th_c]
    return Eigen::Vector2d((r - k * std::sin(th) * std::sin(th)) * std::cos(th),
                           (r + k * (1.0 + std::cos(th) * std::cos(th))) * std::sin(th) + lift);
  };
  std::vector<BoundaryPoint> out;
  const Eigen::Vector2d apex = branch(th_c);
  const int n = 3000;
  for (int i = 0; i <= n; ++i) {
    const double th = th_c * i / n;
    const Eigen::Vector2d b = branch(th);
    const double to_apex = (b - apex).norm();
    out.push_back({b + rho * unit(th), unit(th), false, to_apex});
    out.push_back({Eigen::Vector2d(-b.x(), b.y()) + rho * unit(M_PI - th), unit(M_PI - th), false, to_apex});
  }
  for (int i = 0; i <= 600; ++i) {  // the offset's arc around the apex corner
    const double phi = th_c + (M_PI - 2.0 * th_c) * i / 600;
    out.push_back({apex + rho * unit(phi), unit(phi), true});
  }
  for (int i = 0; i <= 300; ++i) {  // the vertical sides the lift adds
    const double y = lift * i / 300;
    out.push_back({{r + rho, y}, {1.0, 0.0}, false});
    out.push_back({{-r - rho, y}, {-1.0, 0.0}, false});
  }
  for (int i = 0; i <= n; ++i) {  // the lower half circle
    const double phi = M_PI * (1.0 + static_cast<double>(i) / n);
    out.push_back({(r + rho) * unit(phi), unit(phi), false});
  }
  return out;
}

// One-sided: every point of G must be in the polygon, since a guard built on a polygon that cuts
// into G would let the ownship in unannounced. Points 1 mm inside G's boundary (along its exact
// normal) must be contained (but for those the sharp apex of an uninflated set sends out of it),
// for early reaction and inflation alone and combined, in the
// maneuvering and in the braking regime (v^2 <= 2 a r: (5, 5), (10, 15)). The polygon may stand
// off G, but by little: points 2 cm outside must be outside. That bound is the tangent
// polylines' standoff from the branches (about their chords' sagitta, under 5 mm for 64 samples
// over these cases) plus the flattened arcs' (1 mm).
TEST(GuardedSetTest, ThePolygonContainsTheExactSetAndStandsOffItByLittle) {
  const Case cases[] = {{2, 20}, {5, 50}, {5, 100}, {10, 70}, {15, 100}, {14, 98.3}, {10, 15}, {5, 5}, {5, 25}};
  const double r = 20.0, inside = 1e-3, outside = 2e-2;
  for (const Case& c : cases) {
    for (const double tau : {0.0, 0.65, 2.65}) {
      for (const double rho : {0.0, 5.0, 7.0710678}) {
        const GuardedSet set(AvoidSet(c.a, r), c.v, tau, rho);
        int missed = 0, loose = 0;
        for (const BoundaryPoint& b : Boundary(c.a, r, c.v, c.v * tau, rho)) {
          // Without inflation the apex is a corner of half-angle th_c: a point of a branch closer
          // to it than inside * (1 + cot(2 th_c)), moved inward, crosses the other branch.
          const double th_c = CriticalAngle(c.a, r, c.v);
          const double sharp = th_c < M_PI / 4 ? inside * (1.0 + 1.0 / std::tan(2.0 * th_c)) : 0.0;
          const bool in_g = rho > inside || (!b.corner && b.to_apex > sharp);
          if (in_g && !set.ContainsPoint(b.point - inside * b.normal) && ++missed <= 3) {
            ADD_FAILURE() << "a " << c.a << " v " << c.v << " tau " << tau << " rho " << rho << ": "
                          << (b.point - inside * b.normal).transpose() << " is in G but not in the polygon";
          }
          if (set.ContainsPoint(b.point + outside * b.normal) && ++loose <= 3) {
            ADD_FAILURE() << "a " << c.a << " v " << c.v << " tau " << tau << " rho " << rho << ": "
                          << (b.point + outside * b.normal).transpose() << " is 2 cm outside G but in the polygon";
          }
        }
        EXPECT_EQ(missed, 0);
        EXPECT_EQ(loose, 0);
      }
    }
  }
}

// How far a point is outside a polygon, m: 0 inside, else the distance to its nearest edge.
double DistanceOutside(const GuardedSet& set, const Eigen::Vector2d& p) {
  if (set.ContainsPoint(p)) return 0.0;
  double d = INFINITY;
  for (const std::vector<Eigen::Vector2d>& ring : set.polygon().rings()) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Eigen::Vector2d a = ring[i], e = ring[(i + 1) % ring.size()] - a;
      const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (a + t * e - p).norm());
    }
  }
  return d;
}

// Widening r by rho contains the disk offset (a maneuver that fails r from q fails r + rho from
// every point within rho of q): every vertex of the disk-offset polygon is in the widened one,
// or within 2 cm of it (the offset polygon stands off the exact offset by up to the sagitta and
// the flattening's tolerance; the widened one circumscribes K_h(r + rho)).
TEST(GuardedSetTest, WideningContainsTheDiskOffset) {
  GuardedSetOptions widen;
  widen.widen_separation = true;
  const double r = 20.0;
  for (const Case& c : kCases) {
    for (const double tau : {0.0, 0.65, 2.65}) {
      for (const double rho : {5.0, 12.0, 24.0}) {
        const AvoidSet avoid(c.a, r);
        const GuardedSet offset(avoid, c.v, tau, rho), widened(avoid, c.v, tau, rho, widen);
        ASSERT_NE(widened.widened_model(), nullptr);
        EXPECT_EQ(offset.widened_model(), nullptr);
        EXPECT_DOUBLE_EQ(widened.widened_model()->min_separation(), r + rho);
        EXPECT_EQ(widened.inflation(), rho);
        EXPECT_GE(widened.area(), offset.area() * (1.0 - 1e-4)) << c.a << " " << c.v << " " << tau << " " << rho;
        double worst = -INFINITY;
        for (const std::vector<Eigen::Vector2d>& ring : offset.polygon().rings()) {
          for (const Eigen::Vector2d& p : ring) worst = std::max(worst, DistanceOutside(widened, p));
        }
        EXPECT_LE(worst, 0.02) << "a " << c.a << " v " << c.v << " tau " << tau << " rho " << rho;
      }
    }
  }
}

// Every guarded set lies in {|x| <= R, y >= -R} of its frame, R = r + rho, whichever inflation:
// K_h lies over |x| < r above the near half of the disk of radius r (a receding point outside
// the disk only recedes), the early reaction raises only its far side, and either inflation
// grows it by rho. The campaign's early stop (RunEncounter's receding test) counts on it. The
// polygons circumscribe the exact sets by millimetres: 1 cm of slack.
TEST(GuardedSetTest, EverySetLiesBelowTheFarSideOfItsWidenedDisk) {
  GuardedSetOptions widen;
  widen.widen_separation = true;
  const double r = 20.0;
  std::vector<Case> cases(std::begin(kCases), std::end(kCases));
  cases.push_back({10, 5});  // braking: v^2 < 2 a r
  cases.push_back({15, 2});
  for (const Case& c : cases) {
    for (const double tau : {0.0, 2.65}) {
      for (const double rho : {0.0, 5.0, 24.0}) {
        const AvoidSet avoid(c.a, r);
        for (const GuardedSetOptions& options : {GuardedSetOptions{}, widen}) {
          const GuardedSet set(avoid, c.v, tau, rho, options);
          double x_far = 0.0, y_low = INFINITY;
          for (const std::vector<Eigen::Vector2d>& ring : set.polygon().rings()) {
            for (const Eigen::Vector2d& p : ring) {
              x_far = std::max(x_far, std::abs(p.x()));
              y_low = std::min(y_low, p.y());
            }
          }
          SCOPED_TRACE(::testing::Message() << "a " << c.a << " v " << c.v << " tau " << tau << " rho " << rho
                                            << (options.widen_separation ? " widened" : " disk offset"));
          EXPECT_LE(x_far, r + rho + 0.01);
          EXPECT_GE(y_low, -(r + rho) - 0.01);
          EXPECT_LT(y_low, -(r + rho) + 0.5);  // the near half disk is the set's
        }
      }
    }
  }
}

// The smallest range over a maneuver from relative position p at relative velocity (0, -v) with
// the constant acceleration `acc`, m: sampled every 1 ms over the horizon, the best sample refined
// by golden section (the range is smooth).
double MinimumRange(const Eigen::Vector2d& p, double v, const Eigen::Vector2d& acc, double horizon) {
  const Eigen::Vector2d vel(0.0, -v);
  auto range = [&](double t) { return (p + vel * t + 0.5 * t * t * acc).norm(); };
  const double dt = 1e-3;
  double best_t = 0.0, best = range(0.0);
  for (double t = dt; t <= horizon; t += dt) {
    if (range(t) < best) best = range(t), best_t = t;
  }
  double lo = std::max(0.0, best_t - dt), hi = best_t + dt;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 100 && hi - lo > 1e-12; ++i) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    if (range(x1) < range(x2)) hi = x2; else lo = x1;
  }
  return std::min(best, range(0.5 * (lo + hi)));
}

// What widening buys, for the point mass of the closed form: from an estimate on the widened
// set's boundary, the widened model's heading keeps every truth within rho of the estimate r
// clear (the relative motion under one heading is the same from every start, shifted). The disk
// offset promises less: from an estimate on its boundary near the apex, the r heading, which
// picks a side by the estimate's lateral offset, loses r for truths on the other side of the
// intruder's path that are outside K_h (some heading would save them, not that one).
TEST(GuardedSetTest, TheWidenedHeadingSavesEveryTruthWithinTheInflation) {
  const double r = 20.0;
  int flipped_losses = 0;
  for (const Case& c : kCases) {
    for (const double rho : {5.0, 12.0}) {
      const AvoidSet avoid(c.a, r);
      const std::shared_ptr<const AvoidSetModel> widened = avoid.Widened(rho);
      const AvoidSet& wide = dynamic_cast<const AvoidSet&>(*widened);
      const double horizon = 2.0 * c.v / c.a + 10.0;
      for (const BoundarySample& b : wide.SampleBoundary(c.v, 16)) {
        const Eigen::Vector2d normal(std::cos(b.theta), std::sin(b.theta));
        const Eigen::Vector2d estimate = b.point + 1e-6 * normal;
        const double heading = wide.OptimalHeading({estimate, {0.0, -c.v}});
        const Eigen::Vector2d acc = c.a * Eigen::Vector2d(std::cos(heading), std::sin(heading));
        for (int k = 0; k < 32; ++k) {
          const double phi = 2.0 * M_PI * k / 32;
          const Eigen::Vector2d truth = estimate + rho * Eigen::Vector2d(std::cos(phi), std::sin(phi));
          EXPECT_GE(MinimumRange(truth, c.v, acc, horizon), r - 1e-6)
              << "a " << c.a << " v " << c.v << " rho " << rho << " theta " << b.theta << " phi " << phi;
        }
      }
      // The disk offset's boundary above the apex, and the r heading from there.
      const double th_c = avoid.CriticalAngle(c.v);
      for (const double th : {th_c - 0.02, th_c, M_PI - th_c, M_PI - th_c + 0.02}) {
        const Eigen::Vector2d estimate =
            avoid.BoundaryPoint(th, c.v) + (rho + 1e-6) * Eigen::Vector2d(std::cos(th), std::sin(th));
        const double heading = avoid.OptimalHeading({estimate, {0.0, -c.v}});
        const Eigen::Vector2d acc = c.a * Eigen::Vector2d(std::cos(heading), std::sin(heading));
        for (int k = 0; k < 32; ++k) {
          const double phi = 2.0 * M_PI * k / 32;
          const Eigen::Vector2d truth = estimate + rho * Eigen::Vector2d(std::cos(phi), std::sin(phi));
          if (avoid.SignedDistance({truth, {0.0, -c.v}}) > 0.0 && MinimumRange(truth, c.v, acc, horizon) < r - 0.01) {
            ++flipped_losses;
          }
        }
      }
    }
  }
  EXPECT_GT(flipped_losses, 0);
}

TEST(GuardedSetTest, AModelThatCannotWidenIsRefused) {
  struct Fixed final : AvoidSetModel {
    AvoidSet inner{5.0, 20.0};
    double max_acceleration() const override { return inner.max_acceleration(); }
    double min_separation() const override { return inner.min_separation(); }
    std::vector<Eigen::Vector2d> CircumscribedBoundary(double v, double lift, int resolution) const override {
      return inner.CircumscribedBoundary(v, lift, resolution);
    }
    double Extent(double v) const override { return inner.Extent(v); }
    double Wcmmd(double v) const override { return inner.Wcmmd(v); }
    double OptimalHeading(const RelativeState& s) const override { return inner.OptimalHeading(s); }
  };
  GuardedSetOptions widen;
  widen.widen_separation = true;
  EXPECT_THROW(GuardedSet(Fixed{}, 50.0, 0.1, 5.0, widen), std::invalid_argument);
  EXPECT_NO_THROW(GuardedSet(Fixed{}, 50.0, 0.1, 5.0));
  EXPECT_THROW(AvoidSet(5.0, 20.0).Widened(-1.0), std::invalid_argument);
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
