// Zero-level slices: a disk, a half-plane cut by the grid's edge, an annulus (a hole), Air3D's
// head-on slice, and the refusals.
#include <heliguard/reach/hj/games.h>
#include <heliguard/reach/hj/slice.h>
#include <heliguard/reach/hj/solver.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

namespace hj = heliguard::reach::hj;
constexpr double kPi = std::numbers::pi;

hj::Grid Square(int n) { return hj::Grid({{-6.0, 6.0, n, false}, {-6.0, 6.0, n, false}, {0.0, 1.0, 4, false}}); }

// Marching squares on a sampled distance places every vertex on the circle to second order in
// the spacing h (the distance's curvature over a cell), and the chords between them cut inside
// by at most h^2 / (8 r): the area is short of pi r^2 by at most about 2 pi r h^2 / (8 r).
TEST(HjSliceTest, ADiskIsItsCircleToSecondOrder) {
  for (const int n : {49, 97}) {
    const hj::Grid grid = Square(n);
    const hj::ValueFunction v(grid, hj::DiskTarget(grid, 5.0), 0.0, "disk", "");
    const double fixed[3] = {0.0, 0.0, 0.5};
    const heliguard::reach::FlatPolygon slice = hj::ZeroLevelSlice(v, 0, 1, fixed);
    ASSERT_EQ(slice.rings().size(), 1u);
    const double h = grid.spacing(0);
    EXPECT_LT(slice.SignedArea(), 25.0 * kPi);
    EXPECT_GT(slice.SignedArea(), 25.0 * kPi - 2.0 * kPi * h * h / 8.0 * 1.5);
    for (const Eigen::Vector2d& q : slice.rings()[0]) EXPECT_NEAR(q.norm(), 5.0, h * h / 8.0);
  }
}

// Where the region runs into the grid's edge the ring closes along the edge: x < 1 on [-6, 6]^2
// is the rectangle [-6, 1] x [-6, 6], to the 1e-6 of a cell that crossings keep from the nodes
// (x = 1 is a column of nodes valued 0): 12 m x 1e-6 x 0.5 m = 6e-6 m^2.
TEST(HjSliceTest, ARegionCutByTheGridsEdgeClosesAlongIt) {
  const hj::Grid grid = Square(25);
  const hj::ValueFunction v(grid, hj::Sample(grid, [](const double* x) { return x[0] - 1.0; }), 0.0, "half", "");
  const double fixed[3] = {0.0, 0.0, 0.0};
  const heliguard::reach::FlatPolygon slice = hj::ZeroLevelSlice(v, 0, 1, fixed);
  ASSERT_EQ(slice.rings().size(), 1u);
  EXPECT_NEAR(slice.SignedArea(), 7.0 * 12.0, 1e-5);
  EXPECT_TRUE(slice.Contains({-5.9, 5.9}));
  EXPECT_FALSE(slice.Contains({1.1, 0.0}));
}

// 2 < |r| < 4: an outer ring counter-clockwise and a hole clockwise, area pi (16 - 4).
TEST(HjSliceTest, AnAnnulusHasAHole) {
  const hj::Grid grid = Square(97);
  const hj::ValueFunction v(
      grid, hj::Sample(grid, [](const double* x) { return std::abs(std::hypot(x[0], x[1]) - 3.0) - 1.0; }), 0.0,
      "annulus", "");
  const double fixed[3] = {0.0, 0.0, 0.0};
  const heliguard::reach::FlatPolygon slice = hj::ZeroLevelSlice(v, 0, 1, fixed);
  ASSERT_EQ(slice.rings().size(), 2u);
  EXPECT_NEAR(slice.SignedArea(), 12.0 * kPi, 0.05);
  EXPECT_FALSE(slice.Contains({0.0, 0.0}));
  EXPECT_TRUE(slice.Contains({3.0, 0.0}));
}

// Air3D's slice at psi = pi (the pursuer flying straight at the evader) is symmetric about
// y = 0, contains the capture disk and reaches upstream (+x) beyond it.
TEST(HjSliceTest, Air3dsHeadOnSliceIsSymmetricAndReachesUpstream) {
  const hj::Grid grid({{-6.0, 20.0, 51, false}, {-10.0, 10.0, 40, false}, {0.0, 2.0 * kPi, 50, true}});
  const hj::Air3d game;
  const std::vector<double> target = hj::DiskTarget(grid, 5.0);
  std::vector<double> value = target;
  hj::LevelSetSolver(grid, game).Advance(value, target, 0.0, 2.8);
  const hj::ValueFunction v(grid, value, 2.8, "air3d", "");
  const double fixed[3] = {0.0, 0.0, kPi};
  const heliguard::reach::FlatPolygon slice = hj::ZeroLevelSlice(v, 0, 1, fixed);
  ASSERT_EQ(slice.rings().size(), 1u);
  EXPECT_GT(slice.SignedArea(), 25.0 * kPi);
  EXPECT_GT(slice.x_max(), 10.0);
  for (const double x : {0.0, 5.0, 9.0}) {
    double lo = 0.0, hi = 0.0;
    ASSERT_TRUE(slice.VerticalExtent(x, lo, hi));
    EXPECT_NEAR(lo, -hi, 1e-6) << "at x = " << x;
  }
}

TEST(HjSliceTest, BadAxesAreRefused) {
  const hj::Grid grid({{-6.0, 6.0, 9, false}, {0.0, 2.0 * kPi, 8, true}, {0.0, 1.0, 4, false}});
  const hj::ValueFunction v(grid, std::vector<double>(grid.size(), 1.0), 0.0, "", "");
  const double fixed[3] = {0.0, 0.0, 0.5};
  EXPECT_THROW(hj::ZeroLevelSlice(v, 0, 0, fixed), std::invalid_argument);
  EXPECT_THROW(hj::ZeroLevelSlice(v, 0, 3, fixed), std::invalid_argument);
  EXPECT_THROW(hj::ZeroLevelSlice(v, 0, 1, fixed), std::invalid_argument);  // periodic
  EXPECT_TRUE(hj::ZeroLevelSlice(v, 0, 2, fixed).rings().empty());
  const hj::Grid bounded = Square(9);
  const hj::ValueFunction w(bounded, hj::DiskTarget(bounded, 1.0), 0.0, "", "");
  const double outside[3] = {0.0, 0.0, 2.0};
  EXPECT_THROW(hj::ZeroLevelSlice(w, 0, 1, outside), std::invalid_argument);
}

}  // namespace
