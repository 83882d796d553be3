// Numerical optima of the avoidance problems by direct transcription and Ipopt, to validate
// the closed form. Ipopt appears in no public header.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace heliguard::reach {

/// How the optimal-control problems are transcribed and solved.
///
/// Transcription: trapezoidal collocation of the relative double integrator x'' = u with node
/// values of position, velocity and control on a uniform grid of `intervals` intervals; the
/// control bound |u| <= a_max at every node; path constraints |x| >= r_min at every node and at
/// every interval midpoint (the midpoint position of the trapezoidal scheme's quadratic
/// interpolant, x_k + h (3 v_k + v_{k+1}) / 8), which quarters the chord sag of a node-only
/// constraint. Trapezoidal is exact for the constant controls that turn out optimal, so the
/// discretisation error left is the sag between constraint points. The problem is solved in
/// units of r_min and sqrt(r_min / a_max), where every number is O(1)-O(10).
/// Derivatives: exact sparse Jacobian and exact sparse Hessian of the Lagrangian (no
/// quasi-Newton), unless `quasi_newton` is set (the L-BFGS baseline of the benchmark).
struct TranscriptionOptions {
  int intervals = 200;      ///< >= 10
  double tolerance = 1e-9;  ///< Ipopt `tol` (scaled problem)
  int max_iterations = 3000;
  bool quasi_newton = false;
  int print_level = 0;      ///< Ipopt output, 0..12
};

/// What Ipopt reported. A result whose `success` is false must not be used as a value.
struct SolveReport {
  bool success = false;
  /// Ipopt's ApplicationReturnStatus by name, e.g. "Solve_Succeeded",
  /// "Maximum_Iterations_Exceeded"; "Initialize: <status>" if Ipopt could not start.
  std::string status;
  int iterations = 0;
  double solve_time = 0.0;  ///< s, wall clock
};

/// A transcribed trajectory in the encounter frame (physical units).
struct TranscribedTrajectory {
  std::vector<double> time;             ///< s
  std::vector<Eigen::Vector2d> position;  ///< m
  std::vector<Eigen::Vector2d> control;   ///< m/s^2
};

/// Check 1, the paper's problem (5): from (x0, v0) maximize l(x(T)) = |x(T)|^2 - r^2 over a
/// horizon T (s) with |u| <= a_max.
struct TerminalClearanceResult {
  SolveReport report;
  double clearance = 0.0;  ///< l(x(T)), m^2
  TranscribedTrajectory trajectory;
};
TerminalClearanceResult MaximizeTerminalClearance(double a_max, double r_min,
                                                  const Eigen::Vector2d& x0,
                                                  const Eigen::Vector2d& v0, double horizon,
                                                  const TranscriptionOptions& options = {});

/// Check 2: for lateral offset x0 (m, |x0| < r_min) and relative speed v (m/s, along -y), the
/// smallest y0 from which some admissible control keeps |x(t)| >= r_min, over a horizon (s)
/// that must contain the closest approach; the range must be opening at its end.
struct MinimalDistanceResult {
  SolveReport report;
  double y0 = 0.0;  ///< m
  TranscribedTrajectory trajectory;
};
MinimalDistanceResult MinimalManeuverDistance(double a_max, double r_min, double v, double x0,
                                              double horizon, double y0_guess,
                                              const TranscriptionOptions& options = {});

/// Check 3: from (x0, v0), the largest minimum distance any admissible control achieves over
/// the horizon (s), with the range opening at its end.
struct BestMinimumDistanceResult {
  SolveReport report;
  double min_distance = 0.0;  ///< m, over the constraint points
  TranscribedTrajectory trajectory;
};
BestMinimumDistanceResult MaximizeMinimumDistance(double a_max, double r_min,
                                                  const Eigen::Vector2d& x0,
                                                  const Eigen::Vector2d& v0, double horizon,
                                                  const TranscriptionOptions& options = {});

}  // namespace heliguard::reach
