// The set the hybrid controller guards: K_h grown for early reaction and position uncertainty.
#pragma once

#include <heliguard/reach/avoid_set.h>
#include <heliguard/reach/flat_polygon.h>

#include <Eigen/Core>

#include <memory>

namespace heliguard::reach {

/// How a GuardedSet is built.
struct GuardedSetOptions {
  /// Samples of each branch of dK_h (and of the half circle), >= 8. 64 keeps the polygon's area
  /// within 1.2e-4 above the exact area over a_max 2..15 m/s^2, v 15..100 m/s, and the build fast.
  int points_per_branch = 64;
  /// How far the flattened offset arcs may stand off the exact arcs, m, > 0 (outward: they are
  /// circumscribed, so the polygon never cuts into the set).
  double arc_chord_error = 1e-3;
  /// Inflate by widening the separation instead of offsetting by a disk: G = K_h(r + rho) (+)
  /// [0, v tau] e_y, from AvoidSetModel::Widened (a model that cannot widen is an error). It
  /// contains the disk offset (a maneuver that fails r from q fails r + rho from every point
  /// within rho of q), and its boundary is the widened model's: the heading that
  /// model gives at an estimate within rho of the truth keeps the truth r clear in the closed
  /// form, which the disk offset promises only for some heading, not for the estimate's.
  bool widen_separation = false;
};

/// G = K_h (+) [0, v tau] e_y (+) disk(rho), in the encounter frame at relative speed v, for any
/// AvoidSetModel K_h (the closed form's is described here); with
/// GuardedSetOptions::widen_separation, K_h at r + rho raised by v tau instead.
///
/// Early reaction by tau (s) is the Minkowski sum with the segment v tau along +y. K_h is
/// vertically convex ({lower(x) < y < upper(x)} over |x| < r), so that sum is exactly K_h with
/// its upper boundary raised by v tau (and vertical sides from (+-r, 0) to (+-r, v tau)): it is
/// built that way, without approximation. The position uncertainty rho (m) is then the
/// Minkowski sum with a disk, made in closed form on the convex hull of that polygon (the closed
/// form's K_h, raised, is convex; another model's set is replaced by its hull): every edge moved
/// out by rho along its normal, and between two edges the arc of radius rho about their vertex.
/// All queries run on doubles and never allocate.
///
/// The polygon contains the exact set G: K_h's curved pieces are circumscribed by tangent
/// polylines (AvoidSetPolygon), and the offset's arcs by polylines whose edges are tangent to
/// them. It stands off G by at most the tangent polylines' gap (a few mm at 64 samples per
/// branch) plus arc_chord_error.
class GuardedSet {
 public:
  /// Throws std::invalid_argument for v < 0 or non-finite, tau < 0, rho < 0, bad options, or
  /// widen_separation with a model that cannot widen.
  GuardedSet(const AvoidSetModel& avoid, double speed, double reaction_time, double inflation,
             const GuardedSetOptions& options = {});

  /// Whether an encounter-frame point (m) is inside. Allocation-free.
  bool ContainsPoint(const Eigen::Vector2d& encounter_point) const { return polygon_.Contains(encounter_point); }
  /// Whether a relative state is inside, rotating it into the encounter frame without
  /// trigonometry. The set is built for one speed: the state's |velocity| is assumed to be it
  /// (the caller rebuilds or picks another set when the speed changes). Allocation-free.
  bool Contains(const RelativeState& s) const;

  /// A witness of membership, m: for an encounter-frame point with lower and upper boundaries
  /// L(x) < U(x) above and below it, -min(y - L(x), U(x) - y), i.e. negative inside (minus the
  /// vertical depth), positive outside; beside the set it is the lateral gap plus the vertical
  /// clearance at the set's edge. Its sign is exact for the vertically convex sets built here
  /// and it is continuous across the upper and lower boundaries (where a closing ownship enters),
  /// but it jumps at the set's short vertical sides (x = +-(r + rho)): from minus the local
  /// depth to the lateral gap. Allocation-free.
  double VerticalMargin(const Eigen::Vector2d& encounter_point) const;
  /// Same for a relative state (rotated as in Contains()).
  double VerticalMargin(const RelativeState& s) const;
  /// The encounter-frame coordinates of a relative state (no trigonometry).
  static Eigen::Vector2d ToEncounter(const RelativeState& s);

  double area() const { return polygon_.SignedArea(); }  ///< m^2
  const FlatPolygon& polygon() const { return polygon_; }
  double speed() const { return speed_; }
  double reaction_time() const { return reaction_time_; }
  double inflation() const { return inflation_; }
  /// The widened model whose boundary this set is (widen_separation), or null (disk offset):
  /// the one to take the maneuver's heading from.
  const AvoidSetModel* widened_model() const { return widened_.get(); }

 private:
  std::shared_ptr<const AvoidSetModel> widened_;
  FlatPolygon polygon_;
  double speed_, reaction_time_, inflation_;
};

/// A polygon that contains K_h raised by `lift` m (early reaction), in the encounter frame:
/// counter-clockwise, from (r, 0) up the right branch, over the apex, down the left branch, along
/// the lower half circle. Each branch passes through `per_branch` boundary samples and turns at
/// the intersections of their tangents (K_h is convex: the outward normal at the point of
/// heading th is (cos th, sin th)); the half circle is circumscribed by `per_branch` edges.
std::vector<Eigen::Vector2d> AvoidSetPolygon(const AvoidSet& avoid, double speed, double lift,
                                             int per_branch);

}  // namespace heliguard::reach
