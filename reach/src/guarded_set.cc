// Building the guarded set: polygon of K_h, early-reaction lift, CGAL disk offset, flattening.
// With hj_slice.cc, one of the two translation units of heliguard that include CGAL.
#include <heliguard/reach/guarded_set.h>

#include <heliguard/common/validate.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Gps_circle_segment_traits_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/approximated_offset_2.h>
#include <CGAL/convex_hull_2.h>

#include <cmath>
#include <iterator>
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
  common::Require(ok, "GuardedSet", field, value, range);
}

// Appends the curve's points from its source towards (not including) its target, never inside
// the region the curve bounds (on its left: CGAL orients outer boundaries counter-clockwise and
// holes clockwise). A counter-clockwise arc bulges out of the region, so a chord would cut into
// it: it becomes the circumscribed polyline instead (vertices at radius R / cos(h/2), midway
// between tangent points h apart, each edge tangent to the arc). A clockwise arc bulges into
// the region, so its chords already lie outside it.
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
  if (ccw) {
    // Circumscribed: the vertices stand R (1 / cos(h/2) - 1) <= chord_error off the arc.
    const double max_step = 2.0 * std::acos(radius / (radius + chord_error));
    const int n = std::max(1, static_cast<int>(std::ceil((a1 - a0) / max_step)));
    const double h = (a1 - a0) / n;
    const double outer = radius / std::cos(0.5 * h);
    for (int i = 0; i < n; ++i) {
      const double a = a0 + (i + 0.5) * h;
      out.emplace_back(center.x() + outer * std::cos(a), center.y() + outer * std::sin(a));
    }
    return;
  }
  // Inscribed: the chord sagitta R (1 - cos(h/2)) <= chord_error.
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
  ring.reserve(4 * static_cast<std::size_t>(per_branch) + 2);
  if (lift > 0.0) ring.emplace_back(r, 0.0);  // the vertical side up to the raised branch
  // Each branch is convex with outward normal (cos th, sin th) at the point of heading th, so
  // the tangent lines at the samples enclose it: between two samples of one branch the polygon
  // turns at the intersection of their tangents instead of cutting the chord. A sample between
  // two such turns lies on the edge joining them and is left out (a vertex with no turn would
  // only slow CGAL's exact predicates down); the branches' ends, (+-r, lift) and the apex, stay.
  const std::vector<BoundarySample> samples = avoid.SampleBoundary(speed, per_branch);
  const auto branch = static_cast<std::size_t>(per_branch);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const BoundarySample& b = samples[i];
    const Eigen::Vector2d p(b.point.x(), b.point.y() + lift);
    const bool end = i % branch == 0 || i % branch == branch - 1;
    // The two branches share the apex: keep one copy (a polygon must be simple).
    if (end && (ring.empty() || (ring.back() - p).norm() > 1e-12 * r)) ring.push_back(p);
    const bool same_branch = i + 1 < samples.size() && (i + 1) % branch != 0;
    if (!same_branch) continue;
    const BoundarySample& c = samples[i + 1];
    const Eigen::Vector2d q(c.point.x(), c.point.y() + lift);
    const Eigen::Vector2d n0(std::cos(b.theta), std::sin(b.theta)), n1(std::cos(c.theta), std::sin(c.theta));
    const double det = n0.x() * n1.y() - n0.y() * n1.x();  // sin of the turn between the normals
    if (!(std::abs(det) > 1e-12)) continue;                // coincident samples (v = 0)
    const double c0 = n0.dot(p), c1 = n1.dot(q);
    const Eigen::Vector2d corner((c0 * n1.y() - c1 * n0.y()) / det, (n0.x() * c1 - n1.x() * c0) / det);
    ring.push_back(corner);
  }
  if (lift > 0.0) ring.emplace_back(-r, 0.0);
  // The lower half circle from (-r, 0) (already in) to (r, 0) (the first vertex), circumscribed
  // as well: vertices at radius r / cos(h/2) midway between tangent points h = pi / per_branch apart.
  const double h = std::numbers::pi / per_branch;
  const double outer = r / std::cos(0.5 * h);
  for (int i = 0; i < per_branch; ++i) {
    const double phi = std::numbers::pi + (i + 0.5) * h;
    ring.emplace_back(outer * std::cos(phi), outer * std::sin(phi));
  }
  return ring;
}

std::vector<Eigen::Vector2d> AvoidSet::CircumscribedBoundary(double v, double lift, int resolution) const {
  return AvoidSetPolygon(*this, v, lift, resolution);
}

GuardedSet::GuardedSet(const AvoidSetModel& avoid, double speed, double reaction_time, double inflation,
                       const GuardedSetOptions& options)
    : speed_(speed), reaction_time_(reaction_time), inflation_(inflation) {
  Require(std::isfinite(speed) && speed >= 0.0, "speed", speed, "finite and >= 0 m/s");
  Require(std::isfinite(reaction_time) && reaction_time >= 0.0, "reaction_time", reaction_time,
          "finite and >= 0 s");
  Require(std::isfinite(inflation) && inflation >= 0.0, "inflation", inflation, "finite and >= 0 m");
  Require(options.points_per_branch >= 8, "points_per_branch", options.points_per_branch, ">= 8");
  Require(options.offset_tolerance > 0.0, "offset_tolerance", options.offset_tolerance, "> 0 m");
  Require(options.arc_chord_error > 0.0, "arc_chord_error", options.arc_chord_error, "> 0 m");

  if (options.widen_separation) {
    widened_ = avoid.Widened(inflation);
    if (!widened_) {
      throw std::invalid_argument("GuardedSet: widen_separation with an avoid-set model that cannot widen");
    }
    polygon_ = FlatPolygon({widened_->CircumscribedBoundary(speed, speed * reaction_time, options.points_per_branch)});
    return;
  }
  std::vector<Eigen::Vector2d> ring =
      avoid.CircumscribedBoundary(speed, speed * reaction_time, options.points_per_branch);
  if (inflation == 0.0) {
    polygon_ = FlatPolygon({std::move(ring)});
    return;
  }
  // The set is convex, but the rounded tangent intersections can leave vertices a hair reflex,
  // and CGAL offsets a non-convex polygon by decomposing it (some 15 times slower). Their convex
  // hull (exact predicates) still contains the ring, so it still contains K_h.
  std::vector<Kernel::Point_2> points, hull;
  points.reserve(ring.size());
  for (const Eigen::Vector2d& p : ring) points.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull));
  const ExactPolygon exact(hull.begin(), hull.end());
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
