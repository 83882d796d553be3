// Draws the avoid set K_h of the paper's Fig. 1 for one (a_max, v, r_min), with the guarded set
// grown for early reaction and position uncertainty, and a few optimal trajectories.
//
//   avoid_set --a-max 5 --v-rel 70 --r-min 20 --inflate 5 --reaction-time 0.5 --out DIR
//
// Writes DIR/boundary.csv (th_rad, x_m, y_m), DIR/guarded.csv (x_m, y_m), DIR/trajectories.csv
// (id, t_s, x_m, y_m) and DIR/avoid_set.png, all in the encounter frame (intruder at the origin,
// relative velocity along -y).
#include <heliguard/reach/avoid_set.h>
#include <heliguard/reach/guarded_set.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>

#include "support/cli.h"
#include "support/output.h"

namespace {

namespace hr = heliguard::reach;
namespace ex = heliguard::examples;

int Run(const ex::CommandLine& cli) {
  const double a = cli.Number("a-max", 0.0, 1e3, true);
  const double v = cli.Number("v-rel", 0.0, 1e4);
  const double r = cli.Number("r-min", 0.0, 1e5, true);
  const double rho = cli.Number("inflate", 0.0, 1e4);
  const double tau = cli.Number("reaction-time", 0.0, 1e3);
  const int points = cli.Integer("points", 4, 100000);
  const hr::AvoidSet set(a, r);
  const hr::GuardedSet guarded(set, v, tau, rho);

  ex::OutputDir out(cli.String("out"));
  std::ofstream& boundary = out.Open("boundary.csv");
  boundary << "th_rad,x_m,y_m\n";
  for (const hr::BoundarySample& s : set.SampleBoundary(v, points / 2)) {
    boundary << s.theta << ',' << s.point.x() << ',' << s.point.y() << '\n';
  }
  std::ofstream& g = out.Open("guarded.csv");
  g << "x_m,y_m\n";
  for (const auto& ring : guarded.polygon().rings()) {
    for (const Eigen::Vector2d& p : ring) g << p.x() << ',' << p.y() << '\n';
    g << ring.front().x() << ',' << ring.front().y() << "\n\n";  // close; blank line between rings
  }
  // Optimal trajectories from five boundary points of the right branch and their mirrors: full
  // acceleration along th until the touch, then the same heading for as long again.
  std::ofstream& traj = out.Open("trajectories.csv");
  traj << "id,t_s,x_m,y_m\n";
  const double th_c = set.CriticalAngle(v);
  int id = 0;
  for (int i = 0; i < 5; ++i) {
    for (double th : {th_c * (0.1 + 0.2 * i), std::numbers::pi - th_c * (0.1 + 0.2 * i)}) {
      const Eigen::Vector2d p0 = set.BoundaryPoint(th, v);
      const Eigen::Vector2d u(std::cos(th), std::sin(th));
      const double T = set.ManeuverTime(th, v);
      for (int k = 0; k <= 100; ++k) {
        const double t = 2.0 * T * k / 100;
        const Eigen::Vector2d p = p0 + Eigen::Vector2d(0.0, -v) * t + 0.5 * a * t * t * u;
        traj << id << ',' << t << ',' << p.x() << ',' << p.y() << '\n';
      }
      traj << "\n\n";
      ++id;
    }
  }
  out.Commit();

  std::ofstream& script = out.Open("avoid_set.gp");
  script << "set terminal pngcairo size 900,900\n"
         << "set output '" << out.External("avoid_set.png").string() << "'\n"
         << "set datafile separator ','\nset size ratio -1\nset key bottom left box opaque\n"
         << "set xlabel 'x (m), encounter frame'\nset ylabel 'y (m)'\n"
         << "set title sprintf('K_h: a_{max} = %g m/s^2, v = %g m/s, r_{min} = %g m; guarded: "
            "tau = %g s, rho = %g m', "
         << a << ',' << v << ',' << r << ',' << tau << ',' << rho << ")\n"
         << "set object 1 circle at 0,0 size " << r << " fc rgb '#bbbbbb' fs solid 0.5 noborder\n"
         << "plot '" << out.Final("guarded.csv").string() << "' skip 1 w l lw 1.5 lc rgb '#1f77b4' t 'guarded set', \\\n"
         << "     '" << out.Final("boundary.csv").string() << "' skip 1 u 2:3 w l lw 2 lc rgb '#d62728' t 'dK_h (eq. 7)', \\\n"
         << "     '" << out.Final("trajectories.csv").string() << "' skip 1 u 3:4 w l lw 1 dt 2 lc rgb 'black' t 'optimal maneuvers'\n";
  script.flush();
  ex::RunGnuplot(out.Pending("avoid_set.gp"));
  out.Commit();

  std::printf("avoid set: a_max %.3g m/s^2, v %.3g m/s, r_min %.3g m\n", a, v, r);
  std::printf("  critical angle th_c %.4f rad, WCMMD %.2f m, area %.1f m^2\n", th_c, set.Wcmmd(v), set.Area(v));
  std::printf("  guarded set (tau %.3g s, rho %.3g m): area %.1f m^2, %zu vertices\n", tau, rho,
              guarded.area(), guarded.polygon().vertex_count());
  std::printf("  wrote %s\n", out.Final("avoid_set.png").string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("avoid_set");
  cli.AddValue("a-max", "5", "maximum horizontal acceleration, m/s^2, > 0");
  cli.AddValue("v-rel", "70", "relative speed, m/s, >= 0");
  cli.AddValue("r-min", "20", "minimum separation, m, > 0");
  cli.AddValue("inflate", "0", "position uncertainty radius, m, >= 0");
  cli.AddValue("reaction-time", "0", "early reaction time, s, >= 0");
  cli.AddValue("points", "120", "boundary points, both branches together");
  cli.AddValue("out", "out/avoid_set", "output directory");
  return ex::RunProgram("avoid_set", cli, argc, argv, Run);
}
