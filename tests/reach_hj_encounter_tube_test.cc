// The paper's problem as a Hamilton-Jacobi game: the reduced Hamiltonian's bounds, and its
// avoid tube sliced at relative speeds against eq. 7's K_h; the maneuvering intruder's tube,
// straight (eq. 7 again, in the intruder's frame) and turning (larger).
#include <heliguard/reach/hj/encounter_tube.h>
#include <heliguard/reach/hj/games.h>
#include <heliguard/reach/hj/slice.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>

namespace {

namespace hj = heliguard::reach::hj;

// |dH/dp_i| from central differences of H (step 1e-6, error ~1e-9) stays within the bounds,
// over random states and costates; H itself is -max over the unit disk of p . f, checked
// against a 3600-direction search of the disk's edge (H is linear in u, so the edge holds the
// maximum; the search is short of it by at most 1 - cos(pi / 3600) of |p . B|).
TEST(HjEncounterTubeTest, TheHamiltonianIsTheGameAndItsBoundsHold) {
  const hj::EncounterDoubleIntegrator game;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> xi(-2.0, 2.0), eta(-2.0, 24.0), s(0.3, 17.5), p(-3.0, 3.0);
  for (int n = 0; n < 2000; ++n) {
    const double x[3] = {xi(rng), eta(rng), s(rng)};
    double q[3] = {p(rng), p(rng), p(rng)};
    double alpha[3];
    game.PartialBounds(x, q, q, alpha);
    for (int i = 0; i < 3; ++i) {
      double up[3] = {q[0], q[1], q[2]}, down[3] = {q[0], q[1], q[2]};
      up[i] += 1e-6;
      down[i] -= 1e-6;
      const double slope = (game.Value(x, up) - game.Value(x, down)) / 2e-6;
      EXPECT_LE(std::abs(slope), alpha[i] + 1e-6);
    }
    double best = -1e300;
    for (int k = 0; k < 3600; ++k) {
      const double ux = std::cos(2.0 * std::numbers::pi * k / 3600.0),
                   uy = std::sin(2.0 * std::numbers::pi * k / 3600.0);
      const double f[3] = {ux * x[1] / x[2], -x[2] - ux * x[0] / x[2], -uy};
      best = std::max(best, q[0] * f[0] + q[1] * f[1] + q[2] * f[2]);
    }
    EXPECT_NEAR(game.Value(x, q), -best, 1e-5 * (1.0 + std::abs(best)));
  }
}

TEST(HjEncounterTubeTest, TheSpeedAxisMustKeepAwayFromZero) {
  const hj::EncounterDoubleIntegrator game;
  const hj::Grid grid({{-2.0, 2.0, 9, false}, {-2.0, 4.0, 9, false}, {0.0, 4.0, 9, false}});
  try {
    hj::LevelSetSolver solver(grid, game);
    ADD_FAILURE() << "a speed axis from 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("axis[2]"), std::string::npos);
  }
  hj::EncounterTubeOptions options;
  options.s_lo = -1.0;
  EXPECT_THROW(hj::SolveEncounterTube(options), std::invalid_argument);
}

// One tube, cell 0.125 r_min, serves every pair of the 16 whose nondimensional speed
// v / sqrt(a r) is at most 4.1, once its speed axis reaches past that by the horizon (the speed
// changes at most at rate 1, so nothing beyond s = 5.8 can reach those slices). Each slice's
// zero level lies within one cell of eq. 7's boundary, both ways (measured: at most 0.78 cell
// on the full grid; the nearest cell's miss is at the cusp on top, which the scheme rounds).
TEST(HjEncounterTubeTest, TheTubeSlicedAtASpeedIsKhWithinACell) {
  hj::EncounterTubeOptions options;
  options.eta_hi = 9.0;
  options.s_hi = 6.0;
  options.solver.threads = 2;
  const hj::ValueFunction tube = hj::SolveEncounterTube(options);
  int compared = 0;
  for (const double a : {2.0, 5.0, 10.0, 15.0}) {
    for (const double v : {20.0, 50.0, 70.0, 100.0}) {
      if (v / std::sqrt(a * 20.0) > 4.1) continue;
      const hj::ClosedFormComparison c = hj::CompareWithClosedForm(tube, a, v, 20.0);
      EXPECT_LT(c.worst_cells(), 1.0) << "a " << a << " v " << v;
      EXPECT_NEAR(c.cell, 2.5, 1e-12);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 7);
  EXPECT_THROW(hj::CompareWithClosedForm(tube, 2.0, 100.0, 20.0), std::invalid_argument);  // s = 15.8
}

}  // namespace

namespace {

// A small maneuvering tube: an intruder at nondimensional speed 2, horizon 1.6 (past eq. 7's
// longest maneuver, sqrt(2)), the ownship's velocity within 2.2 of hovering: the slices below stay
// within 0.4 of it, so the velocities they depend on (within the horizon of the slice) are on the
// grid. Built once per turn rate.
const hj::ValueFunction& SmallManeuveringTube(double turn_rate) {
  static std::map<double, hj::ValueFunction> tubes;
  auto it = tubes.find(turn_rate);
  if (it == tubes.end()) {
    hj::ManeuveringTubeOptions options;
    options.maneuvers = {2.0, 0.0, turn_rate};
    options.x_lo = -2.5;
    options.x_hi = 6.0;
    options.y_max = 3.0;
    options.q_max = 2.2;
    options.horizon = 1.6;
    options.solver.threads = 2;
    it = tubes.emplace(turn_rate, hj::SolveManeuveringTube(options)).first;
  }
  return it->second;
}

// With neither turns nor speed changes, the intruder's frame is the world's and the tube sliced
// at the ownship's velocity q is K_h for the relative velocity q - V e_x, rotated to it. Within
// 1.5 cells of eq. 7 both ways: the vertices lie within 0.9 cell of eq. 7's boundary (measured
// 0.59 to 0.89); eq. 7's cusp on top lies 1.16 to 1.38 cells off the slice. The scheme rounds
// the cusp more than in the three-axis tube, its dissipation now acting along the two velocity
// axes too (at a velocity spacing of 0.2 instead of 0.25 the miss shrinks to about a cell).
TEST(HjManeuveringTubeTest, AStraightIntruderGivesEq7InItsFrame) {
  const hj::ValueFunction& tube = SmallManeuveringTube(0.0);
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(-0.4, 0.0), Eigen::Vector2d(0.0, 0.25),
                                   Eigen::Vector2d(0.3, -0.3)}) {
    const double fixed[4] = {0.0, 0.0, q.x(), q.y()};
    const hj::ClosedFormComparison c = hj::CompareSliceWithClosedForm(
        hj::ZeroLevelSlice(tube, 0, 1, fixed), q - Eigen::Vector2d(2.0, 0.0), 0.125, 14.0, 20.0);
    EXPECT_LT(c.tube_to_closed, 0.9 * c.cell) << "q " << q.transpose();
    EXPECT_LT(c.worst_cells(), 1.5) << "q " << q.transpose();
  }
}

// A turning intruder can reach more: every node inside the straight intruder's set by 0.05 (a
// metre at r_min = 20 m) is inside the turning one's, and the set's area and reach ahead grow.
// (Pointwise, V_turning <= V_straight holds only to the schemes' dissipation, which grows with
// the turn rate's bounds and lifts the value's minimum by 0.13 at the capture disk's centre.)
TEST(HjManeuveringTubeTest, TurningGrowsTheSet) {
  const hj::ValueFunction& straight = SmallManeuveringTube(0.0);
  const hj::ValueFunction& turning = SmallManeuveringTube(0.3);
  int inside = 0, lost = 0;
  for (std::size_t i = 0; i < straight.values().size(); ++i) {
    if (straight.values()[i] > -0.05) continue;
    ++inside;
    lost += turning.values()[i] >= 0.0;
  }
  EXPECT_GT(inside, 50000);
  EXPECT_EQ(lost, 0);
  const double fixed[4] = {0.0, 0.0, 0.0, 0.0};
  const heliguard::reach::FlatPolygon a = hj::ZeroLevelSlice(straight, 0, 1, fixed);
  const heliguard::reach::FlatPolygon b = hj::ZeroLevelSlice(turning, 0, 1, fixed);
  EXPECT_LT(a.SignedArea() * 1.05, b.SignedArea());
  EXPECT_LT(a.x_max(), b.x_max());
}

}  // namespace
