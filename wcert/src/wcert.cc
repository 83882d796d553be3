// Algorithm 1 and its one-simulation equivalent.
#include <heliguard/wcert/wcert.h>

#include <heliguard/reach/avoid_set.h>
#include <heliguard/safety/safety_controller.h>
#include <heliguard/sim/closed_loop.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace heliguard::wcert {
namespace {

constexpr double kAltitude = -50.0;  // m; the altitude is held, its value does not matter

// The encounter geometry: the helicopter comes from the north at v (relative velocity of the
// ownship +x north), so the encounter frame (relative velocity along -y) is the world rotated.
const Eigen::Vector2d kRelativeVelocityDirection(1.0, 0.0);

// "min |x(t)| < r_min" up to round-off: the kinematic maneuver touches r_min exactly, and its
// sampled distances sit on r_min to ~1e-13 m.
bool Intrudes(double min_distance, double r) { return min_distance < r * (1.0 - 1e-9); }

}  // namespace

WcertSearch::WcertSearch(safety::WcertConfiguration configuration, const dynamics::QuadrotorParams& quad,
                         const control::FlightControllerParams& control, double min_separation, double step)
    : configuration_(configuration), quad_(quad), control_(control), r_(min_separation), step_(step) {
  if (configuration_ == safety::WcertConfiguration::kRotationalInertia) quad_.translational_drag = 0.0;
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

// One maneuver, simulated as far as it is asked for: a search extends it candidate by candidate
// instead of simulating the longest encounter up front.
class WcertSearch::Responder {
 public:
  Responder(const WcertSearch& search, double a, double heading, const WcertCondition& c)
      : kinematic_(search.configuration_ == safety::WcertConfiguration::kKinematic),
        a_(a),
        heading_(heading),
        condition_(c),
        drag_per_mass_(search.quad_.translational_drag / search.quad_.mass),
        max_force_(safety::MaxManeuverForce(search.quad_)),
        velocity_(c.airspeed * Eigen::Vector2d(std::cos(c.direction), std::sin(c.direction))),
        conversion_([a] {
          safety::SafetyParams sp;
          sp.max_acceleration = a;
          return sp;
        }()),
        sim_(search.quad_, search.control_, search.step_),
        step_(search.step_) {
    if (!(std::isfinite(c.airspeed) && c.airspeed >= 0.0 && std::isfinite(c.direction) && c.acceleration.allFinite())) {
      throw std::invalid_argument("WcertCondition: airspeed = " + std::to_string(c.airspeed) +
                                  " m/s must be finite and >= 0, the direction and the acceleration finite");
    }
    if (kinematic_) return;
    // Level flight in trim: the tilt whose horizontal specific force cancels the drag (and
    // flies the acceleration, out of trim).
    const Eigen::Vector2d force = drag_per_mass_ * velocity_ + c.acceleration;
    const bool trimmed = c.acceleration.isZero(0.0);
    if (!trimmed && force.norm() > max_force_) {
      throw std::invalid_argument("WcertCondition: acceleration = (" + std::to_string(c.acceleration.x()) + ", " +
                                  std::to_string(c.acceleration.y()) + ") m/s^2 needs " +
                                  std::to_string(force.norm()) + " m/s^2 of horizontal force with the drag, beyond " +
                                  "the " + std::to_string(max_force_) + " the thrust has");
    }
    // In trim, the heading and the drag's magnitude as given (their atan2 and norm would round).
    const control::AttitudeReference trim =
        trimmed ? conversion_.AttitudeFor(c.direction, drag_per_mass_ * c.airspeed, 0.0, 0.0, /*exact=*/true)
                : conversion_.AttitudeFor(std::atan2(force.y(), force.x()), force.norm(), 0.0, 0.0, /*exact=*/true);
    dynamics::QuadrotorState x = dynamics::RestState({0.0, 0.0, kAltitude});
    dynamics::Velocity(x) << velocity_, 0.0;
    dynamics::Attitude(x) = trim.angles;
    sim_.Reset(x);
    // The hybrid controller's safety mode takes over at the first controller tick after its
    // guard crossed, up to one period later: the worst case is a whole period of the trim
    // command before the maneuver's first tick.
    sim_.HoldAttitude(trim, {kAltitude, 0.0, 0.0});
    start_step_ = std::lround(1.0 / (search.control_.rate_hz * step_));
  }

  // Appends samples until `r` holds ceil(duration / step) + 1 of them.
  void ExtendTo(double duration, ManeuverResponse& r) {
    r.step = step_;
    const auto n = static_cast<std::size_t>(std::ceil(duration / step_)) + 1;
    if (r.displacement.capacity() < n) r.displacement.reserve(std::max(n, 2 * r.displacement.capacity()));
    const Eigen::Vector2d u(std::cos(heading_), std::sin(heading_));
    while (r.displacement.size() < n) {
      const double t = static_cast<double>(r.displacement.size()) * step_;
      if (kinematic_) {
        r.displacement.push_back(0.5 * a_ * t * t * u);
        continue;
      }
      if (!r.displacement.empty()) {
        // The safety mode's law, as the hybrid controller's applies it at each tick: the
        // maneuver's force (with the drag of the air velocity when compensating) through the
        // tilt conversion at the current yaw, which the tilt-up itself disturbs.
        if (static_cast<long>(r.displacement.size()) - 1 >= start_step_) {
          const safety::ManeuverForce f = safety::ManeuverForceFor(heading_, a_, condition_.compensate_drag, drag_per_mass_,
                                                   sim_.state().segment<2>(dynamics::kVelocityIndex),
                                                   Eigen::Vector2d::Zero(), max_force_);
          sim_.HoldAttitude(conversion_.AttitudeFor(f.heading, f.acceleration,
                                                    sim_.state()[dynamics::kAttitudeIndex + 2], 0.0,
                                                    condition_.compensate_drag),
                            {kAltitude, 0.0, 0.0});
        }
        sim_.Step();
      }
      r.displacement.push_back(sim_.state().head<2>() - velocity_ * t);
    }
  }

 private:
  bool kinematic_;
  double a_, heading_;
  WcertCondition condition_;
  double drag_per_mass_;
  double max_force_;
  Eigen::Vector2d velocity_;  // the constant-velocity path the displacement is measured from
  safety::SafetyController conversion_;
  sim::ClosedLoopQuadrotor sim_;
  double step_;
  long start_step_ = 0;  // the step of the maneuver's first controller tick
};

ManeuverResponse WcertSearch::Respond(double a, double heading, double duration, const WcertCondition& condition) const {
  ManeuverResponse r;
  Responder(*this, a, heading, condition).ExtendTo(duration, r);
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

double WcertSearch::WorstCase(double a, double v, double theta, double wcert, const WcertCondition& condition) const {
  const ManeuverResponse response = Respond(a, Heading(a, v, theta), Duration(a, v, theta, wcert), condition);
  return MinDistance(response, a, v, theta, wcert);
}

namespace {
void CheckSearch(double dt, double max_wcert) {
  if (!(std::isfinite(dt) && dt > 0.0 && std::isfinite(max_wcert) && max_wcert > 0.0)) {
    throw std::invalid_argument("WcertSearch: dt = " + std::to_string(dt) + " s and max_wcert = " +
                                std::to_string(max_wcert) + " s must be finite and > 0");
  }
}
}  // namespace

double WcertSearch::LinearSearch(double a, double v, double theta, double dt, double max_wcert,
                                 const WcertCondition& condition) const {
  CheckSearch(dt, max_wcert);
  double wcert = 0.0;
  for (int i = 0; Intrudes(WorstCase(a, v, theta, wcert, condition), r_); ++i) {
    wcert = (i + 1) * dt;
    if (wcert > max_wcert) throw std::runtime_error("WcertSearch: no WCERT up to " + std::to_string(max_wcert) + " s");
  }
  return wcert;
}

double WcertSearch::FastSearch(double a, double v, double theta, double dt, double max_wcert,
                               const WcertCondition& condition) const {
  CheckSearch(dt, max_wcert);
  // Each candidate sees the same samples LinearSearch's fresh simulation of it would: the
  // prefix, to Duration(candidate), of one simulation.
  Responder responder(*this, a, Heading(a, v, theta), condition);
  ManeuverResponse response;
  double wcert = 0.0;
  for (int i = 0;; ++i) {
    responder.ExtendTo(Duration(a, v, theta, wcert), response);
    if (!Intrudes(MinDistance(response, a, v, theta, wcert), r_)) return wcert;
    wcert = (i + 1) * dt;
    if (wcert > max_wcert) throw std::runtime_error("WcertSearch: no WCERT up to " + std::to_string(max_wcert) + " s");
  }
}

std::vector<WcertCondition> OutOfTrimStarts(const dynamics::QuadrotorParams& quad, double airspeed, double heading,
                                            bool compensate_drag, double magnitude, int* infeasible) {
  const double max_force = safety::MaxManeuverForce(quad);
  const double drag_per_mass = quad.translational_drag / quad.mass;
  const Eigen::Vector2d air = airspeed * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  std::vector<WcertCondition> starts;
  for (double offset : {std::numbers::pi, 0.5 * std::numbers::pi, -0.5 * std::numbers::pi, 0.0}) {
    WcertCondition start{airspeed, heading, compensate_drag};
    start.acceleration = magnitude * Eigen::Vector2d(std::cos(heading + offset), std::sin(heading + offset));
    if ((drag_per_mass * air + start.acceleration).norm() <= max_force) {
      starts.push_back(start);
    } else if (infeasible) {
      ++*infeasible;
    }
  }
  return starts;
}

}  // namespace heliguard::wcert
