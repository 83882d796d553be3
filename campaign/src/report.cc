// The campaign's report files; the figures' columns come from the row field list.
#include <heliguard/campaign/report.h>

#include <heliguard/campaign/results.h>
#include <heliguard/common/output_dir.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

namespace heliguard::campaign {

std::string SummaryText(const Summary& s) {
  std::string text;
  char line[256];
  const auto add = [&](int n) { text.append(line, static_cast<std::size_t>(std::min<int>(n, sizeof line - 1))); };
  add(std::snprintf(line, sizeof line, "  violations %ld: rate %.3g, 95 %% Clopper-Pearson [%.3g, %.3g]\n",
                    s.violations, s.violation_rate, s.rate_lower, s.rate_upper));
  if (s.violations > 0) {
    add(std::snprintf(line, sizeof line,
                      "    %ld with the estimated relative state off by more than the inflation at an activation "
                      "(noise), %ld within it but on the other side of the helicopter's path (noise: the maneuver "
                      "dodged the wrong way), %ld neither (logic)\n",
                      s.noise_violations, s.side_flip_violations,
                      s.violations - s.noise_violations - s.side_flip_violations));
  }
  add(std::snprintf(line, sizeof line,
                    "  within r_min in 3-D %ld: 95 %% Clopper-Pearson [%.3g, %.3g]; smallest 3-D separation %.1f m\n",
                    s.violations_3d, s.rate_3d_lower, s.rate_3d_upper, s.min_separation_3d_min));
  add(std::snprintf(line, sizeof line, "  minimum horizontal separation: min %.1f m", s.min_separation_min));
  for (const auto& [q, m] : s.min_separation_quantiles) add(std::snprintf(line, sizeof line, ", q%g %.1f m", q, m));
  add(std::snprintf(line, sizeof line,
                    "\n  safety mode used in %ld encounters; mean navigation delay %.2f s (%.2f s when used)\n",
                    s.with_activation, s.mean_navigation_delay, s.mean_navigation_delay_active));
  if (s.not_arrived > 0) {
    add(std::snprintf(line, sizeof line, "  %ld quadrotors did not reach their waypoint within the run\n",
                      s.not_arrived));
  }
  add(std::snprintf(line, sizeof line,
                    "  ASTM F3442 events: NMAC %ld (95 %% [%.3g, %.3g]), loss of well clear %ld (95 %% [%.3g, %.3g])\n",
                    s.near_mid_air_collisions, s.near_mid_air_collision_rate.lower,
                    s.near_mid_air_collision_rate.upper, s.well_clear_losses, s.well_clear_loss_rate.lower,
                    s.well_clear_loss_rate.upper));
  if (s.unmitigated_encounters > 0) {
    const Ratio& n = s.near_mid_air_collision_risk_ratio;
    const Ratio& w = s.well_clear_risk_ratio;
    add(std::snprintf(line, sizeof line, "  unmitigated (%ld encounters): NMAC %ld, loss of well clear %ld\n",
                      s.unmitigated_encounters, s.unmitigated_near_mid_air_collisions,
                      s.unmitigated_well_clear_losses));
    add(std::snprintf(line, sizeof line,
                      "  risk ratio: NMAC %.3g (95 %% [%.3g, %.3g]), loss of well clear %.3g (95 %% [%.3g, %.3g])\n",
                      n.ratio, n.lower, n.upper, w.ratio, w.lower, w.upper));
  }
  return text;
}

Summary WriteReport(const std::filesystem::path& dir, const ReportHeader& header, const std::vector<EncounterRow>& rows) {
  const Summary s = Summarize(rows);
  common::OutputDir out(dir);
  std::ofstream& csv = out.Open("encounters.csv");
  csv << RowHeader() << '\n';
  for (const EncounterRow& r : rows) csv << FormatRow(r) << '\n';

  nlohmann::ordered_json separation = {{"min", s.min_separation_min}};
  for (const auto& [q, m] : s.min_separation_quantiles) {
    char key[32];
    std::snprintf(key, sizeof key, "q%g", q);
    separation[key] = m;
  }
  nlohmann::ordered_json summary = {
      {"campaign", header.identity},
      {"model", ModelName(header.model)},
      {"seed", header.seed},
      {"wcert", header.wcert_source},
      {"encounters", s.encounters},
      {"violations", s.violations},
      {"violation_rate", s.violation_rate},
      {"noise_violations", s.noise_violations},
      {"side_flip_violations", s.side_flip_violations},
      {"logic_violations", s.violations - s.noise_violations - s.side_flip_violations},
      {"violation_rate_ci95", {s.rate_lower, s.rate_upper}},
      {"violations_3d", s.violations_3d},
      {"violation_3d_rate_ci95", {s.rate_3d_lower, s.rate_3d_upper}},
      {"min_separation_3d_min_m", s.min_separation_3d_min},
      {"with_activation", s.with_activation},
      {"min_separation_m", separation},
      {"mean_navigation_delay_s", s.mean_navigation_delay},
      {"mean_navigation_delay_with_activation_s", s.mean_navigation_delay_active},
      {"not_arrived", s.not_arrived},
      {"nmac", s.near_mid_air_collisions},
      {"nmac_rate_ci95", {s.near_mid_air_collision_rate.lower, s.near_mid_air_collision_rate.upper}},
      {"well_clear_lost", s.well_clear_losses},
      {"well_clear_loss_rate_ci95", {s.well_clear_loss_rate.lower, s.well_clear_loss_rate.upper}},
  };
  if (s.unmitigated_encounters > 0) {
    // A ratio or bound that is infinite or undefined (no unmitigated event) is written as null.
    const auto ratio = [](const Ratio& r) {
      return nlohmann::ordered_json{{"ratio", r.ratio}, {"ci95", {r.lower, r.upper}}};
    };
    summary["unmitigated"] = {
        {"encounters", s.unmitigated_encounters},
        {"nmac", s.unmitigated_near_mid_air_collisions},
        {"nmac_rate_ci95",
         {s.unmitigated_near_mid_air_collision_rate.lower, s.unmitigated_near_mid_air_collision_rate.upper}},
        {"well_clear_lost", s.unmitigated_well_clear_losses},
        {"well_clear_loss_rate_ci95",
         {s.unmitigated_well_clear_loss_rate.lower, s.unmitigated_well_clear_loss_rate.upper}},
        {"nmac_risk_ratio", ratio(s.near_mid_air_collision_risk_ratio)},
        {"well_clear_risk_ratio", ratio(s.well_clear_risk_ratio)},
    };
  }
  out.Open("summary.json") << summary.dump(2) << '\n';
  out.Commit();

  const auto col = [](const char* name) { return std::to_string(RowColumn(name)); };
  std::ofstream& gp = out.Open("plots.gp");
  const std::string data = out.Final("encounters.csv").string();
  gp << "set datafile separator ','\nset terminal pngcairo size 900,600\nset grid\n"
     << "set output '" << out.External("min_separation.png").string() << "'\n"
     << "set title 'Minimum horizontal separation, " << s.encounters << " encounters (" << ModelName(header.model)
     << " model)'\nset xlabel 'minimum separation (m)'\nset ylabel 'encounters'\nbinwidth = 5\n"
     << "bin(x) = binwidth * floor(x / binwidth) + binwidth / 2.0\nset boxwidth binwidth\nset style fill solid 0.5\n"
     << "set arrow 1 from " << header.r_min << ", graph 0 to " << header.r_min << ", graph 1 nohead lw 2 lc rgb 'red'\n"
     // Left of the line, in front of the bars: the histogram's tallest bins are just right of it.
     << "set label 1 'r_min' at " << header.r_min - 2 << ", graph 0.95 right front tc rgb 'red' noenhanced\n"
     << "plot '" << data << "' skip 1 u (bin($" << col("min_separation_m")
     << ")):(1.0) smooth freq w boxes lc rgb '#1f77b4' notitle\n"
     << "unset arrow 1\nunset label 1\n"
     << "set output '" << out.External("violations.png").string() << "'\n"
     << "set title 'Encounters by relative course and closing speed (red: separation below r_min)' noenhanced\n"
     << "set xlabel 'relative course, helicopter minus quadrotor (deg)'\nset ylabel 'closing speed (m/s)'\n"
     << "set key outside right\n"
     << "plot '" << data << "' skip 1 u " << col("relative_course_deg") << ":" << col("closing_speed_mps")
     << " w p pt 7 ps 0.3 lc rgb '#9fb7d0' t 'encounters'";
  // gnuplot refuses a series without a point: the empty ones are left out.
  if (s.violations > 0) {
    gp << ", \\\n     '' skip 1 u " << col("relative_course_deg") << ":($" << col("violation") << " > 0 ? $"
       << col("closing_speed_mps") << " : 1/0) w p pt 7 ps 1.0 lc rgb 'red' t 'violations'";
  }
  gp << "\nset output '" << out.External("navigation_delay.png").string() << "'\n"
     << "set title 'Navigation delay of the encounters with an activation (" << s.with_activation << ")'\n"
     << "set xlabel 'extra flight time to the waypoint (s)'\nset ylabel 'encounters'\nunset key\nbinwidth = 1\n"
     << "set boxwidth binwidth\n";
  if (s.with_activation > 0) {
    // Every row is binned (smooth freq needs defined x); only those with an activation count.
    gp << "plot '" << data << "' skip 1 u (bin($" << col("navigation_delay_s") << ")):($" << col("activations")
       << " > 0 ? 1.0 : 0.0) smooth freq w boxes lc rgb '#2ca02c' notitle\n";
  } else {
    gp << "set label 1 'no encounter used the safety mode' at graph 0.3, graph 0.5\nplot [0:1] [0:1] -1 notitle\n";
  }
  gp.flush();
  common::RunGnuplot(out.Pending("plots.gp"));
  out.Commit();
  return s;
}

}  // namespace heliguard::campaign
