// Slab-indexed crossing-number test on double polygons.
#include <heliguard/reach/flat_polygon.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace heliguard::reach {

FlatPolygon::FlatPolygon(std::vector<std::vector<Eigen::Vector2d>> rings, int slabs)
    : rings_(std::move(rings)), slabs_(slabs) {
  if (rings_.empty()) throw std::invalid_argument("FlatPolygon: no ring");
  if (slabs_ < 1) throw std::invalid_argument("FlatPolygon: slabs = " + std::to_string(slabs_) + " must be >= 1");
  x_min_ = INFINITY;
  x_max_ = -INFINITY;
  for (std::size_t r = 0; r < rings_.size(); ++r) {
    const auto& ring = rings_[r];
    if (ring.size() < 3) {
      throw std::invalid_argument("FlatPolygon: ring " + std::to_string(r) + " has " +
                                  std::to_string(ring.size()) + " vertices, at least 3 are needed");
    }
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (!ring[i].allFinite()) {
        throw std::invalid_argument("FlatPolygon: ring " + std::to_string(r) + " vertex " +
                                    std::to_string(i) + " is not finite");
      }
      const Eigen::Vector2d& a = ring[i];
      const Eigen::Vector2d& b = ring[(i + 1) % ring.size()];
      if (a.x() == b.x()) continue;  // vertical edges never cross a vertical ray's side test
      edges_.push_back({a.x(), a.y(), b.x(), b.y()});
      x_min_ = std::min({x_min_, a.x(), b.x()});
      x_max_ = std::max({x_max_, a.x(), b.x()});
    }
  }
  inv_width_ = x_max_ > x_min_ ? slabs_ / (x_max_ - x_min_) : 0.0;
  std::vector<std::vector<int>> lists(static_cast<std::size_t>(slabs_));
  auto slab_of = [&](double x) {
    return std::clamp(static_cast<int>(std::floor((x - x_min_) * inv_width_)), 0, slabs_ - 1);
  };
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const Edge& edge = edges_[e];
    const int lo = slab_of(std::min(edge.x0, edge.x1)), hi = slab_of(std::max(edge.x0, edge.x1));
    for (int s = lo; s <= hi; ++s) lists[static_cast<std::size_t>(s)].push_back(static_cast<int>(e));
  }
  slab_start_.push_back(0);
  for (const auto& list : lists) {
    slab_edges_.insert(slab_edges_.end(), list.begin(), list.end());
    slab_start_.push_back(static_cast<int>(slab_edges_.size()));
  }
}

bool FlatPolygon::Contains(const Eigen::Vector2d& p) const {
  if (!(p.x() >= x_min_ && p.x() < x_max_)) return false;
  const int s = std::min(static_cast<int>((p.x() - x_min_) * inv_width_), slabs_ - 1);
  bool inside = false;
  for (int k = slab_start_[s]; k < slab_start_[s + 1]; ++k) {
    const Edge& e = edges_[static_cast<std::size_t>(slab_edges_[static_cast<std::size_t>(k)])];
    // Half-open in x, so a ray through a vertex counts the two edges there once.
    if ((e.x0 <= p.x()) == (e.x1 <= p.x())) continue;
    const double y = e.y0 + (p.x() - e.x0) * (e.y1 - e.y0) / (e.x1 - e.x0);
    if (y > p.y()) inside = !inside;
  }
  return inside;
}

bool FlatPolygon::VerticalExtent(double x, double& lo, double& hi) const {
  if (!(x >= x_min_ && x < x_max_)) return false;
  const int s = std::min(static_cast<int>((x - x_min_) * inv_width_), slabs_ - 1);
  lo = INFINITY;
  hi = -INFINITY;
  for (int k = slab_start_[s]; k < slab_start_[s + 1]; ++k) {
    const Edge& e = edges_[static_cast<std::size_t>(slab_edges_[static_cast<std::size_t>(k)])];
    if ((e.x0 <= x) == (e.x1 <= x)) continue;
    const double y = e.y0 + (x - e.x0) * (e.y1 - e.y0) / (e.x1 - e.x0);
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  return lo <= hi;
}

double FlatPolygon::SignedArea() const {
  double twice = 0.0;
  for (const auto& ring : rings_) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Eigen::Vector2d& a = ring[i];
      const Eigen::Vector2d& b = ring[(i + 1) % ring.size()];
      twice += a.x() * b.y() - b.x() * a.y();
    }
  }
  return 0.5 * twice;
}

std::size_t FlatPolygon::vertex_count() const {
  std::size_t n = 0;
  for (const auto& ring : rings_) n += ring.size();
  return n;
}

}  // namespace heliguard::reach
