// The level-set solver: its derivatives' order of accuracy on an advected wave, and Mitchell's
// Air3D collision-avoidance game (grid convergence, mirror symmetry, optimal play from the
// value's gradient on either side of the zero level), threads, allocations and bad input.
#include <heliguard/reach/hj/games.h>
#include <heliguard/reach/hj/solver.h>
#include <heliguard/reach/hj/value_function.h>

#include "support/allocation_counter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace {

namespace hj = heliguard::reach::hj;
constexpr double kPi = std::numbers::pi;

// phi_t + c phi_x = 0: H = c p_0, |dH/dp_0| = |c|.
class Advection final : public hj::Hamiltonian {
 public:
  explicit Advection(double c) : c_(c) {}
  int dimensions() const override { return 2; }
  double Value(const double*, const double* p) const override { return c_ * p[0]; }
  void PartialBounds(const double*, const double*, const double*, double* alpha) const override {
    alpha[0] = std::abs(c_);
    alpha[1] = 0.0;
  }

 private:
  double c_;
};

// The L1 error (mean over nodes) of sin(2 pi (x - c t)) advected to t = 0.5 on n x 4 nodes.
double AdvectionError(int n, hj::SolverOptions options) {
  const hj::Grid grid({{0.0, 1.0, n, true}, {0.0, 1.0, 4, true}});
  const Advection h(1.0);
  std::vector<double> phi = hj::Sample(grid, [](const double* x) { return std::sin(2.0 * kPi * x[0]); });
  hj::LevelSetSolver(grid, h, options).Advance(phi, {}, 0.0, 0.5);
  const std::vector<double> exact =
      hj::Sample(grid, [](const double* x) { return std::sin(2.0 * kPi * (x[0] - 0.5)); });
  double sum = 0.0;
  for (std::size_t i = 0; i < phi.size(); ++i) sum += std::abs(phi[i] - exact[i]);
  return sum / static_cast<double>(phi.size());
}

// Halving the spacing divides a smooth solution's error by 2^order. ENO2 with RK2 is second
// order where the stencil choice is smooth; its switch at the sine's extrema costs a little, so
// the check asks for 1.8. WENO5 is fifth order in space, but at a CFL-bound step RK3's third
// order rules: the check asks for 2.8.
TEST(HjSolverTest, DerivativesReachTheirOrderOnAnAdvectedWave) {
  hj::SolverOptions eno;
  hj::SolverOptions weno;
  weno.spatial = hj::SpatialScheme::kWeno5;
  weno.time = hj::TimeScheme::kRk3;
  for (const hj::Dissipation dissipation : {hj::Dissipation::kGlobal, hj::Dissipation::kLocal}) {
    eno.dissipation = weno.dissipation = dissipation;
    const double eno_order = std::log2(AdvectionError(40, eno) / AdvectionError(80, eno));
    const double weno_order = std::log2(AdvectionError(40, weno) / AdvectionError(80, weno));
    EXPECT_GT(eno_order, 1.8);
    EXPECT_GT(weno_order, 2.8);
    EXPECT_LT(AdvectionError(80, weno), AdvectionError(80, eno));
  }
}

// Air3D as the benchmark sets it: [-6, 20] x [-10, 10] x [0, 2 pi) at 51 x 40 x 50 nodes, a scaled
// by `refine` for the refined grids (psi periodic), capture radius 5, horizon 2.8.
hj::Grid Air3dGrid(double refine = 1.0) {
  auto nodes = [refine](int n) { return static_cast<int>(std::lround((n - 1) * refine)) + 1; };
  return hj::Grid({{-6.0, 20.0, nodes(51), false},
                   {-10.0, 10.0, nodes(40), false},
                   {0.0, 2.0 * kPi, static_cast<int>(std::lround(50 * refine)), true}});
}

hj::ValueFunction SolveAir3d(const hj::Grid& grid, double horizon = 2.8, hj::SolverOptions options = {}) {
  const hj::Air3d game;
  const std::vector<double> target = hj::DiskTarget(grid, 5.0);
  std::vector<double> value = target;
  options.threads = 2;
  hj::LevelSetSolver(grid, game, options).Advance(value, target, 0.0, horizon);
  return hj::ValueFunction(grid, std::move(value), horizon, "air3d", hj::Describe(options));
}

// The outermost zero crossing of the value along the ray from the origin at angle theta in the
// slice psi: march out in steps of `step`, then bisect the last sign change to 1e-9 m.
double BoundaryRadius(const hj::ValueFunction& v, double theta, double psi, double step) {
  auto at = [&](double r) {
    const double x[3] = {r * std::cos(theta), r * std::sin(theta), psi};
    return v.ValueAt(x);
  };
  double inside = 0.0, outside = -1.0;
  for (double r = 0.0; !std::isnan(at(r)); r += step) {
    if (at(r) < 0.0) {
      inside = r;
      outside = -1.0;
    } else if (outside < 0.0) {
      outside = r;
    }
  }
  EXPECT_GT(outside, inside) << "the set reaches the grid's edge at theta " << theta << ", psi " << psi;
  while (outside - inside > 1e-9) {
    const double mid = 0.5 * (inside + outside);
    (at(mid) < 0.0 ? inside : outside) = mid;
  }
  return 0.5 * (inside + outside);
}

struct Ray {
  double theta, psi;
};

std::vector<Ray> SampleRays() {
  std::vector<Ray> rays;
  for (int k = 0; k < 10; ++k) {
    for (int m = 0; m < 24; ++m) rays.push_back({2.0 * kPi * m / 24.0, 2.0 * kPi * k / 10.0 + 0.05});
  }
  return rays;
}

// The largest distance between two solutions' zero levels over the sample rays, m.
double LevelDistance(const hj::ValueFunction& a, const hj::ValueFunction& b, double step) {
  double worst = 0.0;
  for (const Ray& r : SampleRays()) {
    worst =
        std::max(worst, std::abs(BoundaryRadius(a, r.theta, r.psi, step) - BoundaryRadius(b, r.theta, r.psi, step)));
  }
  return worst;
}

// The benchmark's zero level and the refined grids' (spacing / 1.5 and / 2) along 240 rays:
// the first refinement moves it by less than the benchmark's smallest cell side, and the second
// moves it less again, as a convergent scheme's must.
TEST(HjSolverTest, Air3dZeroLevelConvergesUnderRefinement) {
  const hj::Grid coarse = Air3dGrid();
  const double cell = std::min(coarse.spacing(0), coarse.spacing(1));
  const hj::ValueFunction v1 = SolveAir3d(coarse);
  const hj::ValueFunction v2 = SolveAir3d(Air3dGrid(1.5));
  const hj::ValueFunction v3 = SolveAir3d(Air3dGrid(2.0));
  const double step = cell / 8.0;
  const double first = LevelDistance(v1, v2, step);
  const double second = LevelDistance(v2, v3, step);
  RecordProperty("first_refinement_cells", std::to_string(first / cell));
  RecordProperty("second_refinement_cells", std::to_string(second / cell));
  EXPECT_LT(first, cell);
  EXPECT_LT(second, first);
}

// (x, y, psi) -> (x, -y, -psi) maps the game onto itself (the evader's and pursuer's turns
// change sign). On the grid it maps node (i, j, k) to (i, 39 - j, 50 - k mod 50); the nodes'
// coordinates are mirror images to rounding (1e-15 m) and the schemes are odd in the costate, so
// the solutions agree to rounding grown over 385 steps: 1e-9 of the value's range (25 m).
// ENO2 holds that on every node. WENO5's nonlinear weights amplify rounding where the value has
// a kink far from the zero level (at the grid's downstream edge x = 20, y = 0, psi = 0 a
// 1e-14 difference grows to 3e-5 m by t = 2.8 while the value there is 14.7 m): the check holds
// it to rounding on the nodes within 2 m of the zero level, where the set is decided.
TEST(HjSolverTest, Air3dKeepsItsMirrorSymmetry) {
  const hj::Grid grid = Air3dGrid();
  for (const hj::SpatialScheme spatial : {hj::SpatialScheme::kEno2, hj::SpatialScheme::kWeno5}) {
    hj::SolverOptions options;
    options.spatial = spatial;
    const double band = spatial == hj::SpatialScheme::kEno2 ? 1e9 : 2.0;
    const hj::ValueFunction v = SolveAir3d(grid, 2.8, options);
    double worst = 0.0;
    int compared = 0;
    for (int i = 0; i < 51; ++i) {
      for (int j = 0; j < 40; ++j) {
        for (int k = 0; k < 50; ++k) {
          const std::size_t a = i + 51 * (j + 40 * k);
          const std::size_t b = i + 51 * ((39 - j) + 40 * ((50 - k) % 50));
          if (std::abs(v.values()[a]) > band) continue;
          worst = std::max(worst, std::abs(v.values()[a] - v.values()[b]));
          ++compared;
        }
      }
    }
    EXPECT_LT(worst, 1e-9 * 25.0) << "scheme " << static_cast<int>(spatial);
    EXPECT_GT(compared, 5000);
  }
}

// Snapshots of the tube every 0.1 s of horizon, so a strategy at time s of a 2.8 s game can read
// the value with 2.8 - s to go.
std::vector<hj::ValueFunction> Air3dSnapshots(const hj::Grid& grid) {
  const hj::Air3d game;
  const std::vector<double> target = hj::DiskTarget(grid, 5.0);
  std::vector<double> value = target;
  hj::SolverOptions options;
  options.threads = 2;
  hj::LevelSetSolver solver(grid, game, options);
  std::vector<hj::ValueFunction> snapshots{hj::ValueFunction(grid, value, 0.0, "air3d", "")};
  for (int k = 1; k <= 28; ++k) {
    solver.Advance(value, target, 0.1 * (k - 1), 0.1 * k);
    snapshots.emplace_back(grid, value, 0.1 * k, "air3d", "");
  }
  return snapshots;
}

enum class Play { kOptimal, kLeft, kRight, kStraight };

double Fixed(Play p, double bound) { return p == Play::kLeft ? bound : p == Play::kRight ? -bound : 0.0; }

// The game from x over 2.8 s, classical RK4 at 2 ms with each player's turn held over a step;
// the optimal player reads the gradient of the snapshot with the time to go rounded up (the
// tube one step longer than the time left: the cautious side). Returns the least distance.
double PlayAir3d(const std::vector<hj::ValueFunction>& tube, const double* start, Play evader, Play pursuer) {
  const hj::Air3d game;
  double x[3] = {start[0], start[1], start[2]};
  double least = std::hypot(x[0], x[1]);
  constexpr double kDt = 0.002;
  for (int n = 0; n < 1400; ++n) {
    const double to_go = 2.8 - n * kDt;
    const auto snap = static_cast<std::size_t>(std::min(28.0, std::ceil(to_go / 0.1 - 1e-9)));
    double p[3];
    tube[snap].GradientAt(x, p);
    if (std::isnan(p[0])) break;  // left the grid: far outside the capture disk
    const double a = evader == Play::kOptimal ? game.EvaderTurn(x, p) : Fixed(evader, 1.0);
    const double b = pursuer == Play::kOptimal ? game.PursuerTurn(p) : Fixed(pursuer, 1.0);
    double k1[3], k2[3], k3[3], k4[3], y[3];
    game.Dynamics(x, a, b, k1);
    for (int d = 0; d < 3; ++d) y[d] = x[d] + 0.5 * kDt * k1[d];
    game.Dynamics(y, a, b, k2);
    for (int d = 0; d < 3; ++d) y[d] = x[d] + 0.5 * kDt * k2[d];
    game.Dynamics(y, a, b, k3);
    for (int d = 0; d < 3; ++d) y[d] = x[d] + kDt * k3[d];
    game.Dynamics(y, a, b, k4);
    for (int d = 0; d < 3; ++d) x[d] += kDt / 6.0 * (k1[d] + 2.0 * k2[d] + 2.0 * k3[d] + k4[d]);
    least = std::min(least, std::hypot(x[0], x[1]));
  }
  return least;
}

// Points a cell and a half outside the zero level (on rays at several headings): the evader
// playing the value's gradient stays out of the capture disk against every pursuer tried. Points
// a cell and a half inside: the pursuer playing the gradient captures against every evader tried.
// The margin of 0.05 m on the distance covers the held controls' chatter on the switching
// surfaces (a turn held 2 ms too long moves the state by about 2e-3 rad x 10 m).
TEST(HjSolverTest, Air3dOptimalPlayConfirmsTheBoundary) {
  const hj::Grid grid = Air3dGrid();
  const std::vector<hj::ValueFunction> tube = Air3dSnapshots(grid);
  const double cell = std::max(grid.spacing(0), grid.spacing(1));
  const Play all[] = {Play::kOptimal, Play::kLeft, Play::kRight, Play::kStraight};
  int checked = 0;
  for (const Ray ray : {Ray{0.0, kPi}, Ray{0.6, 2.5}, Ray{-0.6, 3.8}, Ray{0.3, kPi - 0.3}, Ray{1.2, 2.0},
                        Ray{-1.2, 4.3}}) {
    const double r = BoundaryRadius(tube.back(), ray.theta, ray.psi, cell / 8.0);
    if (r < 5.0 + 2.0 * cell) continue;  // the tube is the capture disk here: nothing to confirm
    ++checked;
    const double out[3] = {(r + 1.5 * cell) * std::cos(ray.theta), (r + 1.5 * cell) * std::sin(ray.theta), ray.psi};
    const double in[3] = {(r - 1.5 * cell) * std::cos(ray.theta), (r - 1.5 * cell) * std::sin(ray.theta), ray.psi};
    for (const Play p : all) {
      EXPECT_GT(PlayAir3d(tube, out, Play::kOptimal, p), 5.0 - 0.05)
          << "escape from theta " << ray.theta << " psi " << ray.psi << " against pursuer play " << static_cast<int>(p);
      EXPECT_LT(PlayAir3d(tube, in, p, Play::kOptimal), 5.0 + 0.05)
          << "capture from theta " << ray.theta << " psi " << ray.psi << " against evader play " << static_cast<int>(p);
    }
  }
  EXPECT_GE(checked, 4);
}

// Threads split the grid by lines; every node's arithmetic is the same and the reductions are
// minima and maxima, so two threads give the same bits as one.
TEST(HjSolverTest, ThreadsGiveTheSameBits) {
  const hj::Grid grid = Air3dGrid();
  const hj::Air3d game;
  const std::vector<double> target = hj::DiskTarget(grid, 5.0);
  for (const hj::Dissipation dissipation : {hj::Dissipation::kGlobal, hj::Dissipation::kLocal}) {
    std::vector<double> one = target, two = target;
    hj::SolverOptions options;
    options.dissipation = dissipation;
    hj::LevelSetSolver(grid, game, options).Advance(one, target, 0.0, 0.5);
    options.threads = 2;
    hj::LevelSetSolver(grid, game, options).Advance(two, target, 0.0, 0.5);
    EXPECT_EQ(one, two);
  }
}

// Local dissipation is smaller than global, so the tube's boundary is sharper but in the same
// place: within a cell of the global one's.
TEST(HjSolverTest, LocalAndGlobalDissipationAgreeWithinACell) {
  const hj::Grid grid = Air3dGrid();
  hj::SolverOptions local;
  local.dissipation = hj::Dissipation::kLocal;
  const double cell = std::min(grid.spacing(0), grid.spacing(1));
  EXPECT_LT(LevelDistance(SolveAir3d(grid), SolveAir3d(grid, 2.8, local), cell / 8.0), cell);
}

// With `monotone`, every stage's rate is clipped at 0 and each Runge-Kutta step is a convex
// combination of values that did not rise: no node's value ever rises with the horizon, for
// either time scheme. The set stays where the plain tube puts it (within a cell).
TEST(HjSolverTest, AMonotoneTubeNeverRises) {
  const hj::Grid grid = Air3dGrid();
  const hj::Air3d game;
  const std::vector<double> target = hj::DiskTarget(grid, 5.0);
  for (const hj::TimeScheme time : {hj::TimeScheme::kRk2, hj::TimeScheme::kRk3}) {
    hj::SolverOptions options;
    options.time = time;
    options.monotone = true;
    options.threads = 2;
    EXPECT_NE(hj::Describe(options).find("-monotone"), std::string::npos);
    hj::LevelSetSolver solver(grid, game, options);
    std::vector<double> value = target, before;
    for (int k = 0; k < 7; ++k) {
      before = value;
      solver.Advance(value, target, 0.4 * k, 0.4 * (k + 1));
      for (std::size_t i = 0; i < value.size(); ++i)
        ASSERT_LE(value[i], before[i]) << "node " << i << ", chunk " << k << ", rk"
                                       << (time == hj::TimeScheme::kRk2 ? 2 : 3);
    }
    const double cell = std::min(grid.spacing(0), grid.spacing(1));
    EXPECT_LT(LevelDistance(SolveAir3d(grid),
                            hj::ValueFunction(grid, value, 2.8, "air3d", hj::Describe(options)), cell / 8.0),
              cell);
  }
}

TEST(HjSolverTest, AStepAllocatesNothing) {
  const hj::Grid grid = Air3dGrid();
  const hj::Air3d game;
  const std::vector<double> target = hj::DiskTarget(grid, 5.0);
  std::vector<double> value = target;
  for (const int threads : {1, 2}) {
    hj::SolverOptions options;
    options.threads = threads;
    options.spatial = hj::SpatialScheme::kWeno5;
    hj::LevelSetSolver solver(grid, game, options);
    solver.Advance(value, target, 0.0, 0.05);
    const std::size_t before = heliguard::testing::AllocationCount();
    solver.Advance(value, target, 0.05, 0.2);
    EXPECT_EQ(heliguard::testing::AllocationCount(), before);
  }
}

TEST(HjSolverTest, BadInputIsRefusedByName) {
  const hj::Grid grid = Air3dGrid();
  const hj::Air3d game;
  const Advection planar(1.0);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { hj::LevelSetSolver(grid, planar); }).find("2 dimensions, the grid 3"), std::string::npos);
  hj::SolverOptions options;
  options.cfl = 1.5;
  EXPECT_NE(message([&] { hj::LevelSetSolver(grid, game, options); }).find("cfl"), std::string::npos);
  options = {};
  options.threads = 0;
  EXPECT_NE(message([&] { hj::LevelSetSolver(grid, game, options); }).find("threads"), std::string::npos);
  hj::LevelSetSolver solver(grid, game);
  std::vector<double> value = hj::DiskTarget(grid, 5.0);
  EXPECT_NE(message([&] { solver.Advance(value, {}, 1.0, 1.0); }).find("t1"), std::string::npos);
  std::vector<double> short_value(10);
  EXPECT_NE(message([&] { solver.Advance(short_value, {}, 0.0, 1.0); }).find("value has 10 nodes"), std::string::npos);
  EXPECT_NE(message([&] { solver.Advance(value, short_value, 0.0, 1.0); }).find("target has 10 nodes"),
            std::string::npos);
  value[7] = std::nan("");
  EXPECT_NE(message([&] { solver.Advance(value, {}, 0.0, 1.0); }).find("non-finite"), std::string::npos);
  EXPECT_NE(message([] { hj::Grid({{0.0, 1.0, 3, false}, {0.0, 1.0, 4, false}}); }).find("axis[0].nodes"),
            std::string::npos);
  EXPECT_NE(message([] { hj::Grid({{0.0, 1.0, 8, false}, {1.0, 1.0, 4, false}}); }).find("axis[1].hi"),
            std::string::npos);
  EXPECT_NE(message([] { hj::Grid({{0.0, 1.0, 8, false}}); }).find("1 axes"), std::string::npos);
}

}  // namespace
