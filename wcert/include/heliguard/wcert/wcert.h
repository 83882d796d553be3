// Worst-case earlier reaction time (paper Algorithm 1): how much earlier than the closed-form
// boundary the 6-DOF quadrotor must start the maneuver to keep r_min.
#pragma once

#include <heliguard/control/flight_controller.h>
#include <heliguard/dynamics/quadrotor_params.h>
#include <heliguard/safety/wcert_table.h>

#include <Eigen/Core>

#include <vector>

namespace heliguard::wcert {


/// How the ownship flies when the maneuver starts, and which maneuver it flies. The default is
/// the paper's case: at rest, the plain maneuver.
struct WcertCondition {
  /// Level flight in trim (its tilt cancelling the drag) at this air speed, m/s, >= 0 ...
  double airspeed = 0.0;
  /// ... along this heading, rad from north (the encounter's relative velocity points north).
  double direction = 0.0;
  /// The maneuver cancels the drag of its air velocity (SafetyParams::compensate_drag).
  bool compensate_drag = false;
  /// Accelerating at this (m/s^2, N and E; zero: in trim): a start out of trim, as a
  /// second maneuver's while the waypoint controller brakes the vehicle back to cruise. It
  /// starts in the tilt whose horizontal specific force is this plus the drag's, held steady
  /// until the maneuver's first tick; the displacement is still measured from the constant
  /// velocity path (the guarded set's assumption). Its force must be within the thrust's.
  Eigen::Vector2d acceleration = Eigen::Vector2d::Zero();
};

/// The starts out of trim at `magnitude` m/s^2 from level flight at `airspeed` (m/s) along
/// `heading` (rad from north), flying the maneuver `compensate_drag` says: accelerating against
/// the air velocity, across it either way and along it, in that order. A start whose force with
/// the drag of its air velocity is beyond the thrust's (safety::MaxManeuverForce of `quad`) is
/// left out, the vehicle cannot be in it, and counted in `infeasible` when given.
std::vector<WcertCondition> OutOfTrimStarts(const dynamics::QuadrotorParams& quad, double airspeed, double heading,
                                            bool compensate_drag, double magnitude, int* infeasible = nullptr);

/// The ownship's horizontal displacement (m, N and E) from its constant-velocity path (from
/// rest, in the paper's case), sampled every `step` s, while it flies the maneuver as the hybrid
/// controller's safety mode does: full a_max along a fixed heading, converted to roll and pitch
/// at the current yaw at each controller tick (eq. 9, or the exact inverse when compensating
/// drag), tracked by the attitude controller with the altitude held, the first maneuver tick one
/// controller period after the start (the mode switch waits for the next tick: the worst phase)
/// with the trim command before it; or ideally (kinematic: a t^2 / 2 along the heading from the
/// start, whatever the condition).
struct ManeuverResponse {
  double step = 0.0;
  std::vector<Eigen::Vector2d> displacement;
};

/// Runs the worst-case search. Head-on with the quadrotor at rest (the paper's case): the
/// helicopter approaches at relative speed v, the maneuver starts `wcert` s before the boundary
/// point of heading th (the apex th_c by default).
///
/// The quadrotor's response does not depend on the helicopter, so FastSearch() simulates it once
/// per (a, th) and evaluates every candidate WCERT on the stored response, while LinearSearch()
/// is Algorithm 1 literally (a fresh simulation per candidate). Both evaluate the same candidates
/// on the same samples and return the same grid value.
class WcertSearch {
 public:
  WcertSearch(safety::WcertConfiguration configuration, const dynamics::QuadrotorParams& quad = {},
              const control::FlightControllerParams& control = {}, double min_separation = 20.0,
              double step = 1e-3);

  /// The response to full acceleration `a` (m/s^2) along `heading` (rad from north) for
  /// `duration` s, from `condition`.
  ManeuverResponse Respond(double a, double heading, double duration, const WcertCondition& condition = {}) const;

  /// min_t |x(t)| (m) for a maneuver started wcert s before the boundary point of heading th
  /// (encounter frame, th in [0, th_c]) at relative speed v, using `response` (which must cover
  /// the encounter: see Duration()).
  double MinDistance(const ManeuverResponse& response, double a, double v, double theta, double wcert) const;
  /// worst_case(wcert) of Algorithm 1: simulates afresh and returns min_t |x(t)|.
  double WorstCase(double a, double v, double theta, double wcert, const WcertCondition& condition = {}) const;

  /// Algorithm 1: wcert = 0, dt, 2 dt, ... until the minimum distance reaches r_min. Both
  /// searches throw std::invalid_argument unless dt and max_wcert are finite and > 0, and
  /// std::runtime_error when no WCERT up to max_wcert suffices.
  double LinearSearch(double a, double v, double theta, double dt, double max_wcert = 5.0,
                      const WcertCondition& condition = {}) const;
  /// The same grid value from one simulation (extended as the candidates need it).
  double FastSearch(double a, double v, double theta, double dt, double max_wcert = 5.0,
                    const WcertCondition& condition = {}) const;

  /// Simulated time that covers the closest approach for any wcert up to max_wcert, s.
  double Duration(double a, double v, double theta, double max_wcert) const;
  /// The heading (world, rad) the maneuver from boundary point th uses.
  double Heading(double a, double v, double theta) const;

  safety::WcertConfiguration configuration() const { return configuration_; }
  const dynamics::QuadrotorParams& quad() const { return quad_; }
  double min_separation() const { return r_; }

 private:
  class Responder;
  safety::WcertConfiguration configuration_;
  dynamics::QuadrotorParams quad_;
  control::FlightControllerParams control_;
  double r_;
  double step_;
};

}  // namespace heliguard::wcert
