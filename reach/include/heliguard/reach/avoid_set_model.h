// What every avoid-set shape gives the rest of heliguard: the guarded set's polygon, the range
// its sets can span, the maneuver's distance and heading. The closed form of eq. 7 (AvoidSet)
// is the first implementation; a set computed another way plugs in here.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace heliguard::reach {

struct RelativeState;

/// An avoid set for one maneuver authority (max_acceleration) and separation (min_separation),
/// at any relative speed v (m/s), in the encounter frame (relative velocity along -y). The set
/// is vertically convex: {lower(x) < y < upper(x)} over an interval of x, which the guarded set
/// and its margin rely on. Implementations are immutable and safe to share between threads.
class AvoidSetModel {
 public:
  virtual ~AvoidSetModel() = default;

  virtual double max_acceleration() const = 0;  ///< m/s^2
  virtual double min_separation() const = 0;    ///< m

  /// A counter-clockwise polygon that contains the set at speed v raised by `lift` m along +y
  /// (the Minkowski sum with the segment [0, lift] e_y: early reaction), never cutting into it;
  /// `resolution` (>= 8) is the number of samples of each curved piece.
  virtual std::vector<Eigen::Vector2d> CircumscribedBoundary(double v, double lift, int resolution) const = 0;
  /// A bound (m) on the range from the intruder of every point of the set at speed v: a set
  /// farther than this plus its lift and inflation cannot be reached.
  virtual double Extent(double v) const = 0;
  /// The worst-case minimum maneuver distance at speed v (m): how far ahead along the relative
  /// velocity the set reaches (where the WCERT search starts its head-on encounter).
  virtual double Wcmmd(double v) const = 0;
  /// The heading (rad from north, world frame) to accelerate along from relative state `s`.
  virtual double OptimalHeading(const RelativeState& s) const = 0;
  /// The same model at separation min_separation() + `inflation` (m, finite, >= 0), or null when
  /// the model cannot give one (the guarded set then offsets it by a disk instead). A model that
  /// returns one promises that its set at r + rho contains its set at r offset by a disk of
  /// radius rho, which holds for every set of the form "no maneuver keeps the range above r":
  /// a maneuver that fails r from q fails r + rho from every point within rho of q.
  virtual std::shared_ptr<const AvoidSetModel> Widened(double inflation) const {
    static_cast<void>(inflation);
    return nullptr;
  }
};

}  // namespace heliguard::reach
