// The paper's problem as a Hamilton-Jacobi game: the reduced Hamiltonian's bounds, and its
// avoid tube sliced at relative speeds against eq. 7's K_h.
#include <heliguard/reach/hj/encounter_tube.h>
#include <heliguard/reach/hj/games.h>

#include <gtest/gtest.h>

#include <cmath>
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
      const double ux = std::cos(2.0 * std::numbers::pi * k / 3600.0), uy = std::sin(2.0 * std::numbers::pi * k / 3600.0);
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
