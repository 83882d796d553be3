// The avoid set of a maneuvering helicopter: Hamilton-Jacobi tubes with the helicopter's turn
// rate (|omega| <= omega_max) and speed changes as the disturbance, in its own frame, sliced at
// the quadrotor's velocity and drawn beside eq. 7's K_h (the straight helicopter); and how far
// ahead each set reaches (its WCMMD) as omega_max grows, for several helicopter speeds.
//
//   hj_maneuvering_set --speeds 30,50,70 --turn-rates 0,2,4,6,8 --out DIR
//
// Writes DIR/summary.csv (speed, turn rate, area, reach ahead, lateral extent), DIR/slices.csv
// (the first speed's slices, m, helicopter frame: x along its velocity), DIR/closed_form.csv,
// DIR/maneuvering_set.png (the slices) and DIR/wcmmd.png (reach ahead against omega_max).
#include <heliguard/reach/avoid_set.h>
#include <heliguard/reach/hj/encounter_tube.h>
#include <heliguard/reach/hj/slice.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <vector>

#include "support/cli.h"
#include "support/output.h"

namespace {

namespace hr = heliguard::reach;
namespace hj = heliguard::reach::hj;
namespace ex = heliguard::examples;

std::vector<double> List(const ex::CommandLine& cli, const std::string& name, double lo, double hi) {
  std::vector<double> out;
  std::stringstream in(cli.String(name));
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !(v >= lo && v <= hi)) {
      throw ex::UsageError("--" + name + " = '" + cli.String(name) + "' must be numbers in [" +
                           std::to_string(lo) + ", " + std::to_string(hi) + "] separated by commas");
    }
    out.push_back(v);
  }
  if (out.empty()) throw ex::UsageError("--" + name + " is empty");
  return out;
}

int Run(const ex::CommandLine& cli) {
  const double a = cli.Number("a-max", 0.0, 100.0, true);
  const double r = cli.Number("r-min", 0.0, 1000.0, true);
  const double horizon_s = cli.Number("horizon", 0.0, 60.0, true);
  const double accel = cli.Number("intruder-acceleration", 0.0, 20.0);
  const std::vector<double> own = cli.Numbers("ownship-velocity", 2);
  const std::vector<double> speeds = List(cli, "speeds", 1.0, 150.0);
  const std::vector<double> turns = List(cli, "turn-rates", 0.0, 60.0);
  const double length = r, time = std::sqrt(r / a), speed_unit = std::sqrt(a * r);
  const Eigen::Vector2d q(own[0] / speed_unit, own[1] / speed_unit);
  const double cell = cli.Number("cell", 0.02, 0.5);
  const int threads = cli.Integer("threads", 1, 64);

  ex::OutputDir out(cli.String("out"));
  std::ofstream& summary = out.Open("summary.csv");
  summary << "speed_mps,turn_rate_dps,turn_rate_nondim,area_m2,reach_ahead_m,lateral_m,closed_form_wcmmd_m,"
             "solve_s\n";
  std::ofstream& slices = out.Open("slices.csv");
  slices << "turn_rate_dps,x_m,y_m\n";
  std::printf("a_max %g m/s^2, r_min %g m, horizon %g s, intruder acceleration %g m/s^2, ownship (%g, %g) m/s\n", a,
              r, horizon_s, accel, own[0], own[1]);
  std::printf("%9s %9s %10s %11s %13s %10s %11s %8s\n", "speed", "omega", "omega*", "area_m2", "ahead_m", "lateral_m",
              "eq7_wcmmd", "solve_s");
  for (std::size_t si = 0; si < speeds.size(); ++si) {
    const double v_star = speeds[si] / speed_unit;
    const Eigen::Vector2d relative = q - Eigen::Vector2d(v_star, 0.0);
    const Eigen::Vector2d ahead = -relative.normalized();  // where the set reaches, from the intruder
    for (const double turn_dps : turns) {
      hj::ManeuveringTubeOptions o;
      o.maneuvers = {v_star, accel * horizon_s / speed_unit, turn_dps * std::numbers::pi / 180.0 * time};
      o.cell = cell;
      o.velocity_cell = 2.0 * o.cell;
      o.horizon = horizon_s / time;
      o.q_max = q.cwiseAbs().maxCoeff() + o.horizon + 0.3;
      o.x_lo = -3.0 - std::max(0.0, q.x());
      o.x_hi = std::sqrt(2.0) * (v_star + o.maneuvers.speed_spread + o.q_max) + 3.0;
      o.y_max = 4.0 + v_star * o.maneuvers.turn_rate * o.horizon * o.horizon;
      o.solver.threads = threads;
      const auto start = std::chrono::steady_clock::now();
      const hj::ValueFunction tube = hj::SolveManeuveringTube(o);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double fixed[4] = {0.0, 0.0, q.x(), q.y()};
      const hr::FlatPolygon slice = hj::ZeroLevelSlice(tube, 0, 1, fixed);
      double reach = 0.0, lateral = 0.0;
      for (const auto& ring : slice.rings()) {
        for (const Eigen::Vector2d& p : ring) {
          reach = std::max(reach, length * p.dot(ahead));
          lateral = std::max(lateral, length * std::abs(p.dot(Eigen::Vector2d(-ahead.y(), ahead.x()))));
        }
      }
      const double wcmmd = hr::AvoidSet(a, r).Wcmmd(relative.norm() * speed_unit);
      const double area = slice.SignedArea() * length * length;
      std::printf("%9.1f %9.2f %10.4f %11.1f %13.1f %10.1f %11.1f %8.1f\n", speeds[si], turn_dps, o.maneuvers.turn_rate,
                  area, reach, lateral, wcmmd, seconds);
      summary << speeds[si] << ',' << turn_dps << ',' << o.maneuvers.turn_rate << ',' << area << ',' << reach << ','
              << lateral << ',' << wcmmd << ',' << seconds << '\n';
      if (si != 0) continue;
      for (const auto& ring : slice.rings()) {
        for (std::size_t i = 0; i <= ring.size(); ++i) {
          slices << turn_dps << ',' << length * ring[i % ring.size()].x() << ',' << length * ring[i % ring.size()].y()
                 << '\n';
        }
      }
      slices << "\n\n";
    }
    summary << "\n\n";
  }
  // eq. 7's K_h for the first speed, rotated into the helicopter's frame.
  std::ofstream& closed = out.Open("closed_form.csv");
  closed << "x_m,y_m\n";
  const Eigen::Vector2d velocity = (q - Eigen::Vector2d(speeds[0] / speed_unit, 0.0)) * speed_unit;
  for (const Eigen::Vector2d& p : hj::ClosedFormRing(a, r, velocity, 100, 100)) {
    closed << p.x() << ',' << p.y() << '\n';
  }
  out.Commit();

  std::ofstream& plot = out.Open("maneuvering_set.gp");
  plot << "set terminal pngcairo size 1100,700\nset output '" << out.External("maneuvering_set.png").string() << "'\n"
       << "set datafile separator ','\nset size ratio -1\nset key outside right box\nset grid\n"
       << "set xlabel 'x (m): along the helicopter''s velocity'\nset ylabel 'y (m)'\n"
       << "set title sprintf('Avoid set of a helicopter at %g m/s turning at up to omega_{max} (HJ, horizon %g s) "
          "and eq. 7 (straight)', "
       << speeds[0] << ',' << horizon_s << ")\n"
       << "plot '" << out.Final("closed_form.csv").string() << "' skip 1 w l lw 3 lc rgb 'black' t 'eq. 7'";
  for (std::size_t k = 0; k < turns.size(); ++k) {
    plot << ", '" << out.Final("slices.csv").string() << "' skip 1 index " << k << " u 2:3 w l lw 2 t 'omega_{max} = "
         << turns[k] << " deg/s'";
  }
  plot << "\n";
  plot.flush();
  ex::RunGnuplot(out.Pending("maneuvering_set.gp"));
  std::ofstream& wcmmd_plot = out.Open("wcmmd.gp");
  wcmmd_plot << "set terminal pngcairo size 900,600\nset output '" << out.External("wcmmd.png").string() << "'\n"
             << "set datafile separator ','\nset key top left box\nset grid\n"
             << "set xlabel 'omega_{max} (deg/s)'\nset ylabel 'reach ahead of the helicopter (m)'\n"
             << "set title 'WCMMD of the maneuvering avoid set (HJ) against the turn-rate bound'\nplot ";
  for (std::size_t si = 0; si < speeds.size(); ++si) {
    wcmmd_plot << (si ? ", " : "") << "'" << out.Final("summary.csv").string() << "' skip 1 index " << si
               << " u 2:5 w lp lw 2 pt 7 t '" << speeds[si] << " m/s'";
  }
  wcmmd_plot << "\n";
  wcmmd_plot.flush();
  ex::RunGnuplot(out.Pending("wcmmd.gp"));
  out.Commit();
  std::printf("  wrote %s and %s\n", out.Final("maneuvering_set.png").string().c_str(),
              out.Final("wcmmd.png").string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("hj_maneuvering_set");
  cli.AddValue("a-max", "14", "the quadrotor's maneuver acceleration, m/s^2, > 0");
  cli.AddValue("r-min", "20", "minimum separation, m, > 0");
  cli.AddValue("speeds", "30,50,70", "helicopter speeds, m/s, comma-separated");
  cli.AddValue("turn-rates", "0,2,4,6,8", "turn-rate bounds omega_max, deg/s, comma-separated");
  cli.AddValue("intruder-acceleration", "1.03", "the helicopter's along-track acceleration bound, m/s^2");
  cli.AddValue("horizon", "2", "how long the helicopter may maneuver against the quadrotor, s");
  cli.AddValue("ownship-velocity", "0,0", "the quadrotor's velocity in the helicopter's frame, m/s");
  cli.AddValue("cell", "0.125", "grid spacing of the relative position, in r_min (the velocity's is twice it)");
  cli.AddValue("threads", "1", "worker threads, 1..64");
  cli.AddValue("out", "out/hj_maneuvering_set", "output directory");
  return ex::RunProgram("hj_maneuvering_set", cli, argc, argv, Run);
}
