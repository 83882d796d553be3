// Validates the closed-form avoid set against Ipopt's optimum of the transcribed problems and
// against the relative kinematics (the three checks of reach/ipopt_validation.h), over a grid.
//
//   validate_avoid_set [--out DIR] [--intervals N] [--quick]
//
// Prints the table, writes DIR/cases.csv, DIR/summary.json and DIR/overlay.png (Ipopt's
// minimal starts on the closed-form boundaries). Exits 1 if any case fails its tolerance or its
// solve, 2 on a bad command line.
#include <heliguard/reach/avoid_set.h>
#include <heliguard/reach/ipopt_validation.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/cli.h"
#include "support/output.h"

namespace {

namespace hr = heliguard::reach;
namespace ex = heliguard::examples;

constexpr double kR = 20.0;
constexpr double kDeg = 180.0 / std::numbers::pi;

struct Row {
  std::string check, label;
  double closed_form = 0.0, ipopt = 0.0, rel_error = 0.0, tolerance = 0.0, solve_time = 0.0;
  std::string status;
  bool pass = false;
  double a = 0.0, v = 0.0, x0 = 0.0;
};

std::string Label(double a, double v, double x0) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "a=%g v=%g x0=%.2f", a, v, x0);
  return buf;
}

int Run(const ex::CommandLine& cli) {
  hr::TranscriptionOptions options;
  options.intervals = cli.Integer("intervals", 10, 100000);
  const bool quick = cli.Switch("quick");
  const std::vector<double> accelerations = quick ? std::vector<double>{2, 15} : std::vector<double>{2, 5, 10, 15};
  const std::vector<double> speeds = quick ? std::vector<double>{20, 100} : std::vector<double>{20, 50, 70, 100};
  const int offsets = quick ? 3 : 11;
  ex::OutputDir out(cli.String("out"));
  std::vector<Row> rows;

  std::printf("%-8s %-26s %14s %14s %10s %8s  %s\n", "check", "case", "closed form", "Ipopt", "rel err",
              "time s", "status");
  // Records a case of (a, v, x0): fills in its coordinates and label, prints its table row.
  auto report = [&](Row row, double a, double v, double x0) {
    row.a = a, row.v = v, row.x0 = x0;
    row.label = Label(a, v, x0);
    std::printf("%-8s %-26s %14.6f %14.6f %10.2e %8.3f  %s%s\n", row.check.c_str(), row.label.c_str(),
                row.closed_form, row.ipopt, row.rel_error, row.solve_time, row.status.c_str(),
                row.pass ? "" : "  <-- FAIL");
    rows.push_back(std::move(row));
  };

  for (double a : accelerations) {
    for (double v : speeds) {
      const hr::AvoidSet set(a, kR);
      // Check 2: minimal maneuver distance at 11 offsets from 0 to just below r (0.99 r).
      for (int i = 0; i < offsets; ++i) {
        const double x0 = 0.99 * kR * i / (offsets - 1);
        const double y_cf = set.UpperBoundary(x0, v);
        const double T = set.ManeuverTime(set.HeadingAtOffset(x0, v), v);
        const hr::MinimalDistanceResult r =
            hr::MinimalManeuverDistance(a, kR, v, x0, 1.3 * T + 0.2 * std::sqrt(kR / a), 1.3 * y_cf, options);
        Row row{"min_y0", "", y_cf, r.y0, std::abs(r.y0 - y_cf) / y_cf, 1e-3,
                r.report.solve_time, r.report.status};
        row.pass = r.report.success && row.rel_error <= row.tolerance;
        report(row, a, v, x0);
      }
      // Check 1: problem (5) from 5 % above the boundary at two offsets, horizon = maneuver time.
      for (double x0 : {0.0, 12.0}) {
        const double th = set.HeadingAtOffset(x0, v);
        Eigen::Vector2d start = set.BoundaryPoint(th, v);
        start.y() *= 1.05;
        const double T = set.ManeuverTime(th, v);
        const hr::TerminalClearanceResult r = hr::MaximizeTerminalClearance(a, kR, start, {0.0, -v}, T, options);
        const Eigen::Vector2d c = start + Eigen::Vector2d(0.0, -v) * T;
        const double best = c.norm() + 0.5 * a * T * T;
        const double l_cf = best * best - kR * kR;
        double worst_heading = 0.0;
        for (const Eigen::Vector2d& u : r.trajectory.control) {
          worst_heading = std::max(worst_heading,
                                   std::abs(std::remainder(std::atan2(u.y(), u.x()) - std::atan2(c.y(), c.x()),
                                                           2 * std::numbers::pi)));
        }
        Row row{"clear", "", l_cf, r.clearance, std::abs(r.clearance - l_cf) / l_cf, 1e-3,
                r.report.solve_time, r.report.status};
        row.pass = r.report.success && row.rel_error <= row.tolerance && worst_heading * kDeg <= 0.5;
        report(row, a, v, x0);
        Row heading{"heading", "", 0.0, worst_heading * kDeg, worst_heading * kDeg, 0.5,
                    r.report.solve_time, r.report.status};
        heading.pass = r.report.success && heading.rel_error <= heading.tolerance;
        report(heading, a, v, x0);
      }
      // Check 3: tightness, 1 % inside (Ipopt's best minimum distance < r) and 1 % outside (the
      // closed-form control keeps > r). The "error" is the margin as a fraction of r.
      for (double x0 : {0.0, 12.0}) {
        const double y = set.UpperBoundary(x0, v);
        const double T = set.ManeuverTime(set.HeadingAtOffset(x0, v), v);
        const hr::BestMinimumDistanceResult in =
            hr::MaximizeMinimumDistance(a, kR, {x0, 0.99 * y}, {0.0, -v}, 1.5 * T + 0.3 * std::sqrt(kR / a), options);
        Row inside{"inside", "", kR, in.min_distance, (kR - in.min_distance) / kR, 0.0,
                   in.report.solve_time, in.report.status};
        inside.pass = in.report.success && in.min_distance < kR;
        report(inside, a, v, x0);
        const double d = hr::MinimumRangeUnderOptimalHeading(set, {{x0, 1.01 * y}, {0.0, -v}}, 2.0 * T + 1.0);
        Row outside{"outside", "", kR, d, (d - kR) / kR, 0.0, 0.0, "kinematics"};
        outside.pass = d > kR;
        report(outside, a, v, x0);
      }
    }
  }

  std::ofstream& csv = out.Open("cases.csv");
  csv << "check,a_max_mps2,v_mps,x0_m,closed_form,ipopt,rel_error,tolerance,solve_time_s,status,pass\n";
  int failures = 0;
  double max_rel = 0.0, total_time = 0.0;
  const Row* worst = nullptr;
  for (const Row& r : rows) {
    csv << r.check << ',' << r.a << ',' << r.v << ',' << r.x0 << ',' << r.closed_form << ',' << r.ipopt << ','
        << r.rel_error << ',' << r.tolerance << ',' << r.solve_time << ',' << r.status << ',' << (r.pass ? 1 : 0)
        << '\n';
    failures += r.pass ? 0 : 1;
    total_time += r.solve_time;
    if ((r.check == "min_y0" || r.check == "clear") && r.rel_error >= max_rel) max_rel = r.rel_error, worst = &r;
  }
  std::ofstream& overlay = out.Open("overlay.csv");
  overlay << "a_max_mps2,v_mps,x0_m,y0_closed_form_m,y0_ipopt_m\n";
  for (const Row& r : rows) {
    if (r.check == "min_y0") overlay << r.a << ',' << r.v << ',' << r.x0 << ',' << r.closed_form << ',' << r.ipopt << '\n';
  }
  std::ofstream& curves = out.Open("boundaries.csv");
  curves << "a_max_mps2,v_mps,x_m,y_m\n";
  for (double a : accelerations) {
    for (double v : speeds) {
      const hr::AvoidSet set(a, kR);
      for (const hr::BoundarySample& s : set.SampleBoundary(v, 100)) {
        if (s.point.x() >= 0.0) curves << a << ',' << v << ',' << s.point.x() << ',' << s.point.y() << '\n';
      }
      curves << "\n\n";
    }
  }
  const nlohmann::ordered_json summary = {
      {"cases", rows.size()},
      {"failures", failures},
      {"max_rel_error", max_rel},
      {"worst_case", worst ? worst->check + " " + worst->label : std::string()},
      {"intervals", options.intervals},
      {"total_solve_time_s", total_time},
      {"tolerances", {{"min_y0", 1e-3}, {"clear", 1e-3}, {"heading_deg", 0.5}}},
  };
  out.Open("summary.json") << summary.dump(2) << '\n';
  out.Commit();

  std::ofstream& script = out.Open("overlay.gp");
  script << "set terminal pngcairo size 1200,900\nset output '" << out.External("overlay.png").string() << "'\n"
         << "set datafile separator ','\nset key top right\nset xlabel 'lateral offset x_0 (m)'\n"
         << "set ylabel 'minimal start y_0 (m)'\nset title 'Closed-form boundary (lines) and Ipopt minimal starts (points)'\n"
         << "plot '" << out.Final("boundaries.csv").string() << "' skip 1 u 3:4 w l lc rgb '#888888' t 'eq. 7, each (a, v)', \\\n"
         << "     '" << out.Final("overlay.csv").string() << "' skip 1 u 3:5 w p pt 7 ps 0.8 lc rgb '#d62728' t 'Ipopt'\n";
  script.flush();
  ex::RunGnuplot(out.Pending("overlay.gp"));
  out.Commit();

  std::printf("\n%zu cases, %d failures, max relative error %.2e (%s), total solve time %.1f s\n", rows.size(),
              failures, max_rel, worst ? (worst->check + " " + worst->label).c_str() : "-", total_time);
  std::printf("wrote %s, %s, %s\n", out.Final("cases.csv").string().c_str(), out.Final("summary.json").string().c_str(),
              out.Final("overlay.png").string().c_str());
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("validate_avoid_set");
  cli.AddValue("out", "out/validate_avoid_set", "output directory");
  cli.AddValue("intervals", "200", "transcription intervals");
  cli.AddSwitch("quick", "a 2 x 2 x 3 corner grid instead of the full 4 x 4 x 11");
  return ex::RunProgram("validate_avoid_set", cli, argc, argv, Run);
}
