// The avoidance's mode logic (position -> safety -> position), as the hybrid controller flies it
// and a live service must: what a maneuver starts with, and when it may end. Functions of the
// safety controller and the ownship's estimated state; the caller keeps the maneuver's own
// state (the intruder avoided, the range at the start, the heading) and its clock.
#pragma once

#include <heliguard/control/position_controller.h>
#include <heliguard/dynamics/quadrotor_params.h>
#include <heliguard/safety/maneuver_prediction.h>
#include <heliguard/safety/safety_controller.h>

#include <Eigen/Core>

#include <cstdint>
#include <optional>

namespace heliguard::safety {

/// The point mass of the maneuver that `params` fly on `quad` (ManeuverModel): a_max, the
/// thrust's limit (MaxManeuverForce), ct / m, the drag compensation, and `wind_drag` (m/s^2 NE),
/// the wind drag the waypoint controller had learned.
ManeuverModel ManeuverModelFor(const SafetyParams& params, const dynamics::QuadrotorParams& quad,
                               const Eigen::Vector2d& wind_drag);

/// What a maneuver starts with.
struct ManeuverStart {
  /// The decision at the start (SafetyController::Decide): the most urgent intruder, eq. 6's
  /// heading, the range.
  SafetyDecision decision;
  /// The heading to fly: decision.heading, or, with SafetyParams::drag_limited_heading, what
  /// ChooseHeading makes of it against r_min plus, for a widened set, its inflation.
  HeadingChoice heading;
};

/// The maneuver's start at time t (s) for the ownship at `own_fix` (m NE) and `own_velocity`
/// (m/s NE), with the wind drag learned (`wind_drag`, m/s^2 NE; see ManeuverModelFor).
/// Allocation-free.
ManeuverStart StartManeuver(const SafetyController& safety, double t, const Eigen::Vector2d& own_fix,
                            const Eigen::Vector2d& own_velocity, const dynamics::QuadrotorParams& quad,
                            const Eigen::Vector2d& wind_drag);

/// The clear rule of a maneuver avoiding `avoided` (its ICAO address; empty, or no track of it
/// left: 1, nothing to avoid), started at range `start_range` (m): positive when it may end.
/// The paper's rule with a condition added: past the closest approach (the relative position's
/// along-track coordinate positive) and the range above its value at the start, both (so that a
/// GPS fix that jumps the range up right after the start does not end it), and outside every
/// guarded set (another intruder's re-targets the maneuver instead, and "position" entered
/// inside the avoided one's would start it again at once). Against an intruder the maneuvering
/// set guards, also once that set, as it would be rebuilt at the ownship's speed now, is
/// SafetyParams::maneuvering_clear clear and every other intruder's set is clear. m; allocation-free.
double ClearRule(const SafetyController& safety, std::optional<std::uint32_t> avoided, double start_range, double t,
                 const Eigen::Vector2d& own_fix, const Eigen::Vector2d& own_velocity);

/// The exit check (SafetyParams::checked_exit): the margin (m) by which the return the waypoint
/// controller would fly from the ownship's fix, velocity and horizontal specific force
/// (`force`, m/s^2 NE: control::HorizontalSpecificForce) to `waypoint` (m NE), with the wind
/// drag it resumes with (`wind_drag`), keeps clear of every guarded set
/// (SafetyController::ReturnMargin), less SafetyParams::return_margin: positive when the return
/// is clear. `scratch` holds the prediction. Allocation-free once the sets it needs are built.
double ExitMargin(SafetyController& safety, double t, const Eigen::Vector2d& own_fix,
                  const Eigen::Vector2d& own_velocity, const Eigen::Vector2d& force, const Eigen::Vector2d& waypoint,
                  const Eigen::Vector2d& wind_drag, const dynamics::QuadrotorParams& quad,
                  const control::PositionControllerParams& position, control::PredictedReturn& scratch);

}  // namespace heliguard::safety
