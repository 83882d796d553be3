// Encounter generation (both models), flying one encounter, the result rows and the summary.
#include <heliguard/campaign/campaign.h>

#include <heliguard/campaign/statistics.h>
#include <heliguard/dynamics/intruder.h>
#include <heliguard/dynamics/random.h>
#include <heliguard/dynamics/wind.h>
#include <heliguard/sim/encounter_runner.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace heliguard::campaign {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// SplitMix64's finalizer: a well-mixed 64-bit function of its input.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double Draw(const Range& r, dynamics::GaussianNoise& rng) { return r.lo + (r.hi - r.lo) * rng.Uniform(); }

Eigen::Vector2d Unit(double course_deg) { return {std::cos(course_deg * kDeg), std::sin(course_deg * kDeg)}; }

// A unit vector perpendicular to v (to its left), or to `fallback` when v is too short.
Eigen::Vector2d Normal(const Eigen::Vector2d& v, const Eigen::Vector2d& fallback) {
  const Eigen::Vector2d u = v.norm() > 1e-6 ? v.normalized() : fallback.normalized();
  return {-u.y(), u.x()};
}

void CheckRange(const char* name, const Range& r, double lo, double hi) {
  if (!(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi && r.lo >= lo && r.hi <= hi)) {
    std::ostringstream msg;
    msg << "CampaignParams." << name << " = [" << r.lo << ", " << r.hi << "] is out of range: must be a range within ["
        << lo << ", " << hi << "]";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

const char* ModelName(ModelKind m) { return m == ModelKind::kAssumption ? "assumption" : "rotorcraft"; }

ModelKind ParseModel(const std::string& name) {
  if (name == "assumption") return ModelKind::kAssumption;
  if (name == "rotorcraft") return ModelKind::kRotorcraft;
  throw std::invalid_argument("model '" + name + "' is not known: must be assumption or rotorcraft");
}

void CampaignParams::Validate() const {
  CheckRange("helicopter_speed", helicopter_speed, 0.0, 150.0);
  CheckRange("relative_course", relative_course, -360.0, 360.0);
  CheckRange("miss_distance", miss_distance, -1e4, 1e4);
  CheckRange("cpa_time", cpa_time, 1.0, 600.0);
  CheckRange("quad_speed", quad_speed, 0.5, 50.0);
  CheckRange("latency", latency, 0.0, 10.0);
  CheckRange("position_sigma", position_sigma, 0.0, 100.0);
  CheckRange("wind_speed", wind_speed, 0.0, 30.0);
  CheckRange("max_acceleration", max_acceleration, 0.1, 50.0);
  CheckRange("vertical_miss", vertical_miss, -1e4, 1e4);
  if (!(std::isfinite(altitude) && altitude > 0.0 && after_cpa >= 0.0 && margin > 0.0 && inflation >= 0.0 &&
        inflation_sigmas >= 0.0 && std::isfinite(inflation) && std::isfinite(inflation_sigmas) &&
        risk_budget >= 0.0 && risk_budget < 1.0 &&
        std::isfinite(gps_correlation_time) && gps_correlation_time >= 0.0)) {
    throw std::invalid_argument(
        "CampaignParams: altitude and margin must be > 0, after_cpa, inflation, inflation_sigmas and "
        "gps_correlation_time finite and >= 0, risk_budget in [0, 1)");
  }
  if (!(std::isfinite(min_separation) && min_separation > 0.0 && min_separation <= 1e3)) {
    std::ostringstream msg;
    msg << "CampaignParams.min_separation = " << min_separation << " m is out of range: must be in (0, 1000]";
    throw std::invalid_argument(msg.str());
  }
  if (!(std::isfinite(step) && step > 0.0 && step <= 0.002)) {
    throw std::invalid_argument("CampaignParams.step must be in (0, 0.002] s (one controller period at most)");
  }
  if (maneuvering) {
    const double a = maneuvering->params().max_acceleration;
    if (max_acceleration.lo != a || max_acceleration.hi != a) {
      std::ostringstream msg;
      msg << "CampaignParams: the maneuvering set is for a_max " << a << " m/s^2 alone, the campaign draws ["
          << max_acceleration.lo << ", " << max_acceleration.hi << "] (set max_acceleration=" << a << ',' << a << ")";
      throw std::invalid_argument(msg.str());
    }
    if (maneuvering->params().min_separation != min_separation) {
      std::ostringstream msg;
      msg << "CampaignParams: the maneuvering set is for r_min " << maneuvering->params().min_separation
          << " m, the campaign keeps " << min_separation << " m";
      throw std::invalid_argument(msg.str());
    }
    if (latency_mode != safety::LatencyMode::kPropagateByAge) {
      throw std::invalid_argument("CampaignParams: the maneuvering set needs latency_mode kPropagateByAge");
    }
  }
  if (model == ModelKind::kRotorcraft && !rotorcraft) {
    throw std::invalid_argument("CampaignParams: the rotorcraft model needs its parameter file (rotorcraft)");
  }
  if (!kinematic) {
    if (!wcert_table) throw std::invalid_argument("CampaignParams: a WCERT table is needed unless kinematic");
    // Closing and air speeds outside the grid are flown by the out-of-grid policy and counted
    // (EncounterRow::outside_envelope); a_max is a setting, and must be in the table.
    const safety::WcertGrid& g = wcert_table->grid;
    if (max_acceleration.lo < g.a_min - 1e-9 || max_acceleration.hi > g.a(g.a_count() - 1) + 1e-9) {
      std::ostringstream msg;
      msg << "CampaignParams: the WCERT table covers a_max [" << g.a_min << ", " << g.a(g.a_count() - 1)
          << "] m/s^2, the campaign draws [" << max_acceleration.lo << ", " << max_acceleration.hi << "]";
      throw std::invalid_argument(msg.str());
    }
    if (wcert_table->r_min != min_separation) {
      std::ostringstream msg;
      msg << "CampaignParams: the WCERT table is for r_min " << wcert_table->r_min << " m, the campaign keeps "
          << min_separation << " m (compute one with wcert_table --r-min)";
      throw std::invalid_argument(msg.str());
    }
    if (wcert_table->compensate_drag != compensate_drag) {
      throw std::invalid_argument(std::string("CampaignParams: the WCERT table was computed for the ") +
                                  (wcert_table->compensate_drag ? "drag-compensating" : "paper's") +
                                  " maneuver, the campaign flies the " +
                                  (compensate_drag ? "drag-compensating" : "paper's") + " one");
    }
    for (std::size_t i = 0; i < widened_wcert_tables.size(); ++i) {
      const std::string why = safety::WidenedTableMismatch(widened_wcert_tables[i].get(), min_separation,
                                                           compensate_drag, max_acceleration.lo, max_acceleration.hi);
      if (!why.empty()) {
        throw std::invalid_argument("CampaignParams: widened_wcert_tables[" + std::to_string(i) + "]" + why);
      }
    }
    for (std::size_t i = 0; i < out_of_trim_tables.size(); ++i) {
      const std::string why = safety::OutOfTrimTableMismatch(out_of_trim_tables[i].get(), min_separation,
                                                             compensate_drag, max_acceleration.lo, max_acceleration.hi);
      if (!why.empty()) {
        throw std::invalid_argument("CampaignParams: out_of_trim_tables[" + std::to_string(i) + "]" + why);
      }
    }
  }
}

void ApplyRanges(const std::string& text, CampaignParams& p) {
  const std::pair<const char*, Range*> known[] = {
      {"helicopter_speed", &p.helicopter_speed}, {"relative_course", &p.relative_course},
      {"miss_distance", &p.miss_distance},       {"cpa_time", &p.cpa_time},
      {"quad_speed", &p.quad_speed},             {"latency", &p.latency},
      {"position_sigma", &p.position_sigma},     {"wind_speed", &p.wind_speed},
      {"max_acceleration", &p.max_acceleration}, {"vertical_miss", &p.vertical_miss}};
  std::vector<const Range*> seen;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find(';', at), text.size());
    const std::string item = text.substr(at, end - at);
    at = end + 1;
    if (item.empty()) continue;
    const std::size_t eq = item.find('='), comma = item.find(',');
    Range* target = nullptr;
    for (const auto& [name, range] : known) {
      if (eq != std::string::npos && item.substr(0, eq) == name) target = range;
    }
    char* stop = nullptr;
    const bool shaped = eq != std::string::npos && comma != std::string::npos && comma > eq + 1 && comma + 1 < item.size();
    const double lo = shaped ? std::strtod(item.c_str() + eq + 1, &stop) : NAN;
    const bool lo_ok = shaped && stop == item.c_str() + comma;
    const double hi = lo_ok ? std::strtod(item.c_str() + comma + 1, &stop) : NAN;
    if (target != nullptr && std::find(seen.begin(), seen.end(), target) != seen.end()) {
      throw std::invalid_argument("ranges: '" + item.substr(0, eq) + "' is given twice");
    }
    seen.push_back(target);
    if (target == nullptr || !lo_ok || stop != item.c_str() + item.size() || !std::isfinite(lo) || !std::isfinite(hi)) {
      std::string names;
      for (const auto& [name, range] : known) names += std::string(names.empty() ? "" : ", ") + name;
      throw std::invalid_argument("ranges: '" + item + "' must be NAME=LO,HI with NAME one of " + names);
    }
    *target = {lo, hi};
  }
}

std::uint64_t EncounterSeed(const CampaignParams& params, long index) {
  return Mix(Mix(params.seed) ^ static_cast<std::uint64_t>(index));
}

Encounter MakeEncounter(const CampaignParams& params, long index) {
  Encounter e;
  EncounterDraw& d = e.draw;
  d.index = index;
  d.seed = EncounterSeed(params, index);
  dynamics::GaussianNoise rng(d.seed);
  // The draws, always in this order: the settings, then the geometry.
  d.max_acceleration = Draw(params.max_acceleration, rng);
  d.quad_speed = Draw(params.quad_speed, rng);
  d.quad_course = 360.0 * rng.Uniform();
  d.latency = Draw(params.latency, rng);
  d.position_sigma = Draw(params.position_sigma, rng);
  d.wind_speed = Draw(params.wind_speed, rng);
  const double wind_course = 360.0 * rng.Uniform();
  const std::uint64_t noise_seed = Mix(d.seed ^ 0x5EEDull);

  sim::Scenario& sc = e.scenario;
  sc.name = std::string(ModelName(params.model)) + " encounter " + std::to_string(index);
  const Eigen::Vector2d own = d.quad_speed * Unit(d.quad_course);
  sc.start_ned = {0.0, 0.0, -params.altitude};
  sc.start_velocity_ned = {own.x(), own.y(), 0.0};
  sc.wind_ned = {d.wind_speed * std::cos(wind_course * kDeg), d.wind_speed * std::sin(wind_course * kDeg), 0.0};
  sc.hybrid.control.position.cruise_speed = d.quad_speed;
  sc.hybrid.safety.max_acceleration = d.max_acceleration;
  sc.hybrid.safety.min_separation = params.min_separation;
  sc.hybrid.safety.track.latency_mode = params.latency_mode;
  sc.hybrid.safety.max_latency = params.latency.hi;
  const double fixed_inflation = std::max(params.inflation, params.inflation_sigmas * d.position_sigma);
  sc.hybrid.safety.inflation = params.kinematic            ? 0.0
                                : params.risk_budget > 0.0 ? params.inflation
                                                           : fixed_inflation;
  sc.hybrid.safety.risk_budget = params.kinematic ? 0.0 : params.risk_budget;
  sc.hybrid.safety.own_position_sigma = d.position_sigma;
  sc.hybrid.safety.speed_quantum = params.speed_quantum;
  sc.hybrid.safety.compensate_drag = params.compensate_drag;
  sc.hybrid.safety.checked_exit = params.checked_exit;
  sc.hybrid.safety.widen_separation = params.widen_separation;
  sc.hybrid.safety.drag_limited_heading = params.drag_limited_heading;
  sc.hybrid.safety.vertical.enabled = params.vertical;
  sc.hybrid.safety.maneuvering = params.maneuvering;
  sc.hybrid.gps_sigma = d.position_sigma;
  sc.hybrid.gps_correlation_time = params.gps_correlation_time;
  sc.hybrid.step = params.step;
  sc.hybrid.seed = Mix(noise_seed + 1);
  sc.link.latency = d.latency;
  sc.link.position_sigma = d.position_sigma;
  sc.link.seed = Mix(noise_seed + 2);

  std::vector<double> up;  // a sampled rotorcraft's height relative to its height at the closest approach, m
  // The geometry, drawn again (from the same stream) until the aircraft start at least
  // kMinStartRange and twice r_min apart: a slow overtake drawn to pass at cpa_time may otherwise
  // start in formation, inside r_min, which no avoidance can help.
  const double start_range = std::max(kMinStartRange, 2.0 * params.min_separation);
  for (int attempt = 1;; ++attempt) {
    if (attempt > 1000) {
      throw std::runtime_error("MakeEncounter " + std::to_string(index) + ": no geometry starting " +
                               std::to_string(start_range) + " m apart in 1000 draws");
    }
    d.relative_course = Draw(params.relative_course, rng);
    const double heli_speed = Draw(params.helicopter_speed, rng);
    d.miss_distance = Draw(params.miss_distance, rng);
    d.cpa_time = Draw(params.cpa_time, rng);
    const double leg_time = d.cpa_time + params.after_cpa;
    sc.waypoint_ned = {own.x() * leg_time, own.y() * leg_time, -params.altitude};
    sc.duration = leg_time + params.margin;
    sc.intruders.clear();
    sc.recorded_intruders.clear();
    d.max_turn_rate = 0.0;
    const Eigen::Vector2d own_at_cpa = own * d.cpa_time;
    Eigen::Vector2d heli_at_start;
    up.clear();
    if (params.model == ModelKind::kAssumption) {
      const Eigen::Vector2d heli = heli_speed * Unit(d.quad_course + d.relative_course);
      const Eigen::Vector2d relative = own - heli;
      const Eigen::Vector2d at_cpa = own_at_cpa + d.miss_distance * Normal(relative, own);
      heli_at_start = at_cpa - heli * d.cpa_time;
      // A helicopter, in either model: its reports say rotorcraft.
      sc.intruders.push_back({"HELI", 0xA00001, {heli_at_start.x(), heli_at_start.y(), -params.altitude},
                              {heli.x(), heli.y(), 0.0}, false, dynamics::kEmitterRotorcraft});
      d.helicopter_speed = heli_speed;
      d.closing_speed = relative.norm();
    } else {
      // A sampled rotorcraft flight, turned and moved so that at cpa_time it flies the drawn
      // relative course past the quadrotor's undisturbed position at the drawn miss distance.
      const SampledTrack t = params.rotorcraft->SampleTrack(sc.duration + 1.0, rng, kRotorcraftMaxSpeed * 3600.0 / 1852.0);
      const auto k = static_cast<std::size_t>(std::floor(d.cpa_time));
      const double f = d.cpa_time - static_cast<double>(k);
      const Eigen::Vector2d p0(t.north_m[k], t.east_m[k]), p1(t.north_m[k + 1], t.east_m[k + 1]);
      const Eigen::Vector2d v_model = p1 - p0;  // the segment's velocity over its 1 s
      const double turn = (d.quad_course + d.relative_course) * kDeg - std::atan2(v_model.y(), v_model.x());
      const Eigen::Matrix2d rot = Eigen::Rotation2D<double>(turn).toRotationMatrix();
      const Eigen::Vector2d heli = rot * v_model;
      const Eigen::Vector2d relative = own - heli;
      const Eigen::Vector2d at_cpa = own_at_cpa + d.miss_distance * Normal(relative, own);
      const Eigen::Vector2d shift = at_cpa - rot * (p0 + f * v_model);
      std::vector<dynamics::TrackSample> samples;
      const double up_at_cpa = t.up_m[k] + f * (t.up_m[k + 1] - t.up_m[k]);
      for (std::size_t i = 0; i < t.north_m.size(); ++i) {
        const Eigen::Vector2d p = rot * Eigen::Vector2d(t.north_m[i], t.east_m[i]) + shift;
        // At the quadrotor's altitude; with `vertical`, moved below (after the draws).
        samples.push_back({static_cast<double>(i), {p.x(), p.y(), -params.altitude}});
        up.push_back(t.up_m[i] - up_at_cpa);
        d.max_turn_rate = std::max(d.max_turn_rate, std::abs(t.turn_rate_dps[i]));
      }
      heli_at_start = samples.front().position_ned.head<2>();
      sc.recorded_intruders.push_back({"HELI", 0xA00001, std::make_shared<dynamics::RecordedTrack>(std::move(samples)),
                                       false, {}, dynamics::kEmitterRotorcraft});
      d.helicopter_speed = heli.norm();
      d.closing_speed = relative.norm();
    }
    if (heli_at_start.norm() >= start_range) break;
  }
  if (params.vertical) {
    // The helicopter vertical_miss above the quadrotor at the closest approach: level, or on
    // the sampled track's climbs and descents (its height then relative to that instant's).
    d.vertical_miss = Draw(params.vertical_miss, rng);
    for (sim::IntruderSpec& h : sc.intruders) h.position_ned.z() = -params.altitude - d.vertical_miss;
    for (sim::RecordedIntruderSpec& r : sc.recorded_intruders) {
      std::vector<dynamics::TrackSample> samples = r.track->samples();
      for (std::size_t i = 0; i < samples.size(); ++i) {
        samples[i].position_ned.z() = -params.altitude - d.vertical_miss - up[i];
        if (i > 0) d.max_vertical_rate = std::max(d.max_vertical_rate, std::abs(up[i] - up[i - 1]));
      }
      r.track = std::make_shared<dynamics::RecordedTrack>(std::move(samples), r.track->max_gap());
    }
  }
  if (params.kinematic) {
    sc.hybrid.safety.reaction_time = 0.0;
  } else {
    // Each guarded set takes its reaction time from the table as it is built; the draw records
    // the table's at the undisturbed closing speed and the leg's air-speed bound.
    sc.hybrid.safety.wcert_table = params.wcert_table;
    sc.hybrid.safety.widened_wcert_tables = params.widened_wcert_tables;
    sc.hybrid.safety.out_of_trim_tables = params.out_of_trim_tables;
    sc.wind_bound = d.wind_speed;
  }
  d.wcert = sc.hybrid.safety.ReactionTimeFor(d.closing_speed, d.quad_speed + d.wind_speed).wcert;
  e.setup = params.setup;
  e.fly_unmitigated = params.fly_unmitigated;
  return e;
}

EncounterRow Fly(const Encounter& e) {
  FlightDetails details;
  return Fly(e, details);
}

EncounterRow Fly(const Encounter& e, FlightDetails& details) {
  sim::RunOptions options;
  options.setup = e.setup;
  options.baseline = sim::Baseline::kIfActivated;
  options.sample_period = kSamplePeriod;
  options.stop_early = true;
  std::unique_ptr<sim::HybridController> hc;
  const sim::EncounterResult r = sim::RunEncounter(e.scenario, options, nullptr, &hc);
  details.activations = hc->activations();
  details.time_in_mode = r.time_in_mode;
  EncounterRow row;
  row.draw = e.draw;
  row.min_separation = r.min_separation;
  row.min_separation_time = r.min_separation_time;
  row.violation = r.separation_violated;
  row.activations = static_cast<int>(r.activations.size());
  row.outside_envelope = static_cast<int>(r.outside_envelope);
  row.min_separation_3d = r.min_separation_3d;
  row.violation_3d = r.min_separation_3d < e.scenario.hybrid.safety.min_separation;
  const std::vector<sim::IntruderTruth> intruders = e.scenario.Intruders();
  const std::shared_ptr<const reach::AvoidSetModel> avoid = safety::AvoidSetOf(e.scenario.hybrid.safety);
  for (const sim::ActivationRecord& a : details.activations) {
    row.reaction_time = std::max(row.reaction_time, a.reaction_time);
    row.heading_replaced = row.heading_replaced || a.heading_replaced;
    for (const sim::IntruderTruth& m : intruders) {
      if (m.address != a.intruder || !m.motion->Covers(a.time)) continue;
      // The estimated relative state (fix and true velocity less the track) less the true one,
      // carried to the true closest approach: the error of the miss the set was built on.
      const dynamics::IntruderState heli = m.motion->StateAt(a.time);
      const Eigen::Vector2d track = a.own_fix - a.relative.position;
      const Eigen::Vector2d track_velocity = a.own_velocity - a.relative.velocity;
      const Eigen::Vector2d p = a.own_fix - a.fix_error - heli.position_ned.head<2>();
      const Eigen::Vector2d v = a.own_velocity - heli.velocity_ned.head<2>();
      const double to_go = std::max(0.0, -p.dot(v) / std::max(v.squaredNorm(), 1e-12));
      const Eigen::Vector2d dp = a.fix_error - track + heli.position_ned.head<2>();
      const Eigen::Vector2d dv = heli.velocity_ned.head<2>() - track_velocity;
      const double error = (dp + to_go * dv).norm();
      row.activation_error = std::max(row.activation_error, error);
      const double truth = avoid->OptimalHeading(reach::RelativeState{p, v});
      const double turn = std::remainder(a.closed_form_heading - truth, 2.0 * std::numbers::pi);
      row.side_flipped = row.side_flipped || std::abs(turn) > 0.5 * std::numbers::pi;
      row.activation_error_ratio = std::max(row.activation_error_ratio, error / std::max(a.inflation, 1e-9));
    }
  }
  row.near_mid_air_collision = r.near_mid_air_collision;
  row.well_clear_lost = r.well_clear_lost;
  if (e.fly_unmitigated) {
    sim::RunOptions alone = options;
    alone.hear_traffic = false;
    alone.baseline = sim::Baseline::kNone;  // the route is never left
    const sim::EncounterResult u = sim::RunEncounter(e.scenario, alone);
    row.unmitigated_near_mid_air_collision = u.near_mid_air_collision ? 1 : 0;
    row.unmitigated_well_clear_lost = u.well_clear_lost ? 1 : 0;
    row.unmitigated_min_separation = u.min_separation;
  }
  if (row.activations > 0) {
    row.flight_time = r.flight_time;
    row.baseline_flight_time = r.baseline_flight_time;
    row.navigation_delay = (row.flight_time >= 0.0 && row.baseline_flight_time >= 0.0)
                               ? row.flight_time - row.baseline_flight_time
                               : 0.0;
  }
  return row;
}

Summary Summarize(const std::vector<EncounterRow>& rows) {
  if (rows.empty()) throw std::invalid_argument("Summarize: no encounters");
  Summary s;
  s.encounters = static_cast<long>(rows.size());
  std::vector<double> separations;
  double delay = 0.0, delay_active = 0.0;
  long paired_nmac = 0, paired_well_clear = 0;  // the mitigated events of the rows also flown unmitigated
  for (const EncounterRow& r : rows) {
    s.violations += r.violation ? 1 : 0;
    s.noise_violations += r.NoiseViolation() ? 1 : 0;
    s.side_flip_violations += r.SideFlipViolation() ? 1 : 0;
    s.violations_3d += r.violation_3d ? 1 : 0;
    separations.push_back(r.min_separation);
    s.min_separation_3d_min = separations.size() == 1 ? r.min_separation_3d
                                                      : std::min(s.min_separation_3d_min, r.min_separation_3d);
    if (r.activations == 0 || (r.flight_time >= 0.0 && r.baseline_flight_time >= 0.0)) delay += r.navigation_delay;
    const bool arrived = r.flight_time >= 0.0 && r.baseline_flight_time >= 0.0;
    s.near_mid_air_collisions += r.near_mid_air_collision ? 1 : 0;
    s.well_clear_losses += r.well_clear_lost ? 1 : 0;
    if (r.unmitigated_near_mid_air_collision >= 0) {
      ++s.unmitigated_encounters;
      s.unmitigated_near_mid_air_collisions += r.unmitigated_near_mid_air_collision;
      s.unmitigated_well_clear_losses += r.unmitigated_well_clear_lost;
      paired_nmac += r.near_mid_air_collision ? 1 : 0;
      paired_well_clear += r.well_clear_lost ? 1 : 0;
    }
    if (r.activations > 0) {
      ++s.with_activation;
      if (arrived) delay_active += r.navigation_delay;
      if (!arrived) ++s.not_arrived;
    }
  }
  s.violation_rate = static_cast<double>(s.violations) / static_cast<double>(s.encounters);
  const Interval ci = ClopperPearson(s.violations, s.encounters);
  s.rate_lower = ci.lower;
  s.rate_upper = ci.upper;
  const Interval ci_3d = ClopperPearson(s.violations_3d, s.encounters);
  s.rate_3d_lower = ci_3d.lower;
  s.rate_3d_upper = ci_3d.upper;
  s.near_mid_air_collision_rate = ClopperPearson(s.near_mid_air_collisions, s.encounters);
  s.well_clear_loss_rate = ClopperPearson(s.well_clear_losses, s.encounters);
  if (s.unmitigated_encounters > 0) {
    const long n = s.unmitigated_encounters;
    s.unmitigated_near_mid_air_collision_rate = ClopperPearson(s.unmitigated_near_mid_air_collisions, n);
    s.unmitigated_well_clear_loss_rate = ClopperPearson(s.unmitigated_well_clear_losses, n);
    s.near_mid_air_collision_risk_ratio = RateRatio(paired_nmac, n, s.unmitigated_near_mid_air_collisions, n);
    s.well_clear_risk_ratio = RateRatio(paired_well_clear, n, s.unmitigated_well_clear_losses, n);
  }
  s.min_separation_min = *std::min_element(separations.begin(), separations.end());
  for (double q : {0.001, 0.01, 0.05, 0.5}) s.min_separation_quantiles.emplace_back(q, Quantile(separations, q));
  // Encounters without activation never left their route (delay 0); those with one count when
  // both flights arrived.
  const long timed = s.with_activation - s.not_arrived;
  s.mean_navigation_delay = delay / static_cast<double>(s.encounters - s.not_arrived);
  s.mean_navigation_delay_active = timed > 0 ? delay_active / static_cast<double>(timed) : 0.0;
  return s;
}

}  // namespace heliguard::campaign
