// The maneuver as a drag-limited point mass, and the heading chosen from it.
#include <heliguard/safety/maneuver_prediction.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace heliguard::safety {
namespace {

constexpr double kSettled = 1e-3;  // m/s^2: the velocity has settled below this acceleration

// The model's acceleration at ground velocity v for the unit heading u.
Eigen::Vector2d Acceleration(const ManeuverModel& m, const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  const Eigen::Vector2d drag = m.drag_per_mass * v + m.wind_drag;
  if (!m.compensate_drag) return m.acceleration * u - drag;
  Eigen::Vector2d f = m.acceleration * u + drag;
  const double size = f.norm();
  if (size > m.max_force) f *= m.max_force / size;
  return f - drag;
}

// The smallest |p0 + s (p1 - p0)| over s in [0, 1], and that s.
double SegmentMiss(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, double& s) {
  const Eigen::Vector2d d = p1 - p0;
  const double dd = d.squaredNorm();
  s = dd > 0.0 ? std::clamp(-p0.dot(d) / dd, 0.0, 1.0) : 0.0;
  return (p0 + s * d).norm();
}

}  // namespace

void ManeuverModel::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* range) {
    common::Require(ok, "ManeuverModel", field, value, range);
  };
  require(std::isfinite(acceleration) && acceleration > 0.0, "acceleration", acceleration, "finite and > 0 m/s^2");
  require(std::isfinite(max_force) && max_force > 0.0, "max_force", max_force, "finite and > 0 m/s^2");
  require(std::isfinite(drag_per_mass) && drag_per_mass >= 0.0, "drag_per_mass", drag_per_mass, "finite and >= 0 1/s");
  require(wind_drag.allFinite(), "wind_drag", wind_drag.norm(), "finite");
}

PredictedPass PredictPass(const ManeuverModel& m, double heading, const Eigen::Vector2d& relative_position,
                          const Eigen::Vector2d& own_velocity, const Eigen::Vector2d& intruder_velocity) {
  const Eigen::Vector2d u(std::cos(heading), std::sin(heading));
  const double dt = m.drag_per_mass > 0.0 ? std::min(0.05, 1.0 / (20.0 * m.drag_per_mass)) : 0.05;
  Eigen::Vector2d p = relative_position;
  Eigen::Vector2d v = own_velocity;
  PredictedPass pass{p.norm(), 0.0};
  double t = 0.0;
  while (t < kHorizon) {
    const Eigen::Vector2d a1 = Acceleration(m, u, v);
    if (a1.norm() < kSettled) break;
    // RK4 on (p, v): p' = v - v_intruder, v' = a(v).
    const Eigen::Vector2d v2 = v + 0.5 * dt * a1;
    const Eigen::Vector2d a2 = Acceleration(m, u, v2);
    const Eigen::Vector2d v3 = v + 0.5 * dt * a2;
    const Eigen::Vector2d a3 = Acceleration(m, u, v3);
    const Eigen::Vector2d v4 = v + dt * a3;
    const Eigen::Vector2d a4 = Acceleration(m, u, v4);
    const Eigen::Vector2d p_next = p + (dt / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4 - 6.0 * intruder_velocity);
    v += (dt / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    double s = 0.0;
    const double miss = SegmentMiss(p, p_next, s);
    if (miss < pass.miss) pass = {miss, t + s * dt};
    p = p_next;
    t += dt;
  }
  // The rest is straight: the relative velocity no longer changes (or the horizon is reached,
  // where the closed form's vehicle, which never settles, is left).
  if (t < kHorizon) {
    const Eigen::Vector2d w = v - intruder_velocity;
    const double ww = w.squaredNorm();
    const double to_go = ww > 0.0 ? std::max(0.0, -p.dot(w) / ww) : 0.0;
    const double miss = (p + to_go * w).norm();
    if (miss < pass.miss) pass = {miss, t + to_go};
  }
  return pass;
}

HeadingChoice ChooseHeading(const ManeuverModel& m, double closed_form, double target, double margin,
                            const Eigen::Vector2d& relative_position, const Eigen::Vector2d& own_velocity,
                            const Eigen::Vector2d& intruder_velocity) {
  HeadingChoice choice;
  choice.heading = closed_form;
  choice.closed_form_miss = PredictPass(m, closed_form, relative_position, own_velocity, intruder_velocity).miss;
  choice.miss = choice.closed_form_miss;
  if (choice.closed_form_miss >= target) return choice;
  double best = -1.0, best_heading = closed_form;
  for (int i = 0; i < kHeadingSamples; ++i) {
    const double heading = std::remainder(2.0 * std::numbers::pi * i / kHeadingSamples, 2.0 * std::numbers::pi);
    const double miss = PredictPass(m, heading, relative_position, own_velocity, intruder_velocity).miss;
    if (miss > best) best = miss, best_heading = heading;
  }
  if (best >= choice.closed_form_miss + margin) {
    choice.heading = best_heading;
    choice.miss = best;
    choice.replaced = true;
  }
  return choice;
}

}  // namespace heliguard::safety
