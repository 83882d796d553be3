// The maneuvering helicopter's avoid set: tables, their boxes, and the online margin.
#include <heliguard/reach/maneuvering_set.h>

#include <heliguard/common/validate.h>
#include <heliguard/reach/hj/encounter_tube.h>
#include <heliguard/reach/hj/games.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace heliguard::reach {
namespace {

constexpr double kPi = 3.141592653589793;

// Rounds x up (away from zero) to a multiple of `step`.
double Up(double x, double step) { return step * std::ceil(x / step - 1e-9); }

// The distance from the origin to the segment [a, b].
double SegmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double dd = d.squaredNorm();
  const double s = dd > 0.0 ? std::clamp(-a.dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + s * d).norm();
}

std::filesystem::path TableFile(const std::filesystem::path& directory, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "maneuvering_%02d.hjv", k + 1);
  return directory / name;
}

}  // namespace

void ManeuveringSetParams::Validate() const {
  const char* who = "ManeuveringSetParams";
  common::RequirePositive(who, "max_acceleration", max_acceleration, "m/s^2");
  common::RequirePositive(who, "min_separation", min_separation, "m");
  common::Require(std::isfinite(turn_rate) && turn_rate >= 0.0 && turn_rate <= 1.0, who, "turn_rate", turn_rate,
                  "in [0, 1] rad/s");
  common::Require(std::isfinite(along_track_acceleration) && along_track_acceleration >= 0.0, who,
                  "along_track_acceleration", along_track_acceleration, "finite and >= 0 m/s^2");
  common::RequirePositive(who, "horizon", horizon, "s");
  common::Require(std::isfinite(covered_age) && covered_age >= 0.0, who, "covered_age", covered_age,
                  "finite and >= 0 s");
  common::RequirePositive(who, "speed_step", speed_step, "m/s");
  common::RequirePositive(who, "max_speed", max_speed, "m/s");
  common::RequirePositive(who, "max_own_speed", max_own_speed, "m/s");
  common::RequirePositive(who, "cell", cell, "");
  common::RequirePositive(who, "velocity_cell", velocity_cell, "");
  common::Require(std::isfinite(resolution_allowance) && resolution_allowance >= 0.0, who, "resolution_allowance",
                  resolution_allowance, "finite and >= 0 m");
  common::Require(heading_samples >= 2 && heading_samples <= 64, who, "heading_samples", heading_samples,
                  "in [2, 64]");
  common::Require(threads >= 1 && threads <= 256, who, "threads", threads, "in [1, 256]");
  // The slowest table's speed interval must keep above zero (the game's frame is the velocity's).
  const double spread = along_track_acceleration * (horizon + covered_age) + 0.5 * speed_step;
  common::Require(spread < speed_step, who, "speed_step", speed_step,
                  "above 2 along_track_acceleration (horizon + covered_age) = " +
                      common::FormatNumber(2.0 * along_track_acceleration * (horizon + covered_age)) + " m/s");
  common::Require(max_speed / speed_step <= 64.0, who, "max_speed", max_speed, "at most 64 speed steps");
}

ManeuveringAvoidSet::ManeuveringAvoidSet(const ManeuveringSetParams& params)
    : params_((params.Validate(), params)),
      speed_unit_(std::sqrt(params.max_acceleration * params.min_separation)),
      time_unit_(std::sqrt(params.min_separation / params.max_acceleration)) {}

double ManeuveringAvoidSet::covered_speed() const {
  return params_.along_track_acceleration * params_.covered_age + 0.5 * params_.speed_step;
}

hj::ManeuveringTubeOptions ManeuveringAvoidSet::OptionsFor(int k) const {
  const ManeuveringSetParams& p = params_;
  hj::ManeuveringTubeOptions o;
  const double speed = (k + 1) * p.speed_step / speed_unit_;
  const double spread = (p.along_track_acceleration * p.horizon + covered_speed()) / speed_unit_;
  o.maneuvers = {speed, spread, p.turn_rate * time_unit_};
  o.horizon = p.horizon / time_unit_;
  o.cell = p.cell;
  o.velocity_cell = p.velocity_cell;
  // The box holds every state with |q| <= q_cover that can reach the unit disk within the
  // horizon T. In the inertial frame the ownship moves at most q_cover T + T^2 / 2 (|u| <= 1);
  // the intruder moves ahead by at most (V + spread) T and sideways, turning, by at most
  // (V + spread) omega T^2 / 2. One r_min more on every side keeps the edges' extrapolation
  // away and covers an intruder up to 1 / T (nondimensional) faster than its table.
  const double t = o.horizon, q_cover = p.max_own_speed / speed_unit_;
  const double own = q_cover * t + 0.5 * t * t;
  const double ahead = (speed + spread) * t;
  o.x_lo = -Up(2.0 + own, p.cell);
  o.x_hi = Up(2.0 + ahead + own, p.cell);
  o.y_max = Up(2.0 + ahead * o.maneuvers.turn_rate * t / 2.0 + own, p.cell);
  // |q| is a norm in the rotating frame too: it grows by at most T.
  o.q_max = q_cover + t + p.velocity_cell;
  o.solver.threads = p.threads;
  return o;
}

void ManeuveringAvoidSet::Check(const hj::ValueFunction& table, int k) const {
  // Every node on the box's position faces, at an ownship velocity the table covers, must be
  // outside the tube: the box's bound says nothing there can reach the disk within the horizon.
  const hj::Grid& g = table.grid();
  const double q_cover = params_.max_own_speed / speed_unit_;
  double x[4];
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const int i0 = static_cast<int>(i % g.stride(1)), i1 = static_cast<int>((i / g.stride(1)) % g.nodes(1));
    if (i0 != 0 && i0 != g.nodes(0) - 1 && i1 != 0 && i1 != g.nodes(1) - 1) continue;
    g.Node(i, x);
    if (std::hypot(x[2], x[3]) > q_cover) continue;
    lowest = std::min(lowest, table.values()[i]);
  }
  if (!(lowest > 0.0)) {
    throw std::logic_error("ManeuveringAvoidSet: table " + std::to_string(k + 1) +
                           "'s box is too small for its tube (value " + common::FormatNumber(lowest) +
                           " on a face)");
  }
}

std::shared_ptr<const ManeuveringAvoidSet> ManeuveringAvoidSet::Compute(const ManeuveringSetParams& params) {
  std::shared_ptr<ManeuveringAvoidSet> set(new ManeuveringAvoidSet(params));
  const int count = static_cast<int>(std::ceil(params.max_speed / params.speed_step - 1e-9));
  for (int k = 0; k < count; ++k) {
    set->tables_.push_back(hj::SolveManeuveringTube(set->OptionsFor(k)));
    set->Check(set->tables_.back(), k);
  }
  return set;
}

void ManeuveringAvoidSet::Save(const std::filesystem::path& directory) const {
  std::filesystem::create_directories(directory);
  for (std::size_t k = 0; k < tables_.size(); ++k) tables_[k].Save(TableFile(directory, static_cast<int>(k)));
}

std::shared_ptr<const ManeuveringAvoidSet> ManeuveringAvoidSet::Load(const std::filesystem::path& directory,
                                                                    const ManeuveringSetParams& params) {
  std::shared_ptr<ManeuveringAvoidSet> set(new ManeuveringAvoidSet(params));
  const int count = static_cast<int>(std::ceil(params.max_speed / params.speed_step - 1e-9));
  for (int k = 0; k < count; ++k) {
    const std::filesystem::path file = TableFile(directory, k);
    hj::ValueFunction table = hj::ValueFunction::Load(file);
    const hj::ManeuveringTubeOptions o = set->OptionsFor(k);
    if (!(table.grid() == hj::ManeuveringTubeGrid(o)) ||
        table.description() != hj::ManeuveringTubeDescription(o.maneuvers) || table.horizon() != o.horizon) {
      throw hj::ValueFunctionError(file.string() + ": a table for other parameters (" + table.description() +
                                   ", horizon " + common::FormatNumber(table.horizon()) + ")");
    }
    set->tables_.push_back(std::move(table));
  }
  return set;
}

ManeuveringAvoidSet::Allowance ManeuveringAvoidSet::AllowanceFor(double speed, double age) const {
  const ManeuveringSetParams& p = params_;
  Allowance out;
  out.table = static_cast<int>(tables_.size());  // none, unless the speed is a table's
  if (!(speed >= 0.0 && speed < (static_cast<double>(tables_.size()) + 0.5) * p.speed_step)) return out;
  out.table = std::max(static_cast<int>(std::lround(speed / p.speed_step)), 1) - 1;
  const double table_speed = (out.table + 1) * p.speed_step;
  const double omega = p.turn_rate, a_h = p.along_track_acceleration;
  // Since its estimate the intruder may have turned by up to omega age and changed speed by up
  // to a_h age: it is within (v omega + a_h) age^2 / 2 of where it was dead reckoned to.
  out.drift = 0.5 * ((speed + a_h * age) * omega + a_h) * age * age;
  // Speed the table's spread does not cover: it adds that much per second of the horizon.
  const double speed_gap = std::max(std::abs(speed - table_speed) + a_h * age - covered_speed(), 0.0);
  // Headings across what it can have turned to; an intruder too slow to have a heading may
  // head anywhere.
  out.slow = speed < 0.5 * p.speed_step;
  out.half_range = out.slow ? kPi : std::min(omega * age, kPi);
  out.samples = out.half_range > 0.0 ? p.heading_samples : 1;
  out.gap = out.samples > 1 ? (out.slow ? 2.0 * kPi / out.samples : 2.0 * out.half_range / (out.samples - 1)) : 0.0;
  // Turning its path about its position by an angle e moves the intruder, within the horizon,
  // by at most e times the distance it flies: the nearest sample is within half a gap.
  out.top_speed = table_speed + a_h * p.horizon + covered_speed();
  out.total = out.drift + 0.5 * out.gap * out.top_speed * p.horizon + speed_gap * p.horizon + p.resolution_allowance;
  return out;
}

double ManeuveringAvoidSet::Extent(double intruder_speed, double age, double reaction_time, double inflation) const {
  const Allowance a = AllowanceFor(intruder_speed, std::max(age, 0.0) + reaction_time);
  if (a.table >= static_cast<int>(tables_.size())) return INFINITY;
  // A margin <= 0 needs the tube's value within the allowance of the disk (the range then
  // closes at most at the top relative speed, plus a_max over the horizon), or the reaction's
  // segment within r_min plus the drift.
  const ManeuveringSetParams& p = params_;
  const double fastest = intruder_speed + p.along_track_acceleration * (std::max(age, 0.0) + reaction_time + p.horizon);
  const double closing = std::max(a.top_speed, fastest) + p.max_own_speed;
  return p.min_separation + inflation + a.total + closing * (p.horizon + reaction_time) +
         0.5 * p.max_acceleration * p.horizon * p.horizon;
}

ManeuveringMargin ManeuveringAvoidSet::Evaluate(const ManeuveringQuery& q, bool want_heading) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const ManeuveringSetParams& p = params_;
  ManeuveringMargin out{false, kNaN, kNaN};
  const double speed = q.intruder_velocity.norm();
  const double age = std::max(q.age, 0.0) + q.reaction_time;
  const Allowance a = AllowanceFor(speed, age);
  if (a.table >= static_cast<int>(tables_.size()) || !(q.own_velocity.norm() <= p.max_own_speed)) return out;
  const hj::ValueFunction& table = tables_[static_cast<std::size_t>(a.table)];
  const double r_min = p.min_separation;
  const double drift = q.inflation + a.drift;
  const double allowance = q.inflation + a.total;
  const bool slow = a.slow;
  const double half_range = a.half_range, gap = a.gap;
  const int samples = a.samples;

  // The reaction: the ownship keeps its velocity, the intruder is dead reckoned; the range
  // along that segment must hold r_min too.
  const Eigen::Vector2d after = q.position + (q.own_velocity - q.intruder_velocity) * q.reaction_time;
  const double reaction_margin = SegmentDistance(q.position, after) - r_min - drift;

  const double psi0 = slow ? 0.0 : std::atan2(q.intruder_velocity.y(), q.intruder_velocity.x());
  double worst = std::numeric_limits<double>::infinity();
  double worst_psi = psi0;
  double x[4];
  // The state in the frame of an intruder heading psi, nondimensional.
  auto to_frame = [&](double psi) {
    const double c = std::cos(psi), s = std::sin(psi);
    x[0] = (c * after.x() + s * after.y()) / r_min;
    x[1] = (-s * after.x() + c * after.y()) / r_min;
    x[2] = (c * q.own_velocity.x() + s * q.own_velocity.y()) / speed_unit_;
    x[3] = (-s * q.own_velocity.x() + c * q.own_velocity.y()) / speed_unit_;
  };
  for (int j = 0; j < samples; ++j) {
    const double psi = samples == 1 ? psi0 : slow ? psi0 + j * gap : psi0 - half_range + j * gap;
    to_frame(psi);
    // Outside the box nothing can reach the ownship within the horizon (Check).
    if (!table.Covers(x)) continue;
    const double v = table.ValueAt(x);
    if (v < worst) {
      worst = v;
      worst_psi = psi;
    }
  }
  out.covered = true;
  out.margin = std::min(r_min * worst - allowance, reaction_margin);
  out.heading = kNaN;
  if (want_heading && std::isfinite(worst)) {
    to_frame(worst_psi);
    const double c = std::cos(worst_psi), s = std::sin(worst_psi);
    double gradient[4];
    table.GradientAt(x, gradient);
    // The ownship maximizes p_q . u over |u| <= 1: u along p_q, turned back to north-east.
    const double gx = gradient[2], gy = gradient[3];
    if (std::hypot(gx, gy) > 1e-9) out.heading = std::atan2(s * gx + c * gy, c * gx - s * gy);
  }
  return out;
}

}  // namespace heliguard::reach
