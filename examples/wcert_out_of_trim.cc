// How far a flight-condition WCERT table, computed from starts in level trim, falls short for a
// maneuver that starts out of trim: a second maneuver's start while the waypoint controller
// brakes the quadrotor back to cruise, or turns it back to its route.
//
//   wcert_out_of_trim [--table campaign/data/wcert/wcert_ri_drag.json] [--accelerations 4,8,12]
//                     [--a-stride 5] [--v-stride 4] [--airspeed-stride 1] [--threads N] [--out DIR]
//
// At every a-stride-th a_max, v-stride-th relative speed and airspeed-stride-th air speed of the
// table's grid (the last of each included), the search of the table (wcert::WcertSearch, the same
// headings and boundary points, the table's maneuver and r_min) is run from starts accelerating at
// each magnitude given, against the air velocity (braking), across it either way and along it
// (WcertCondition::acceleration); a start whose force with the drag is beyond the thrust's is
// left out (the vehicle cannot be in it). Writes DIR/out_of_trim.csv (one row per node and
// magnitude: the table's WCERT, the worst out of trim, the excess, the searches that reached the
// table's max_wcert and are counted at it), DIR/summary.json (the largest
// excess per magnitude, and where) and DIR/excess.png (excess against air speed) from the CSV.
#include <heliguard/common/parallel.h>
#include <heliguard/reach/avoid_set.h>
#include <heliguard/safety/wcert_table.h>
#include <heliguard/wcert/wcert.h>

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/cli.h"
#include "support/output.h"

namespace {

namespace hs = heliguard::safety;
namespace ex = heliguard::examples;
namespace hwcert = heliguard::wcert;

struct Node {
  double a, v, s;
  double table;                  // the table's WCERT, s
  std::vector<double> worst;     // per magnitude: the largest WCERT out of trim, s (-1: no start feasible)
  std::vector<int> infeasible;   // per magnitude: starts left out
  std::vector<int> at_bound;     // per magnitude: searches that found no WCERT up to the table's max_wcert
};

int Run(const ex::CommandLine& cli) {
  const std::vector<double> magnitudes = cli.Numbers("accelerations", 3);
  for (double m : magnitudes) {
    if (!(m > 0.0 && m <= 30.0)) throw ex::UsageError("--accelerations: each must be in (0, 30] m/s^2");
  }
  const int a_stride = cli.Integer("a-stride", 1, 1000), v_stride = cli.Integer("v-stride", 1, 1000);
  const int s_stride = cli.Integer("airspeed-stride", 1, 1000);
  const int threads = cli.Integer("threads", 1, 256);
  const hs::WcertTable table = hs::WcertTable::Read(cli.String("table"));
  const hs::WcertGrid& g = table.grid;
  std::vector<Node> nodes;
  auto strided = [](int count, int stride) {
    std::vector<int> picks;
    for (int n = 0; n < count; n += stride) picks.push_back(n);
    if (picks.back() != count - 1) picks.push_back(count - 1);
    return picks;
  };
  for (int i : strided(g.a_count(), a_stride)) {
    for (int j : strided(g.v_count(), v_stride)) {
      for (int k : strided(g.s_count(), s_stride)) {
        nodes.push_back({g.a(i), g.v(j), g.s(k), table.At(i, j, k), {}, {}, {}});
      }
    }
  }
  const hwcert::WcertSearch search(table.configuration == hs::WcertConfiguration::kRotationalInertiaDragDelay
                                       ? hs::WcertConfiguration::kRotationalInertiaDrag
                                       : table.configuration,
                                   {}, {}, table.r_min);
  heliguard::common::Progress progress("out of trim", static_cast<long>(nodes.size()), 0, "nodes");
  std::atomic<long> done{0};
  heliguard::common::ParallelFor(
      nodes.size(), threads,
      [&](std::size_t n) {
        Node& node = nodes[n];
        const double th_c = heliguard::reach::AvoidSet(node.a, table.r_min).CriticalAngle(node.v);
        const int directions = node.s > 0.0 ? table.directions : 1;
        for (double m : magnitudes) {
          double worst = -1.0;
          int infeasible = 0, at_bound = 0;
          for (int d = 0; d < directions; ++d) {
            const double heading = 2.0 * std::numbers::pi * d / directions;
            // Against the air velocity, across it (both ways) and along it.
            for (const hwcert::WcertCondition& condition :
                 hwcert::OutOfTrimStarts(search.quad(), node.s, heading, table.compensate_drag, m, &infeasible)) {
              for (int b = 0; b < table.boundary_points; ++b) {
                const double theta = table.boundary_points == 1 ? th_c : th_c * b / (table.boundary_points - 1);
                // Beyond the search's bound, the bound (counted): the excess is then at least what
                // is shown.
                double w = table.max_wcert;
                try {
                  w = search.FastSearch(node.a, node.v, theta, table.dt, table.max_wcert, condition);
                } catch (const std::runtime_error&) {
                  ++at_bound;
                }
                worst = std::max(worst, w);
              }
            }
          }
          node.worst.push_back(worst);
          node.infeasible.push_back(infeasible);
          node.at_bound.push_back(at_bound);
        }
        done.fetch_add(1);
      },
      [&] { progress.Update(done.load()); }, std::chrono::milliseconds(200));

  ex::OutputDir out(cli.String("out"));
  std::ofstream& csv = out.Open("out_of_trim.csv");
  csv << "a_max_mps2,v_mps,airspeed_mps,acceleration_mps2,table_wcert_s,out_of_trim_wcert_s,excess_s,"
         "starts_infeasible,searches_at_bound\n";
  nlohmann::ordered_json worst = nlohmann::ordered_json::array();
  long at_bound = 0;
  for (std::size_t q = 0; q < magnitudes.size(); ++q) {
    const Node* arg = nullptr;
    for (const Node& node : nodes) {
      char row[200];
      const double excess = node.worst[q] < 0.0 ? 0.0 : node.worst[q] - node.table;
      std::snprintf(row, sizeof row, "%g,%g,%g,%g,%.3f,%.3f,%.3f,%d,%d\n", node.a, node.v, node.s, magnitudes[q],
                    node.table, node.worst[q], excess, node.infeasible[q], node.at_bound[q]);
      at_bound += node.at_bound[q];
      csv << row;
      if (node.worst[q] >= 0.0 && (!arg || node.worst[q] - node.table > arg->worst[q] - arg->table)) arg = &node;
    }
    if (!arg) continue;
    worst.push_back({{"acceleration_mps2", magnitudes[q]}, {"largest_excess_s", arg->worst[q] - arg->table},
                     {"a_max_mps2", arg->a}, {"v_mps", arg->v}, {"airspeed_mps", arg->s},
                     {"table_wcert_s", arg->table}, {"out_of_trim_wcert_s", arg->worst[q]}});
    std::printf("braking/turning at %4.1f m/s^2: largest excess %.2f s (table %.2f s, out of trim %.2f s) at a_max %g, "
                "v %g, air speed %g m/s\n",
                magnitudes[q], arg->worst[q] - arg->table, arg->table, arg->worst[q], arg->a, arg->v, arg->s);
  }
  csv.flush();
  nlohmann::ordered_json summary;
  summary["table"] = cli.String("table");
  summary["nodes"] = nodes.size();
  summary["largest_excess"] = worst;
  summary["searches_at_bound"] = at_bound;
  out.Open("summary.json") << summary.dump(2) << '\n';
  out.Commit();

  std::ofstream& gp = out.Open("excess.gp");
  const std::string data = out.Final("out_of_trim.csv").string();
  gp << "set terminal pngcairo size 900,600\nset output '" << out.External("excess.png").string() << "'\n"
     << "set datafile separator ','\nset key top left\nset grid\n"
     << "set title 'WCERT out of trim less the table (in trim), every node searched' noenhanced\n"
     << "set xrange [-2:*]\nset xlabel 'air speed at the start (m/s)'\nset ylabel 'excess (s)'\n"
     << "plot for [q=1:" << magnitudes.size() << "] '" << data << "' skip 1 u ($4 == word('";
  for (std::size_t q = 0; q < magnitudes.size(); ++q) gp << (q ? " " : "") << magnitudes[q];
  gp << "', q) + 0 ? $3 + 0.4 * (q - 2) : 1/0):7 w p pt 7 ps 0.6 t sprintf('%s m/s^2', word('";
  for (std::size_t q = 0; q < magnitudes.size(); ++q) gp << (q ? " " : "") << magnitudes[q];
  gp << "', q))\n";
  gp.flush();
  ex::RunGnuplot(out.Pending("excess.gp"));
  out.Commit();
  std::printf("%ld searches found no WCERT up to %g s (counted at it); results in %s\n", at_bound, table.max_wcert,
              cli.String("out").c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("wcert_out_of_trim");
  cli.AddValue("table", "campaign/data/wcert/wcert_ri_drag.json", "the flight-condition table (its .json)");
  cli.AddValue("accelerations", "4,8,12", "three start accelerations, m/s^2");
  cli.AddValue("a-stride", "5", "every n-th a_max of the table's grid (the last too)");
  cli.AddValue("v-stride", "4", "every n-th relative speed of the table's grid (the last too)");
  cli.AddValue("airspeed-stride", "1", "every n-th air speed of the table's grid (the last too)");
  cli.AddValue("out", "out/wcert_out_of_trim", "output directory");
  cli.AddValue("threads", std::to_string(std::max(1u, std::thread::hardware_concurrency())), "worker threads");
  return ex::RunProgram("wcert_out_of_trim", cli, argc, argv, Run);
}
