// WCERT tables and WCMMD maps (paper Algorithm 1, Figs. 4 and 5).
//
//   wcert_table --config {kinematic,ri,ri_drag,ri_drag_delay,all} [--out DIR] [--delay S]
//               [--a-min .. --a-max .. --a-step ..] [--v-min .. --v-max .. --v-step ..] [--threads N]
//               [--airspeed-max S --airspeed-step S --directions N --boundary-points N --compensate-drag]
//               [--r-min R] [--start-acceleration A]
//
// The defaults are the paper's case (quadrotor at rest, head-on, boundary apex). With
// --airspeed-max above 0 the tables also cover flight at air speeds 0..S (the worst of N
// air-velocity headings and of the boundary points per node), for the paper's maneuver or the
// drag-compensating one; the maps then show the worst over the air speeds. With
// --start-acceleration above 0 each node is also the worst over starts out of trim,
// accelerating at A m/s^2 against, across and along the air velocity (WcertTable::start_acceleration).
//
// Writes DIR/wcert_<config>.csv and .json (the table encounter --wcert-table loads),
// DIR/summary.json (per configuration: min and max WCERT, WCMMD at the four grid corners, wall
// time) and DIR/wcmmd_<config>.png, DIR/wcert_<config>.png (colour maps with labelled contours).
#include <heliguard/common/parallel.h>
#include <heliguard/reach/avoid_set.h>
#include <heliguard/safety/wcert_table.h>
#include <heliguard/wcert/compute_table.h>
#include <heliguard/wcert/wcert.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/cli.h"
#include "support/output.h"

namespace {

namespace hs = heliguard::safety;
namespace ex = heliguard::examples;
namespace hwcert = heliguard::wcert;

// The table as gnuplot grid data: one block per a_max, blank lines between (v, a, WCERT, WCMMD),
// the worst over the air speeds.
void WriteGrid(std::ofstream& out, const hs::WcertTable& t) {
  out << "# v_mps a_max_mps2 wcert_s wcmmd_m\n";
  for (int i = 0; i < t.grid.a_count(); ++i) {
    for (int j = 0; j < t.grid.v_count(); ++j) {
      int worst = 0;
      for (int k = 1; k < t.grid.s_count(); ++k) worst = t.At(i, j, k) > t.At(i, j, worst) ? k : worst;
      out << t.grid.v(j) << ' ' << t.grid.a(i) << ' ' << t.At(i, j, worst) << ' ' << t.Wcmmd(i, j, worst) << '\n';
    }
    out << '\n';
  }
}

void WriteMap(std::ofstream& gp, ex::OutputDir& out, const std::string& data, const std::string& png,
              const std::string& title, int column, const std::string& unit) {
  const std::string f = out.Final(data).string();
  gp << "reset\nset terminal pngcairo size 900,700\nset output '" << out.External(png).string() << "'\n"
     << "set title '" << title << "' noenhanced\nset xlabel 'relative speed v (m/s)'\nset ylabel 'a_{max} (m/s^2)'\n"
     << "set cblabel '" << unit << "'\nset view map\nset contour base\nset cntrparam levels auto 8\n"
     << "set cntrlabel onecolor format '%.3g' font ',9' start 15 interval 60\nset key off\n"
     << "set xrange [*:*] noextend\nset yrange [*:*] noextend\n"
     << "splot '" << f << "' u 1:2:" << column << " w pm3d nocontour, '" << f << "' u 1:2:" << column
     << " w l lc rgb 'black' nosurface, '" << f << "' u 1:2:" << column << " w labels nosurface\n";
}

int Run(const ex::CommandLine& cli) {
  hs::WcertGrid grid{cli.Number("a-min", 0.0, 100.0, true), cli.Number("a-max", 0.0, 100.0, true),
                     cli.Number("a-step", 0.0, 100.0, true), cli.Number("v-min", 0.0, 1000.0, true),
                     cli.Number("v-max", 0.0, 1000.0, true), cli.Number("v-step", 0.0, 1000.0, true),
                     0.0, cli.Number("airspeed-max", 0.0, 200.0), cli.Number("airspeed-step", 0.0, 200.0, true)};
  grid.Validate();
  const hwcert::WcertCoverage coverage{grid.s_max > 0.0 ? cli.Integer("directions", 2, 360) : 1,
                                   cli.Integer("boundary-points", 1, 1000), cli.Switch("compensate-drag"),
                                   cli.Number("max-wcert", 0.0, 60.0, true), cli.Number("r-min", 0.0, 1e4, true),
                                   cli.Number("start-acceleration", 0.0, 30.0)};
  const double delay = cli.Number("delay", 0.0, 60.0);
  const int threads = cli.Integer("threads", 1, 256);
  std::vector<hs::WcertConfiguration> configs;
  if (cli.String("config") == "all") {
    configs = {hs::WcertConfiguration::kKinematic, hs::WcertConfiguration::kRotationalInertia,
               hs::WcertConfiguration::kRotationalInertiaDrag, hs::WcertConfiguration::kRotationalInertiaDragDelay};
  } else {
    configs = {hs::ParseConfiguration(cli.String("config"))};
  }

  ex::OutputDir out(cli.String("out"));
  nlohmann::ordered_json summary;
  struct Done {
    std::string name;
    bool wcert_map;
  };
  std::vector<Done> maps;
  double total_wall = 0.0;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    const hs::WcertConfiguration c = configs[k];
    const char* name = hs::ConfigurationName(c);
    const double dt = (c == hs::WcertConfiguration::kRotationalInertia || c == hs::WcertConfiguration::kKinematic) ? 0.02 : 0.05;
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    heliguard::common::Progress progress(name, grid.a_count() * grid.v_count() * grid.s_count(), 0, "cells");
    const hs::WcertTable table = hwcert::ComputeWcertTable(
        c, grid, dt, delay, threads, [&](int done, int) { progress.Update(done); }, hwcert::WcertMethod::kFast, coverage);
    const double wall = elapsed();
    total_wall += wall;
    const std::string stem = std::string("wcert_") + name;
    table.Write(out.External(stem + ".csv"), out.External(stem + ".json"), stem + ".csv");
    WriteGrid(out.Open(stem + "_grid.dat"), table);
    const auto [lo, hi] = std::minmax_element(table.wcert.begin(), table.wcert.end());
    const int na = grid.a_count() - 1, nv = grid.v_count() - 1;
    summary[name] = {{"wcert_min_s", *lo}, {"wcert_max_s", *hi}, {"dt_s", dt}, {"delay_s", table.delay},
                     {"wall_time_s", wall},
                     {"wcmmd_m", {{"a_min_v_min", table.Wcmmd(0, 0)}, {"a_min_v_max", table.Wcmmd(0, nv)},
                                  {"a_max_v_min", table.Wcmmd(na, 0)}, {"a_max_v_max", table.Wcmmd(na, nv)}}}};
    std::printf("%-14s WCERT %.2f..%.2f s; WCMMD (a_min, v_max) %.0f m, (a_max, v_min) %.0f m; %.1f s\n", name, *lo,
                *hi, table.Wcmmd(0, nv), table.Wcmmd(na, 0), wall);
    maps.push_back({name, c == hs::WcertConfiguration::kRotationalInertia || c == hs::WcertConfiguration::kRotationalInertiaDrag});
  }
  // Beyond the paper's head-on case: the worst WCERT over the 120-point boundary grid (60 headings
  // per branch; by symmetry one branch suffices) at the grid's corners.
  nlohmann::ordered_json boundary = nlohmann::ordered_json::array();
  for (hs::WcertConfiguration c : configs) {
    if (c != hs::WcertConfiguration::kRotationalInertia && c != hs::WcertConfiguration::kRotationalInertiaDrag) continue;
    const hwcert::WcertSearch search(c, {}, {}, coverage.min_separation);
    const double dt = c == hs::WcertConfiguration::kRotationalInertia ? 0.02 : 0.05;
    for (double a : {grid.a_min, grid.a_max}) {
      for (double v : {grid.v_min, grid.v_max}) {
        const double th_c = heliguard::reach::AvoidSet(a, coverage.min_separation).CriticalAngle(v);
        double worst = -1.0, worst_th = 0.0;
        for (int k = 0; k < 60; ++k) {
          const double th = th_c * k / 59.0;
          const double w = search.FastSearch(a, v, th, dt, coverage.max_wcert);
          if (w > worst) worst = w, worst_th = th;
        }
        const double head_on = search.FastSearch(a, v, th_c, dt, coverage.max_wcert);
        boundary.push_back({{"configuration", hs::ConfigurationName(c)}, {"a_max_mps2", a}, {"v_mps", v},
                            {"head_on_wcert_s", head_on}, {"worst_wcert_s", worst},
                            {"worst_theta_over_theta_c", worst_th / th_c}});
        std::printf("  %-8s a %4.1f v %5.1f: head-on WCERT %.2f s, worst over the boundary %.2f s at th = %.2f th_c\n",
                    hs::ConfigurationName(c), a, v, head_on, worst, worst_th / th_c);
      }
    }
  }
  summary["boundary_grid_worst_case"] = boundary;
  summary["total_wall_time_s"] = total_wall;
  summary["threads"] = threads;
  out.Open("summary.json") << summary.dump(2) << '\n';
  out.Commit();

  std::ofstream& gp = out.Open("maps.gp");
  char r_min_text[32];
  std::snprintf(r_min_text, sizeof r_min_text, "%g", coverage.min_separation);
  char cruise[160] = "";
  if (grid.s_max > 0.0) {
    std::snprintf(cruise, sizeof cruise, ", worst over air speeds 0-%g m/s, %d headings, %d boundary points%s",
                  grid.s_max, coverage.directions, coverage.boundary_points,
                  coverage.compensate_drag ? ", drag-compensating maneuver" : "");
  }
  for (const Done& d : maps) {
    const std::string grid_data = "wcert_" + d.name + "_grid.dat";
    WriteMap(gp, out, grid_data, "wcmmd_" + d.name + ".png",
             "WCMMD (m), " + d.name + ", r_min = " + r_min_text + " m" + cruise, 4, "m");
    if (d.wcert_map) WriteMap(gp, out, grid_data, "wcert_" + d.name + ".png", "WCERT (s), " + d.name + cruise, 3, "s");
  }
  gp.flush();
  ex::RunGnuplot(out.Pending("maps.gp"));
  out.Commit();
  std::printf("tables and maps in %s (%.1f s of computation on %d threads)\n", cli.String("out").c_str(), total_wall,
              threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("wcert_table");
  cli.AddValue("config", "all", "kinematic, ri, ri_drag, ri_drag_delay or all");
  cli.AddValue("out", "out/wcert_table", "output directory");
  cli.AddValue("delay", "2", "ADS-B delay of ri_drag_delay, s");
  cli.AddValue("a-min", "5", "smallest a_max, m/s^2");
  cli.AddValue("a-max", "15", "largest a_max, m/s^2");
  cli.AddValue("a-step", "0.5", "a_max step, m/s^2");
  cli.AddValue("v-min", "50", "smallest relative speed, m/s");
  cli.AddValue("v-max", "100", "largest relative speed, m/s");
  cli.AddValue("v-step", "2.5", "relative speed step, m/s");
  cli.AddValue("airspeed-max", "0", "largest air speed of the ownship when the maneuver starts, m/s (0: at rest only)");
  cli.AddValue("airspeed-step", "5", "air speed step, m/s");
  cli.AddValue("directions", "12", "air-velocity headings per node (with --airspeed-max above 0)");
  cli.AddValue("boundary-points", "1", "boundary points per node, th from 0 to th_c (1: th_c alone, the paper's)");
  cli.AddValue("max-wcert", "5", "largest WCERT searched, s (a node that needs more fails the table)");
  cli.AddValue("r-min", "20", "r_min, the separation the maneuvers keep, m");
  cli.AddValue("start-acceleration", "0",
               "also start accelerating at this against, across and along the air velocity, m/s^2 (0: trim only)");
  cli.AddSwitch("compensate-drag", "the drag-compensating maneuver (SafetyParams::compensate_drag)");
  cli.AddValue("threads", std::to_string(std::max(1u, std::thread::hardware_concurrency())), "worker threads");
  return ex::RunProgram("wcert_table", cli, argc, argv, Run);
}
