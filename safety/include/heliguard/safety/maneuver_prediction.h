// The maneuver flown as a drag-limited point mass: how close an intruder passes a fixed-heading
// maneuver when drag caps the ownship's speed, as the closed form's vehicle (constant a_max,
// no top speed) does not; and the heading a maneuver flies when eq. 6's would not keep clear.
#pragma once

#include <Eigen/Core>

namespace heliguard::safety {

/// The ownship's horizontal motion under the maneuver's control law (ManeuverForceFor), as a
/// point mass with the plant's linear drag:
///   dv/dt = f(v) - k v - w,  f(v) = ManeuverForceFor(heading, a_max, compensate_drag, k, v, w, max_force),
/// with k = drag_per_mass (ct/m) and w = wind_drag, the wind's drag as the waypoint controller
/// learned it (it adds w to cancel the wind: the plant's drag is -k (v - wind) = -k v - w for
/// the learned w). With compensate_drag, f is a_max along the heading plus k v + w, cut to
/// max_force (the thrust's limit), and the drag then caps the speed: the top air speed is
/// max_force / k (51 m/s for the paper's quadrotor), and the acceleration falls as the speed
/// nears it. Without it (the paper's maneuver), f is a_max along the heading, as
/// ManeuverForceFor flies it, and the top air speed a_max / k. What the model leaves out is the
/// attitude's response (the force acts at once), which is what the WCERT's early reaction
/// covers.
struct ManeuverModel {
  double acceleration = 0.0;   ///< a_max, m/s^2, > 0
  double max_force = 0.0;      ///< the largest horizontal specific force (MaxManeuverForce), m/s^2, > 0
  double drag_per_mass = 0.0;  ///< ct / m, 1/s, >= 0 (0: the closed form's vehicle)
  bool compensate_drag = false;  ///< SafetyParams::compensate_drag
  Eigen::Vector2d wind_drag = Eigen::Vector2d::Zero();  ///< m/s^2 NE

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// Where a predicted maneuver passes the intruder.
struct PredictedPass {
  double miss = 0.0;  ///< the smallest horizontal range, m
  double time = 0.0;  ///< s from now when it comes
};

/// The closest approach of an intruder flying straight at `intruder_velocity` (m/s NE) to the
/// ownship at `relative_position` (ownship less intruder, m NE) and `own_velocity` (m/s NE),
/// which maneuvers along `heading` (rad from north) from now on, under `model`. Integrated
/// with RK4 at 0.05 s (at most 1/20 of the drag's time constant) until the ownship's velocity
/// has settled (its acceleration below 1e-3 m/s^2), then closed in form along the straight
/// relative motion left; at most kHorizon s (the closed form's vehicle, drag 0, never settles).
/// `model` must be valid. No allocation.
PredictedPass PredictPass(const ManeuverModel& model, double heading, const Eigen::Vector2d& relative_position,
                          const Eigen::Vector2d& own_velocity, const Eigen::Vector2d& intruder_velocity);
inline constexpr double kHorizon = 300.0;  ///< s

/// The heading a maneuver flies, and why.
struct HeadingChoice {
  double heading = 0.0;      ///< rad from north
  double closed_form_miss = 0.0;  ///< the predicted miss (PredictPass) of eq. 6's heading, m
  double miss = 0.0;         ///< the predicted miss of `heading`, m
  bool replaced = false;     ///< eq. 6's heading was replaced
};

/// Eq. 6's heading `closed_form` (rad) when its predicted pass keeps `target` (m); otherwise the
/// heading, of kHeadingSamples evenly spaced from north, whose predicted miss is the largest, if
/// that beats eq. 6's by `margin` (m, >= 0), else eq. 6's still. Eq. 6 is optimal for the
/// closed form's vehicle, which has no top speed: where it runs the ownship ahead of a faster
/// intruder, which the drag-limited one cannot outrun (a helicopter overtaking at 50-60 m/s), a
/// heading away from the intruder's path passes it instead. Where eq. 6's heading is near the
/// model's best too (a late activation, which no heading saves), the margin keeps it rather
/// than a sample a few degrees off that the prediction, whose error against the 6-DOF flight is
/// larger, cannot tell from it. `model` must be valid. No allocation.
HeadingChoice ChooseHeading(const ManeuverModel& model, double closed_form, double target, double margin,
                            const Eigen::Vector2d& relative_position, const Eigen::Vector2d& own_velocity,
                            const Eigen::Vector2d& intruder_velocity);
inline constexpr int kHeadingSamples = 72;  ///< every 5 deg

}  // namespace heliguard::safety
