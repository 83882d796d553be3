// The avoid set of eq. 7 against Hamilton-Jacobi reachability: the paper's problem (a planar
// double integrator avoiding a straight, constant-speed intruder) solved once on a
// nondimensional grid, sliced at 16 (a_max, v) pairs, each slice measured against eq. 7's K_h,
// and Ipopt's minimal maneuver distance at the worst point as the referee.
//
//   hj_validate_avoid_set --cell 0.125 --threads 2 --out DIR [--save FILE]
//
// Writes DIR/comparison.csv (one row per pair), DIR/slices.csv and DIR/closed_form.csv (the
// boundaries, m, encounter frame), and DIR/hj_vs_eq7.png (the four speeds at a_max = 5 m/s^2).
#include <heliguard/reach/avoid_set.h>
#include <heliguard/reach/hj/encounter_tube.h>
#include <heliguard/reach/ipopt_validation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "support/cli.h"
#include "support/output.h"

namespace {

namespace hr = heliguard::reach;
namespace hj = heliguard::reach::hj;
namespace ex = heliguard::examples;

constexpr double kR = 20.0;  // r_min, m
constexpr double kAccelerations[] = {2.0, 5.0, 10.0, 15.0};
constexpr double kSpeeds[] = {20.0, 50.0, 70.0, 100.0};

int Run(const ex::CommandLine& cli) {
  hj::EncounterTubeOptions options;
  options.cell = cli.Number("cell", 0.02, 0.5);
  options.solver.threads = cli.Integer("threads", 1, 64);
  const auto start = std::chrono::steady_clock::now();
  const hj::ValueFunction tube = hj::SolveEncounterTube(options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!cli.String("save").empty()) tube.Save(cli.String("save"));
  std::printf("tube: %d x %d x %d nodes, %s, %.1f s on %d thread(s)\n", tube.grid().nodes(0), tube.grid().nodes(1),
              tube.grid().nodes(2), tube.scheme().c_str(), seconds, options.solver.threads);
  std::printf("%5s %5s %6s %7s %9s %9s %7s | %8s %9s %9s %9s  %s\n", "a", "v", "v*", "cell_m", "hj->eq7", "eq7->hj",
              "cells", "x0_m", "y_eq7_m", "y_hj_m", "y_ipopt_m", "verdict");

  ex::OutputDir out(cli.String("out"));
  std::ofstream& table = out.Open("comparison.csv");
  table << "a_mps2,v_mps,v_nondim,cell_m,tube_to_closed_m,closed_to_tube_m,worst_cells,x0_m,y_closed_m,y_tube_m,"
           "y_ipopt_m,ipopt_status\n";
  std::ofstream& slices = out.Open("slices.csv");
  std::ofstream& closed = out.Open("closed_form.csv");
  slices << "a_mps2,v_mps,x_m,y_m\n";
  closed << "a_mps2,v_mps,x_m,y_m\n";
  double worst = 0.0;
  for (const double a : kAccelerations) {
    for (const double v : kSpeeds) {
      const hj::ClosedFormComparison c = hj::CompareWithClosedForm(tube, a, v, kR);
      const hr::AvoidSet set(a, kR);
      worst = std::max(worst, c.worst_cells());
      // The referee: Ipopt's smallest y0 at the lateral offset of the worst point on dK_h.
      const Eigen::Vector2d at = c.tube_to_closed >= c.closed_to_tube ? c.worst_tube : c.worst_closed;
      const double x0 = std::clamp(std::abs(at.x()), 0.0, 0.99 * kR);
      const double y_cf = set.UpperBoundary(x0, v);
      const double T = set.ManeuverTime(set.HeadingAtOffset(x0, v), v);
      const hr::MinimalDistanceResult ipopt =
          hr::MinimalManeuverDistance(a, kR, v, x0, 1.3 * T + 0.2 * std::sqrt(kR / a), 1.3 * y_cf);
      double lo = 0.0, y_hj = std::nan("");
      if (!c.slice.VerticalExtent(x0, lo, y_hj)) y_hj = std::nan("");
      const char* verdict = !ipopt.report.success                                    ? "ipopt failed"
                            : std::abs(ipopt.y0 - y_cf) <= std::abs(ipopt.y0 - y_hj) ? "eq. 7"
                                                                                     : "HJ";
      std::printf("%5.0f %5.0f %6.3f %7.3f %9.3f %9.3f %7.3f | %8.3f %9.3f %9.3f %9.3f  %s\n", a, v,
                  v / std::sqrt(a * kR), c.cell, c.tube_to_closed, c.closed_to_tube, c.worst_cells(), x0, y_cf, y_hj,
                  ipopt.y0, verdict);
      table << a << ',' << v << ',' << v / std::sqrt(a * kR) << ',' << c.cell << ',' << c.tube_to_closed << ','
            << c.closed_to_tube << ',' << c.worst_cells() << ',' << x0 << ',' << y_cf << ',' << y_hj << ','
            << ipopt.y0 << ',' << ipopt.report.status << '\n';
      for (const auto& ring : c.slice.rings()) {
        for (std::size_t i = 0; i <= ring.size(); ++i) {
          const Eigen::Vector2d& p = ring[i % ring.size()];
          slices << a << ',' << v << ',' << p.x() << ',' << p.y() << '\n';
        }
      }
      slices << "\n\n";
      for (const Eigen::Vector2d& p : hj::ClosedFormRing(a, kR, Eigen::Vector2d(0.0, -v), 100, 100)) {
        closed << a << ',' << v << ',' << p.x() << ',' << p.y() << '\n';
      }
      closed << "\n\n";
    }
  }
  out.Commit();

  // The four speeds at a_max = 5 m/s^2: data blocks 4..7 of each file.
  std::ofstream& script = out.Open("hj_vs_eq7.gp");
  script << "set terminal pngcairo size 1600,800\n"
         << "set output '" << out.External("hj_vs_eq7.png").string() << "'\n"
         << "set datafile separator ','\nset multiplot layout 1,4 title 'K_h at a_{max} = 5 m/s^2, r_{min} = 20 m: "
            "the HJ tube sliced at the relative speed (cell "
         << options.cell * kR << " m) and eq. 7'\n"
         << "set xlabel 'x (m), encounter frame'\nset ylabel 'y (m)'\nset key center center\n"
         << "set xrange [-25:25]\nset xtics 10\nset grid\n";
  for (int k = 0; k < 4; ++k) {
    script << "set title '" << kSpeeds[k] << " m/s'\n"
           << "plot '" << out.Final("closed_form.csv").string() << "' skip 1 index " << 4 + k
           << " u 3:4 w l lw 3 lc rgb '#d62728' t 'eq. 7', '" << out.Final("slices.csv").string() << "' skip 1 index "
           << 4 + k << " u 3:4 w l lw 1.5 dt 2 lc rgb '#1f77b4' t 'HJ zero level'\n";
  }
  script << "unset multiplot\n";
  script.flush();
  ex::RunGnuplot(out.Pending("hj_vs_eq7.gp"));
  out.Commit();
  std::printf("worst distance over the 16 pairs: %.3f cells\n  wrote %s\n", worst,
              out.Final("hj_vs_eq7.png").string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("hj_validate_avoid_set");
  cli.AddValue("cell", "0.125", "grid spacing of the relative position, in r_min, [0.02, 0.5]");
  cli.AddValue("threads", "1", "worker threads, 1..64");
  cli.AddValue("save", "", "write the tube's value function to this file");
  cli.AddValue("out", "out/hj_validate_avoid_set", "output directory");
  return ex::RunProgram("hj_validate_avoid_set", cli, argc, argv, Run);
}
