// The avoidance's mode logic: a maneuver's start, its clear rule and its exit check.
#include <heliguard/safety/mode_logic.h>

#include <algorithm>

namespace heliguard::safety {

ManeuverModel ManeuverModelFor(const SafetyParams& params, const dynamics::QuadrotorParams& quad,
                               const Eigen::Vector2d& wind_drag) {
  return {params.max_acceleration, MaxManeuverForce(quad), quad.translational_drag / quad.mass, params.compensate_drag,
          wind_drag};
}

ManeuverStart StartManeuver(const SafetyController& safety, double t, const Eigen::Vector2d& own_fix,
                            const Eigen::Vector2d& own_velocity, const dynamics::QuadrotorParams& quad,
                            const Eigen::Vector2d& wind_drag) {
  ManeuverStart start;
  start.decision = safety.Decide(t, own_fix, own_velocity);
  start.heading.heading = start.decision.heading;
  const SafetyParams& p = safety.params();
  if (!start.decision.intruder || !p.drag_limited_heading) return start;
  // Eq. 6's heading, unless the drag-limited point mass says it would not pass clear.
  const IntruderTrack& track = safety.track(*start.decision.intruder);
  const reach::GuardedSet* set = safety.guarded_set(*start.decision.intruder);
  const double target = p.min_separation + (set->widened_model() != nullptr ? set->inflation() : 0.0);
  start.heading = ChooseHeading(ManeuverModelFor(p, quad, wind_drag), start.decision.heading, target, p.heading_margin,
                                own_fix - track.PositionAt(t), own_velocity, track.velocity());
  return start;
}

double ClearRule(const SafetyController& safety, std::optional<std::uint32_t> avoided, double start_range, double t,
                 const Eigen::Vector2d& own_fix, const Eigen::Vector2d& own_velocity) {
  const std::optional<std::size_t> i = avoided ? safety.FindTrack(*avoided) : std::nullopt;
  if (!i) return 1.0;  // no track (or it is gone): nothing left to avoid
  const IntruderTrack& track = safety.track(*i);
  const Eigen::Vector2d rel = own_fix - track.PositionAt(t);
  const Eigen::Vector2d rel_v = own_velocity - track.velocity();
  // The along-track coordinate x . v / |v|: positive past the closest approach.
  const double along = rel.dot(rel_v) / std::max(rel_v.norm(), 1e-6);
  const double sets = safety.Margin(t, own_fix, own_velocity);
  const double paper = std::min({rel.norm() - start_range, along, sets});
  if (safety.maneuvering_guarded(*i)) {
    const double own = safety.ManeuveringMarginNow(*i, t, own_fix, own_velocity);
    const double others = safety.MarginExcept(*avoided, t, own_fix, own_velocity);
    return std::max(paper, std::min(own - safety.params().maneuvering_clear, others));
  }
  return paper;
}

double ExitMargin(SafetyController& safety, double t, const Eigen::Vector2d& own_fix,
                  const Eigen::Vector2d& own_velocity, const Eigen::Vector2d& force, const Eigen::Vector2d& waypoint,
                  const Eigen::Vector2d& wind_drag, const dynamics::QuadrotorParams& quad,
                  const control::PositionControllerParams& position, control::PredictedReturn& scratch) {
  control::PredictReturn(quad, position, own_fix, own_velocity, force, waypoint, wind_drag, {}, scratch);
  return safety.ReturnMargin(t, scratch) - safety.params().return_margin;
}

}  // namespace heliguard::safety
