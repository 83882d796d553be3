// Building the guarded set: polygon of K_h, early-reaction lift, disk offset, flattening.
#include <heliguard/reach/guarded_set.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace heliguard::reach {
namespace {

void Require(bool ok, const char* field, double value, const char* range) {
  common::Require(ok, "GuardedSet", field, value, range);
}

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// The convex hull of `points`, counter-clockwise without repeated or collinear vertices
// (Andrew's monotone chain). Rounding in the orientation tests can drop a point that lies
// outside an edge by a few ulps of the coordinates: the offset grows by a slack for it.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (const Eigen::Vector2d& p : points) {  // the lower chain, left to right
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = points.size() - 1; i-- > 0;) {  // the upper chain, right to left
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k > 1 ? k - 1 : k);  // the first point closes the upper chain too
  return hull;
}

// Appends the arc of radius `radius` about `center` from angle a0 counter-clockwise to a1, from
// its start on the arc and circumscribed: vertices at radius / cos(h/2), midway between tangent
// points h apart, so that every edge is tangent to the arc and stands off it by
// radius (1 / cos(h/2) - 1) <= chord_error. The arc's end is the next edge's start.
void AppendArc(const Eigen::Vector2d& center, double radius, double a0, double a1, double chord_error,
               std::vector<Eigen::Vector2d>& out) {
  out.emplace_back(center.x() + radius * std::cos(a0), center.y() + radius * std::sin(a0));
  const double max_step = 2.0 * std::acos(radius / (radius + chord_error));
  const int n = std::max(1, static_cast<int>(std::ceil((a1 - a0) / max_step)));
  const double h = (a1 - a0) / n;
  const double outer = radius / std::cos(0.5 * h);
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (i + 0.5) * h;
    out.emplace_back(center.x() + outer * std::cos(a), center.y() + outer * std::sin(a));
  }
}

// The disk offset of a convex counter-clockwise polygon: each edge moved out by rho along its
// normal, and between two edges the arc of radius rho about their common vertex, flattened by
// AppendArc. The exact offset is convex and bounded by those edges and arcs, so the polygon
// contains it and stands off it by at most chord_error.
std::vector<Eigen::Vector2d> ConvexOffset(const std::vector<Eigen::Vector2d>& hull, double rho,
                                          double chord_error) {
  const std::size_t n = hull.size();
  std::vector<Eigen::Vector2d> ring;
  if (n == 1) {
    AppendArc(hull[0], rho, 0.0, 2.0 * std::numbers::pi, chord_error, ring);
    return ring;
  }
  auto normal_angle = [&](std::size_t i) {  // of the edge from vertex i to i + 1, outward
    const Eigen::Vector2d e = hull[(i + 1) % n] - hull[i];
    return std::atan2(-e.x(), e.y());
  };
  ring.reserve(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a0 = normal_angle((i + n - 1) % n);
    double a1 = normal_angle(i);
    while (a1 < a0) a1 += 2.0 * std::numbers::pi;  // a convex polygon turns left, by less than pi
    AppendArc(hull[i], rho, a0, a1, chord_error, ring);
  }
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
  // The closed form's set is convex, but the rounded tangent intersections can leave vertices a
  // hair reflex; another model's need not be convex at all. Their convex hull contains the
  // ring, so it contains K_h, and its offset is made in closed form.
  std::vector<Eigen::Vector2d> hull = ConvexHull(std::move(ring));
  double size = 0.0;
  for (const Eigen::Vector2d& p : hull) size = std::max(size, p.cwiseAbs().maxCoeff());
  const double hull_slack = 1e-9 * (1.0 + size);
  polygon_ = FlatPolygon({ConvexOffset(hull, inflation + hull_slack, options.arc_chord_error)});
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
