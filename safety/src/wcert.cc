// Algorithm 1 and its one-simulation equivalent.
#include <heliguard/safety/wcert.h>

#include <heliguard/reach/avoid_set.h>
#include <heliguard/safety/closed_loop.h>
#include <heliguard/safety/safety_controller.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace heliguard::safety {
namespace {

constexpr double kAltitude = -50.0;  // m; the altitude is held, its value does not matter

// The encounter geometry: the helicopter comes from the north at v (relative velocity of the
// ownship +x north), so the encounter frame (relative velocity along -y) is the world rotated.
const Eigen::Vector2d kRelativeVelocityDirection(1.0, 0.0);

// "min |x(t)| < r_min" up to round-off: the kinematic maneuver touches r_min exactly, and its
// sampled distances sit on r_min to ~1e-13 m.
bool Intrudes(double min_distance, double r) { return min_distance < r * (1.0 - 1e-9); }

}  // namespace

WcertSearch::WcertSearch(WcertConfiguration configuration, const dynamics::QuadrotorParams& quad,
                         const dynamics::FlightControllerParams& control, double min_separation, double step)
    : configuration_(configuration), quad_(quad), control_(control), r_(min_separation), step_(step) {
  if (configuration_ == WcertConfiguration::kRotationalInertia) quad_.translational_drag = 0.0;
  quad_.Validate();
  control_.Validate();
  if (!(std::isfinite(r_) && r_ > 0.0)) {
    throw std::invalid_argument("WcertSearch: min_separation = " + std::to_string(r_) + " m must be > 0");
  }
  if (!(std::isfinite(step_) && step_ > 0.0)) {
    throw std::invalid_argument("WcertSearch: step = " + std::to_string(step_) + " s must be > 0");
  }
}

double WcertSearch::Heading(double a, double v, double theta) const {
  const reach::AvoidSet avoid(a, r_);
  const Eigen::Vector2d p = avoid.BoundaryPoint(theta, v);
  // Nudge the apex 1 um to the right branch so that the head-on heading is deterministic.
  const reach::RelativeState rel{reach::EncounterFrame::For(v * kRelativeVelocityDirection)
                                     .ToWorld({std::max(p.x(), 1e-6), p.y()}),
                                 v * kRelativeVelocityDirection};
  return avoid.OptimalHeading(rel);
}

double WcertSearch::Duration(double a, double v, double theta, double max_wcert) const {
  const reach::AvoidSet avoid(a, r_);
  return (avoid.BoundaryPoint(theta, v).y() + v * max_wcert) / std::max(v, 1e-6) + 2.0;
}

ManeuverResponse WcertSearch::Respond(double a, double heading, double duration) const {
  ManeuverResponse r;
  r.step = step_;
  const long n = static_cast<long>(std::ceil(duration / step_));
  r.displacement.reserve(static_cast<std::size_t>(n) + 1);
  if (configuration_ == WcertConfiguration::kKinematic) {
    const Eigen::Vector2d u(std::cos(heading), std::sin(heading));
    for (long k = 0; k <= n; ++k) {
      const double t = k * step_;
      r.displacement.push_back(0.5 * a * t * t * u);
    }
    return r;
  }
  SafetyParams sp;
  sp.max_acceleration = a;
  const SafetyController conversion(sp);
  ClosedLoopQuadrotor sim(quad_, control_, step_);
  sim.Reset(dynamics::RestState({0.0, 0.0, kAltitude}));
  sim.HoldAttitude(conversion.AttitudeFor(heading, a, 0.0, 0.0), {kAltitude, 0.0, 0.0});
  r.displacement.push_back(Eigen::Vector2d::Zero());
  for (long k = 1; k <= n; ++k) {
    sim.Step();
    r.displacement.push_back(sim.state().head<2>());
  }
  return r;
}

double WcertSearch::MinDistance(const ManeuverResponse& response, double a, double v, double theta,
                                double wcert) const {
  const reach::AvoidSet avoid(a, r_);
  const reach::EncounterFrame frame = reach::EncounterFrame::For(v * kRelativeVelocityDirection);
  Eigen::Vector2d start = avoid.BoundaryPoint(theta, v);
  start.x() = std::max(start.x(), 1e-6);
  start.y() += v * wcert;
  const Eigen::Vector2d rel0 = frame.ToWorld(start);
  const Eigen::Vector2d closing = v * kRelativeVelocityDirection;  // the helicopter's -velocity
  double best = INFINITY;
  for (std::size_t k = 0; k < response.displacement.size(); ++k) {
    const double t = static_cast<double>(k) * response.step;
    best = std::min(best, (rel0 + closing * t + response.displacement[k]).norm());
  }
  return best;
}

double WcertSearch::WorstCase(double a, double v, double theta, double wcert) const {
  const ManeuverResponse response = Respond(a, Heading(a, v, theta), Duration(a, v, theta, wcert));
  return MinDistance(response, a, v, theta, wcert);
}

double WcertSearch::LinearSearch(double a, double v, double theta, double dt, double max_wcert) const {
  double wcert = 0.0;
  for (int i = 0; Intrudes(WorstCase(a, v, theta, wcert), r_); ++i) {
    wcert = (i + 1) * dt;
    if (wcert > max_wcert) throw std::runtime_error("WcertSearch: no WCERT up to " + std::to_string(max_wcert) + " s");
  }
  return wcert;
}

double WcertSearch::FastSearch(double a, double v, double theta, double dt, double max_wcert) const {
  const ManeuverResponse response = Respond(a, Heading(a, v, theta), Duration(a, v, theta, max_wcert));
  double wcert = 0.0;
  for (int i = 0; Intrudes(MinDistance(response, a, v, theta, wcert), r_); ++i) {
    wcert = (i + 1) * dt;
    if (wcert > max_wcert) throw std::runtime_error("WcertSearch: no WCERT up to " + std::to_string(max_wcert) + " s");
  }
  return wcert;
}

}  // namespace heliguard::safety
