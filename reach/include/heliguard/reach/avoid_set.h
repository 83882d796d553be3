// The closed-form avoid set K_h of paper section IV-A (eq. 7 and 8, with the squares restored).
#pragma once

#include <heliguard/reach/avoid_set_model.h>

#include <Eigen/Core>

#include <vector>

namespace heliguard::reach {

/// Horizontal state of the ownship relative to the intruder: position p_own - p_intruder (m)
/// and velocity v_own - v_intruder (m/s), in any fixed horizontal frame (NE, say).
struct RelativeState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
};

/// The encounter frame: the world frame rotated so that the relative velocity points along -y
/// (the paper's convention). For a zero relative velocity it is the world frame itself.
class EncounterFrame {
 public:
  /// The frame for relative velocity `velocity` (m/s).
  static EncounterFrame For(const Eigen::Vector2d& velocity);

  Eigen::Vector2d ToEncounter(const Eigen::Vector2d& world) const;
  Eigen::Vector2d ToWorld(const Eigen::Vector2d& encounter) const;
  /// A direction angle measured from +x in the encounter frame, as measured from +x in the world.
  double AngleToWorld(double encounter_angle) const;
  /// Rotation from world to encounter frame, rad.
  double rotation() const { return rotation_; }

 private:
  explicit EncounterFrame(double rotation);
  double rotation_;
  double c_, s_;
};

/// One point of the boundary dK_h in the encounter frame, with its optimal heading.
struct BoundarySample {
  double theta = 0.0;  ///< optimal acceleration direction from +x, encounter frame, rad
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< m
};

/// K_h for a maximum acceleration a (m/s^2) and separation r (m), at any relative speed v.
///
/// In the encounter frame, a maneuver started at the boundary point of heading th with full
/// acceleration a along th just touches the circle of radius r at r (cos th, sin th) after
/// T = v sin(th) / a:
///   x(th) = (r - v^2 sin^2(th) / (2a)) cos(th),  y(th) = (r + v^2 (1 + cos^2(th)) / (2a)) sin(th)
/// for th in [0, th_c] (the right branch, x >= 0) and [pi - th_c, pi] (its mirror), with
/// sin(th_c) = sqrt(2 a r) / v when v^2 > 2 a r and th_c = pi/2 otherwise (pure braking: the
/// head-on point is r + v^2 / (2a)). On [0, th_c] x decreases and y increases with th, so the
/// right branch is the graph y = Y(x) of a function over [0, r]. K_h is the region under the
/// branches and above the lower half of the circle: {|x| < r, -sqrt(r^2 - x^2) < y < Y(|x|)}.
/// A point on the boundary is outside.
///
/// As an AvoidSetModel: CircumscribedBoundary is AvoidSetPolygon (guarded_set.h), Extent is
/// max(v sqrt(2 r / a), r + v^2 / (2a)) + r (a bound on the top, plus r across).
class AvoidSet final : public AvoidSetModel {
 public:
  /// Throws std::invalid_argument unless both are finite and > 0.
  AvoidSet(double max_acceleration, double min_separation);

  double max_acceleration() const override { return a_; }  ///< m/s^2
  double min_separation() const override { return r_; }    ///< m
  std::vector<Eigen::Vector2d> CircumscribedBoundary(double v, double lift, int resolution) const override;
  double Extent(double v) const override;

  // --- the boundary at relative speed v (m/s, finite, >= 0; checked) -----------------------
  /// th_c, rad, in (0, pi/2].
  double CriticalAngle(double v) const;
  /// Boundary point of heading th (eq. 7), encounter frame, m.
  Eigen::Vector2d BoundaryPoint(double theta, double v) const;
  /// Maneuver time from the boundary point of heading th to the touch, v sin(th) / a, s.
  double ManeuverTime(double theta, double v) const;
  /// Worst-case minimum maneuver distance y(th_c) = v sqrt(2 r / a) (or r + v^2/(2a) when
  /// braking is possible), m.
  double Wcmmd(double v) const override;
  /// Exact inversion of eq. 7: the heading th of the boundary point with lateral coordinate x
  /// (m, |x| <= r): th in [0, th_c] for x >= 0, in [pi - th_c, pi] for x < 0. Safeguarded Newton
  /// on the monotone x(th), to ~1e-15 rad.
  double HeadingAtOffset(double x, double v) const;
  /// Y(|x|): the boundary's y above lateral offset x (|x| <= r), m.
  double UpperBoundary(double x, double v) const;
  /// Area of K_h, m^2, in closed form (the integrals of sin^2, sin^4, sin^6 over [0, th_c]).
  double Area(double v) const;
  /// `per_branch` points of each branch, th evenly spaced, ordered along the boundary from
  /// (r, 0) over the top to (-r, 0).
  std::vector<BoundarySample> SampleBoundary(double v, int per_branch) const;

  // --- queries on a relative state -----------------------------------------------------------
  /// Whether the state is strictly inside K_h.
  bool Contains(const RelativeState& s) const;
  /// Euclidean distance to dK_h, m: negative inside, positive outside.
  double SignedDistance(const RelativeState& s) const;
  /// Optimal acceleration heading (world frame, rad) by exact inversion: the state keeps its
  /// lateral offset x as it closes at constant relative velocity, so it meets the boundary at
  /// (x, Y(|x|)); the heading is that point's th. Exact for a state on the boundary.
  double OptimalHeading(const RelativeState& s) const override;
  /// AvoidSet(max_acceleration(), min_separation() + inflation). Throws std::invalid_argument
  /// for a negative or non-finite inflation.
  std::shared_ptr<const AvoidSetModel> Widened(double inflation) const override;
  /// The paper's rule: th of the nearest of `grid_points` boundary points (half per branch,
  /// evenly spaced in th), world frame. Off the boundary it picks the point closest in the
  /// plane, not the one the state will reach: the two agree on the boundary up to half a grid
  /// step (th_c / (grid_points - 2)) and drift apart away from it.
  double OptimalHeadingNearest(const RelativeState& s, int grid_points = 120) const;
  /// Time left before the maneuver must start, s: (y - Y(|x|)) / v when the state closes on the
  /// intruder with |x| < r (<= 0 inside K_h: the start is overdue); +infinity when no maneuver
  /// is ever needed (|x| >= r, or past the intruder and outside the circle). With v = 0: 0
  /// inside the circle, +infinity outside.
  double TimeToManeuver(const RelativeState& s) const;

 private:
  void CheckSpeed(double v) const;
  // Distance from p (encounter frame) to the right branch at speed v.
  double DistanceToRightBranch(const Eigen::Vector2d& p, double v) const;

  double a_;
  double r_;
};

/// Smallest range (m) over [0, horizon] s when the ownship applies the full acceleration a_max
/// of `set` along the constant heading OptimalHeading(start) from the start on: the relative
/// kinematics is integrated exactly (constant acceleration) and sampled every `dt` s, then the
/// best sample is refined by golden section (the range is smooth). Used to check that the
/// closed-form control keeps a state outside K_h clear of the circle.
double MinimumRangeUnderOptimalHeading(const AvoidSet& set, const RelativeState& start,
                                       double horizon, double dt = 1e-3);

}  // namespace heliguard::reach
