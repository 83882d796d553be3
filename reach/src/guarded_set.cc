// Building the guarded set: polygon of K_h, early-reaction lift, CGAL disk offset, flattening.
// This is the only translation unit of heliguard that includes CGAL.
#include <heliguard/reach/guarded_set.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Gps_circle_segment_traits_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/approximated_offset_2.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace heliguard::reach {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactPolygon = CGAL::Polygon_2<Kernel>;
using OffsetTraits = CGAL::Gps_circle_segment_traits_2<Kernel>;
using OffsetPolygon = OffsetTraits::Polygon_2;

void Require(bool ok, const char* field, double value, const char* range) {
  if (!ok) {
    std::ostringstream msg;
    msg << "GuardedSet: " << field << " = " << value << " is out of range: must be " << range;
    throw std::invalid_argument(msg.str());
  }
}

// Appends the curve's points from its source towards (not including) its target.
void FlattenCurve(const OffsetTraits::X_monotone_curve_2& c, double chord_error,
                  std::vector<Eigen::Vector2d>& out) {
  const Eigen::Vector2d s(CGAL::to_double(c.source().x()), CGAL::to_double(c.source().y()));
  out.push_back(s);
  if (c.is_linear()) return;
  const auto& circle = c.supporting_circle();
  const Eigen::Vector2d center(CGAL::to_double(circle.center().x()),
                               CGAL::to_double(circle.center().y()));
  const double radius = std::sqrt(CGAL::to_double(circle.squared_radius()));
  const Eigen::Vector2d t(CGAL::to_double(c.target().x()), CGAL::to_double(c.target().y()));
  const double a0 = std::atan2(s.y() - center.y(), s.x() - center.x());
  double a1 = std::atan2(t.y() - center.y(), t.x() - center.x());
  const bool ccw = c.orientation() == CGAL::COUNTERCLOCKWISE;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (ccw && a1 < a0) a1 += kTwoPi;
  if (!ccw && a1 > a0) a1 -= kTwoPi;
  // Chord sagitta r (1 - cos(d/2)) <= chord_error.
  const double max_step = 2.0 * std::acos(std::max(-1.0, 1.0 - chord_error / radius));
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(a1 - a0) / max_step)));
  for (int i = 1; i < n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    out.emplace_back(center.x() + radius * std::cos(a), center.y() + radius * std::sin(a));
  }
}

std::vector<Eigen::Vector2d> FlattenOffset(const OffsetPolygon& poly, double chord_error) {
  std::vector<Eigen::Vector2d> ring;
  for (auto it = poly.curves_begin(); it != poly.curves_end(); ++it) FlattenCurve(*it, chord_error, ring);
  return ring;
}

}  // namespace

std::vector<Eigen::Vector2d> AvoidSetPolygon(const AvoidSet& avoid, double speed, double lift,
                                             int per_branch) {
  const double r = avoid.min_separation();
  std::vector<Eigen::Vector2d> ring;
  ring.reserve(3 * static_cast<std::size_t>(per_branch) + 2);
  if (lift > 0.0) ring.emplace_back(r, 0.0);  // the vertical side up to the raised branch
  for (const BoundarySample& b : avoid.SampleBoundary(speed, per_branch)) {
    const Eigen::Vector2d p(b.point.x(), b.point.y() + lift);
    // The two branches share the apex: keep one copy (a polygon must be simple).
    if (!ring.empty() && (ring.back() - p).norm() <= 1e-12 * r) continue;
    ring.push_back(p);
  }
  if (lift > 0.0) ring.emplace_back(-r, 0.0);
  // The lower half circle, from (-r, 0) (already in) to (r, 0) (the first vertex).
  for (int i = 1; i < per_branch; ++i) {
    const double phi = std::numbers::pi * (1.0 + static_cast<double>(i) / per_branch);
    ring.emplace_back(r * std::cos(phi), r * std::sin(phi));
  }
  return ring;
}

GuardedSet::GuardedSet(const AvoidSet& avoid, double speed, double reaction_time, double inflation,
                       const GuardedSetOptions& options)
    : speed_(speed), reaction_time_(reaction_time), inflation_(inflation) {
  Require(std::isfinite(speed) && speed >= 0.0, "speed", speed, "finite and >= 0 m/s");
  Require(std::isfinite(reaction_time) && reaction_time >= 0.0, "reaction_time", reaction_time,
          "finite and >= 0 s");
  Require(std::isfinite(inflation) && inflation >= 0.0, "inflation", inflation, "finite and >= 0 m");
  Require(options.points_per_branch >= 8, "points_per_branch", options.points_per_branch, ">= 8");
  Require(options.offset_tolerance > 0.0, "offset_tolerance", options.offset_tolerance, "> 0 m");
  Require(options.arc_chord_error > 0.0, "arc_chord_error", options.arc_chord_error, "> 0 m");

  std::vector<Eigen::Vector2d> ring =
      AvoidSetPolygon(avoid, speed, speed * reaction_time, options.points_per_branch);
  if (inflation == 0.0) {
    polygon_ = FlatPolygon({std::move(ring)});
    return;
  }
  ExactPolygon exact;
  for (const Eigen::Vector2d& p : ring) exact.push_back(Kernel::Point_2(p.x(), p.y()));
  const auto offset = CGAL::approximated_offset_2(exact, Kernel::FT(inflation), options.offset_tolerance);
  std::vector<std::vector<Eigen::Vector2d>> rings;
  rings.push_back(FlattenOffset(offset.outer_boundary(), options.arc_chord_error));
  for (auto h = offset.holes_begin(); h != offset.holes_end(); ++h) {
    rings.push_back(FlattenOffset(*h, options.arc_chord_error));
  }
  polygon_ = FlatPolygon(std::move(rings));
}

Eigen::Vector2d GuardedSet::ToEncounter(const RelativeState& s) {
  const double v2 = s.velocity.squaredNorm();
  if (v2 == 0.0) return s.position;
  // R u = (0, -1) for the unit velocity u: R = [-uy ux; -ux -uy].
  const double inv = 1.0 / std::sqrt(v2);
  const double ux = s.velocity.x() * inv, uy = s.velocity.y() * inv;
  return {-uy * s.position.x() + ux * s.position.y(), -ux * s.position.x() - uy * s.position.y()};
}

bool GuardedSet::Contains(const RelativeState& s) const { return polygon_.Contains(ToEncounter(s)); }

double GuardedSet::VerticalMargin(const Eigen::Vector2d& p) const {
  double lo, hi;
  if (polygon_.VerticalExtent(p.x(), lo, hi)) return -std::min(p.y() - lo, hi - p.y());
  // Beside the set: continue from the vertical extent at the nearer edge.
  const double span = polygon_.x_max() - polygon_.x_min();
  const double edge = p.x() < polygon_.x_min() ? polygon_.x_min() + 1e-9 * span
                                               : polygon_.x_max() - 1e-9 * span;
  const double gap = p.x() < polygon_.x_min() ? polygon_.x_min() - p.x() : p.x() - polygon_.x_max();
  if (!polygon_.VerticalExtent(edge, lo, hi)) return gap;
  const double vertical = p.y() > hi ? p.y() - hi : (p.y() < lo ? lo - p.y() : 0.0);
  return gap + vertical;
}

double GuardedSet::VerticalMargin(const RelativeState& s) const { return VerticalMargin(ToEncounter(s)); }

}  // namespace heliguard::reach
