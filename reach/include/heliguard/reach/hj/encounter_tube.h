// The HJ avoid tube of the paper's problem (hj::EncounterDoubleIntegrator) and its comparison
// with the closed form of eq. 7: a second numerical witness beside Ipopt.
#pragma once

#include <heliguard/reach/flat_polygon.h>
#include <heliguard/reach/hj/games.h>
#include <heliguard/reach/hj/solver.h>
#include <heliguard/reach/hj/value_function.h>

#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace heliguard::reach::hj {

/// The nondimensional grid (lengths in r_min, speeds in sqrt(a_max r_min)) and how it is solved.
/// The defaults cover every relative speed up to 15.8 (100 m/s at a_max = 2 m/s^2, r_min = 20 m)
/// with a margin of the horizon on every side. The horizon, 1.6, exceeds the longest maneuver of
/// eq. 7, sqrt(2) (at the critical heading, for v^2 > 2 a r; pure braking takes v / a <= sqrt(2)
/// otherwise), so the tube is the infinite-horizon avoid set.
struct EncounterTubeOptions {
  double cell = 0.125;   ///< spacing of xi and eta; s is spaced 2 cells, > 0
  double xi_max = 2.0;   ///< xi in [-xi_max, xi_max]
  double eta_lo = -2.0;  ///< eta in [eta_lo, eta_hi]
  double eta_hi = 24.0;
  double s_lo = 0.3;     ///< s in [s_lo, s_hi], s_lo > 0 (the frame turns at |u_x| / s)
  double s_hi = 17.5;
  double horizon = 1.6;
  /// Local Lax-Friedrichs: the global bound on |dH/dp_xi| is |eta| / s at the grid's worst
  /// corner (80 with the defaults), whose dissipation would smear the set everywhere.
  SolverOptions solver = {SpatialScheme::kEno2, Dissipation::kLocal, TimeScheme::kRk2, 0.75, 1};
};

/// The tube from the unit capture disk. Throws std::invalid_argument for options out of range.
ValueFunction SolveEncounterTube(const EncounterTubeOptions& options);

/// K_h at one (a_max, v, r_min) from the tube, beside eq. 7's, in the encounter frame (m).
struct ClosedFormComparison {
  FlatPolygon slice;              ///< the tube's zero level at s = v / sqrt(a r), scaled by r
  double cell = 0.0;              ///< the tube's largest plane spacing, scaled by r, m
  double tube_to_closed = 0.0;    ///< max over the slice's vertices of the distance to dK_h, m
  double closed_to_tube = 0.0;    ///< max over dK_h (sampled) of the distance to the slice, m
  Eigen::Vector2d worst_tube = Eigen::Vector2d::Zero();    ///< where tube_to_closed is reached
  Eigen::Vector2d worst_closed = Eigen::Vector2d::Zero();  ///< where closed_to_tube is reached
  /// The larger of the two, in cells.
  double worst_cells() const { return std::max(tube_to_closed, closed_to_tube) / cell; }
};

/// Throws std::invalid_argument if the speed's slice lies outside the tube's s axis or the set
/// is empty there.
ClosedFormComparison CompareWithClosedForm(const ValueFunction& tube, double max_acceleration, double speed,
                                           double min_separation);

/// eq. 7's boundary of K_h (a_max, r_min) as one closed ring (m), in the frame where the relative
/// velocity is `velocity` (m/s): the two branches over the top, `per_branch` points each, from
/// (r, 0) to (-r, 0) of the encounter frame, then the lower half of the circle back to (r, 0),
/// `circle_points` + 1 points.
std::vector<Eigen::Vector2d> ClosedFormRing(double max_acceleration, double min_separation,
                                            const Eigen::Vector2d& velocity, int per_branch, int circle_points);

/// A nondimensional slice (lengths in r_min) against eq. 7's K_h for the nondimensional relative
/// velocity `relative_velocity` (ownship minus intruder, in the slice's frame: K_h is rotated to
/// it), everything scaled to metres by r_min. `cell` is the slice's grid spacing, nondimensional.
/// Throws std::invalid_argument for an empty slice.
ClosedFormComparison CompareSliceWithClosedForm(const FlatPolygon& slice, const Eigen::Vector2d& relative_velocity,
                                                double cell, double max_acceleration, double min_separation);

/// The tube of a maneuvering intruder (hj::ManeuveringIntruder) in the intruder's frame,
/// nondimensional: axes r_x in [x_lo, x_hi], r_y in [-y_max, y_max], q_x and q_y in
/// [-q_max, q_max]. Slice it at the ownship's velocity q with ZeroLevelSlice(tube, 0, 1,
/// {0, 0, q_x, q_y}). The defaults suit an intruder at up to 4 (67 m/s at a_max = 14 m/s^2,
/// r_min = 20 m): its K_h reaches sqrt(2) (4 + q_max) ahead.
struct ManeuveringTubeOptions {
  IntruderManeuvers maneuvers;
  double cell = 0.125;           ///< spacing of r, > 0
  double velocity_cell = 0.25;   ///< spacing of q, > 0
  double x_lo = -3.0;
  double x_hi = 10.0;
  double y_max = 4.0;
  /// Must exceed the slices' |q| by the horizon (|dq/dt| <= 1 + turn_rate q_max); rounded up to
  /// a multiple of velocity_cell, so that q = 0 and its multiples are nodes.
  double q_max = 2.0;
  double horizon = 1.6;          ///< how long the intruder may maneuver against the ownship
  SolverOptions solver = {SpatialScheme::kEno2, Dissipation::kLocal, TimeScheme::kRk2, 0.75, 1};
};

/// Throws std::invalid_argument for options out of range.
ValueFunction SolveManeuveringTube(const ManeuveringTubeOptions& options);
/// The grid SolveManeuveringTube solves on, and the description it gives the tube (for a reader
/// that checks a loaded tube is the one it expects). Throw like it.
Grid ManeuveringTubeGrid(const ManeuveringTubeOptions& options);
std::string ManeuveringTubeDescription(const IntruderManeuvers& maneuvers);

}  // namespace heliguard::reach::hj
