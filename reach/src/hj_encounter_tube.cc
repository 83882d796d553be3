// The paper's problem solved as a game on a grid, and measured against eq. 7.
#include <heliguard/reach/hj/encounter_tube.h>

#include <heliguard/common/validate.h>
#include <heliguard/reach/avoid_set.h>
#include <heliguard/reach/hj/games.h>
#include <heliguard/reach/hj/slice.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace heliguard::reach::hj {

namespace {

int Nodes(double lo, double hi, double spacing) { return static_cast<int>(std::lround((hi - lo) / spacing)) + 1; }

// The distance from p to the nearest edge of the polygon's rings.
double DistanceToRings(const FlatPolygon& polygon, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& ring : polygon.rings()) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Eigen::Vector2d& a = ring[i];
      const Eigen::Vector2d d = ring[(i + 1) % ring.size()] - a;
      const double t = d.squaredNorm() > 0.0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      best = std::min(best, (a + t * d - p).norm());
    }
  }
  return best;
}

}  // namespace

ValueFunction SolveEncounterTube(const EncounterTubeOptions& o) {
  const char* who = "hj::EncounterTubeOptions";
  common::RequirePositive(who, "cell", o.cell, "");
  common::RequirePositive(who, "xi_max", o.xi_max, "");
  common::Require(std::isfinite(o.eta_lo) && o.eta_lo < -1.0, who, "eta_lo", o.eta_lo, "finite and < -1");
  common::Require(std::isfinite(o.eta_hi) && o.eta_hi > 1.0, who, "eta_hi", o.eta_hi, "finite and > 1");
  common::RequirePositive(who, "s_lo", o.s_lo, "");
  common::Require(std::isfinite(o.s_hi) && o.s_hi > o.s_lo, who, "s_hi", o.s_hi, "finite and > s_lo");
  common::RequirePositive(who, "horizon", o.horizon, "");
  common::Require(o.xi_max > 1.0, who, "xi_max", o.xi_max, "> 1 (the capture disk)");
  const Grid grid({{-o.xi_max, o.xi_max, Nodes(-o.xi_max, o.xi_max, o.cell), false},
                   {o.eta_lo, o.eta_hi, Nodes(o.eta_lo, o.eta_hi, o.cell), false},
                   {o.s_lo, o.s_hi, Nodes(o.s_lo, o.s_hi, 2.0 * o.cell), false}});
  const EncounterDoubleIntegrator game;
  const std::vector<double> target = DiskTarget(grid, 1.0);
  std::vector<double> value = target;
  LevelSetSolver(grid, game, o.solver).Advance(value, target, 0.0, o.horizon);
  return ValueFunction(grid, std::move(value), o.horizon,
                       "encounter double integrator, nondimensional: capture the unit disk, |u| <= 1",
                       Describe(o.solver));
}

ClosedFormComparison CompareWithClosedForm(const ValueFunction& tube, double a, double v, double r) {
  const char* who = "hj::CompareWithClosedForm";
  common::RequirePositive(who, "max_acceleration", a, "m/s^2");
  common::RequirePositive(who, "speed", v, "m/s");
  common::RequirePositive(who, "min_separation", r, "m");
  const double s = v / std::sqrt(a * r);
  const Axis& speed_axis = tube.grid().axis(2);
  if (s < speed_axis.lo || s > speed_axis.hi) {
    throw std::invalid_argument(std::string(who) + ": the nondimensional speed " + common::FormatNumber(s) +
                                " is outside the tube's s axis [" + common::FormatNumber(speed_axis.lo) + ", " +
                                common::FormatNumber(speed_axis.hi) + "]");
  }
  const double fixed[3] = {0.0, 0.0, s};
  return CompareSliceWithClosedForm(ZeroLevelSlice(tube, 0, 1, fixed), Eigen::Vector2d(0.0, -s),
                                    std::max(tube.grid().spacing(0), tube.grid().spacing(1)), a, r);
}

std::vector<Eigen::Vector2d> ClosedFormRing(double a, double r, const Eigen::Vector2d& velocity, int per_branch,
                                            int circle_points) {
  const AvoidSet set(a, r);
  const EncounterFrame frame = EncounterFrame::For(velocity);
  std::vector<Eigen::Vector2d> ring;
  for (const BoundarySample& b : set.SampleBoundary(velocity.norm(), per_branch)) ring.push_back(frame.ToWorld(b.point));
  for (int k = 0; k <= circle_points; ++k) {
    const double angle = -std::numbers::pi * (1.0 - static_cast<double>(k) / circle_points);
    ring.push_back(frame.ToWorld(r * Eigen::Vector2d(std::cos(angle), std::sin(angle))));
  }
  return ring;
}

ClosedFormComparison CompareSliceWithClosedForm(const FlatPolygon& unit, const Eigen::Vector2d& relative_velocity,
                                                double cell, double a, double r) {
  const char* who = "hj::CompareSliceWithClosedForm";
  common::RequirePositive(who, "cell", cell, "");
  common::RequirePositive(who, "max_acceleration", a, "m/s^2");
  common::RequirePositive(who, "min_separation", r, "m");
  if (unit.rings().empty()) throw std::invalid_argument(std::string(who) + ": the slice is empty");
  std::vector<std::vector<Eigen::Vector2d>> rings = unit.rings();
  for (auto& ring : rings) {
    for (Eigen::Vector2d& p : ring) p *= r;
  }
  ClosedFormComparison c;
  c.slice = FlatPolygon(std::move(rings));
  c.cell = r * cell;
  const AvoidSet set(a, r);
  const Eigen::Vector2d velocity = relative_velocity * std::sqrt(a * r);  // m/s
  for (const auto& ring : c.slice.rings()) {
    for (const Eigen::Vector2d& p : ring) {
      const double d = std::abs(set.SignedDistance({p, velocity}));
      if (d > c.tube_to_closed) c.tube_to_closed = d, c.worst_tube = p;
    }
  }
  for (const Eigen::Vector2d& p : ClosedFormRing(a, r, velocity, 400, 200)) {
    const double d = DistanceToRings(c.slice, p);
    if (d > c.closed_to_tube) c.closed_to_tube = d, c.worst_closed = p;
  }
  return c;
}

Grid ManeuveringTubeGrid(const ManeuveringTubeOptions& o) {
  const char* who = "hj::ManeuveringTubeOptions";
  common::RequirePositive(who, "cell", o.cell, "");
  common::RequirePositive(who, "velocity_cell", o.velocity_cell, "");
  common::Require(std::isfinite(o.x_lo) && o.x_lo < -1.0, who, "x_lo", o.x_lo, "finite and < -1");
  common::Require(std::isfinite(o.x_hi) && o.x_hi > 1.0, who, "x_hi", o.x_hi, "finite and > 1");
  common::Require(std::isfinite(o.y_max) && o.y_max > 1.0, who, "y_max", o.y_max, "finite and > 1");
  common::RequirePositive(who, "q_max", o.q_max, "");
  common::RequirePositive(who, "horizon", o.horizon, "");
  // The velocity axes' nodes at the multiples of velocity_cell, so that a slice at a hovering
  // ownship (or any multiple) reads nodes and not an interpolation between two velocities.
  const double q_max = o.velocity_cell * std::ceil(o.q_max / o.velocity_cell - 1e-9);
  const int q_nodes = 2 * static_cast<int>(std::lround(q_max / o.velocity_cell)) + 1;
  return Grid({{o.x_lo, o.x_hi, Nodes(o.x_lo, o.x_hi, o.cell), false},
               {-o.y_max, o.y_max, Nodes(-o.y_max, o.y_max, o.cell), false},
               {-q_max, q_max, q_nodes, false},
               {-q_max, q_max, q_nodes, false}});
}

std::string ManeuveringTubeDescription(const IntruderManeuvers& m) {
  return "maneuvering intruder, nondimensional: speed " + common::FormatNumber(m.speed) + " +- " +
         common::FormatNumber(m.speed_spread) + ", turn rate " + common::FormatNumber(m.turn_rate);
}

ValueFunction SolveManeuveringTube(const ManeuveringTubeOptions& o) {
  const Grid grid = ManeuveringTubeGrid(o);
  const ManeuveringIntruder game(o.maneuvers);
  const std::vector<double> target = DiskTarget(grid, 1.0);
  std::vector<double> value = target;
  LevelSetSolver(grid, game, o.solver).Advance(value, target, 0.0, o.horizon);
  return ValueFunction(grid, std::move(value), o.horizon, ManeuveringTubeDescription(o.maneuvers), Describe(o.solver));
}

}  // namespace heliguard::reach::hj
