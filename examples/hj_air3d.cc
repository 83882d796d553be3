// Solves Mitchell's Air3D collision-avoidance game with heliguard's level-set solver and draws
// the avoid tube's zero level in slices of the relative heading psi.
//
//   hj_air3d --scheme eno2 --threads 1 --horizon 2.8 --out DIR [--save FILE]
//
// Two identical vehicles at 5 m/s turning at up to 1 rad/s, capture radius 5 m, the grid of the
// benchmark ([-6, 20] m x [-10, 10] m x [0, 2 pi) at 51 x 40 x 50). Writes DIR/slices.csv
// (psi_deg, ring, x_m, y_m: the region {V < 0} in the evader's frame, x ahead of the evader),
// DIR/air3d.png, and with --save the value function in heliguard's value-function format.
#include <heliguard/reach/hj/games.h>
#include <heliguard/reach/hj/slice.h>
#include <heliguard/reach/hj/solver.h>
#include <heliguard/reach/hj/value_function.h>

#include <chrono>
#include <cstdio>
#include <numbers>
#include <string>

#include "support/cli.h"
#include "support/output.h"

namespace {

namespace hj = heliguard::reach::hj;
namespace ex = heliguard::examples;

int Run(const ex::CommandLine& cli) {
  hj::SolverOptions options;
  const std::string scheme = cli.String("scheme");
  if (scheme == "weno5") {
    options.spatial = hj::SpatialScheme::kWeno5;
    options.time = hj::TimeScheme::kRk3;
  } else if (scheme != "eno2") {
    throw ex::UsageError("--scheme = '" + scheme + "' must be eno2 (with RK2) or weno5 (with RK3)");
  }
  options.threads = cli.Integer("threads", 1, 64);
  const double horizon = cli.Number("horizon", 0.0, 20.0, true);

  const auto start = std::chrono::steady_clock::now();
  // [readme: air3d]
  const hj::Grid grid({{-6.0, 20.0, 51, false}, {-10.0, 10.0, 40, false}, {0.0, 2.0 * std::numbers::pi, 50, true}});
  const hj::Air3d game;  // a Hamiltonian: H(x, p) and bounds on |dH/dp|
  const std::vector<double> target = hj::DiskTarget(grid, 5.0);
  std::vector<double> value = target;
  hj::LevelSetSolver solver(grid, game, options);
  const hj::SolveStats stats = solver.Advance(value, target, 0.0, horizon);  // value = min(value, target)
  const hj::ValueFunction tube(grid, std::move(value), horizon, "air3d: v 5 m/s, turns 1 rad/s, capture 5 m",
                               hj::Describe(options));
  // [readme: air3d]
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  ex::OutputDir out(cli.String("out"));
  std::ofstream& csv = out.Open("slices.csv");
  csv << "psi_deg,ring,x_m,y_m\n";
  const int headings[] = {45, 90, 135, 180, 225, 270};
  for (const int deg : headings) {
    const double fixed[3] = {0.0, 0.0, deg * std::numbers::pi / 180.0};
    const heliguard::reach::FlatPolygon slice = hj::ZeroLevelSlice(tube, 0, 1, fixed);
    int ring = 0;
    for (const auto& points : slice.rings()) {
      for (const Eigen::Vector2d& p : points) csv << deg << ',' << ring << ',' << p.x() << ',' << p.y() << '\n';
      csv << deg << ',' << ring << ',' << points.front().x() << ',' << points.front().y() << "\n\n\n";
      ++ring;
    }
  }
  if (!cli.String("save").empty()) tube.Save(cli.String("save"));
  out.Commit();

  std::ofstream& script = out.Open("air3d.gp");
  script << "set terminal pngcairo size 1000,800\n"
         << "set output '" << out.External("air3d.png").string() << "'\n"
         << "set datafile separator ','\nset size ratio -1\nset key outside right box\n"
         << "set xrange [-6:20]\nset yrange [-10:10]\n"
         << "set xlabel 'x (m): pursuer ahead of the evader'\nset ylabel 'y (m)'\n"
         << "set title sprintf('Air3D avoid tube to t = %g s (" << ex::GnuplotEscape(hj::Describe(options))
         << "): zero level at relative headings psi', " << horizon << ")\n"
         << "set object 1 circle at 0,0 size 5 fc rgb '#dddddd' fs solid 0.5 noborder\n"
         << "plot ";
  for (std::size_t k = 0; k < std::size(headings); ++k) {
    script << (k ? ", \\\n     " : "") << "'" << out.Final("slices.csv").string() << "' skip 1 index " << k
           << " u 3:4 w l lw 2 t 'psi = " << headings[k] << " deg'";
  }
  script << "\n";
  script.flush();
  ex::RunGnuplot(out.Pending("air3d.gp"));
  out.Commit();

  std::printf("air3d: %s, %d steps (%.4g..%.4g s), %.3f s on %d thread(s)\n", hj::Describe(options).c_str(),
              stats.steps, stats.min_step, stats.max_step, seconds, options.threads);
  std::printf("  wrote %s\n", out.Final("air3d.png").string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("hj_air3d");
  cli.AddValue("scheme", "eno2", "eno2 (ENO2 + TVD RK2) or weno5 (WENO5 + TVD RK3)");
  cli.AddValue("threads", "1", "worker threads, 1..64");
  cli.AddValue("horizon", "2.8", "time horizon, s, in (0, 20]");
  cli.AddValue("save", "", "write the value function to this file");
  cli.AddValue("out", "out/hj_air3d", "output directory");
  return ex::RunProgram("hj_air3d", cli, argc, argv, Run);
}
