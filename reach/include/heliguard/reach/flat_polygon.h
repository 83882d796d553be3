// A polygon on doubles with an allocation-free point-membership query.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace heliguard::reach {

/// One or more closed rings of vertices (an outer boundary and possibly holes) on doubles. The
/// membership test is the crossing number of a vertical ray, over the edges of one vertical slab
/// only: the x range is cut into slabs at construction and each slab lists the edges that reach
/// into it, so a query touches a handful of edges whatever the vertex count.
class FlatPolygon {
 public:
  FlatPolygon() = default;
  /// `rings`: each ring's vertices in order (closing edge implied), at least 3 per ring.
  /// Throws std::invalid_argument for a short ring or a non-finite vertex.
  explicit FlatPolygon(std::vector<std::vector<Eigen::Vector2d>> rings, int slabs = 256);

  /// Whether `p` is inside (even-odd rule over all rings). Allocation-free.
  bool Contains(const Eigen::Vector2d& p) const;
  /// Lowest and highest boundary crossing of the vertical line at x (m): for a vertically convex
  /// polygon, the interval of y inside it. False when the line misses the polygon.
  /// Allocation-free.
  bool VerticalExtent(double x, double& lo, double& hi) const;
  double x_min() const { return x_min_; }
  double x_max() const { return x_max_; }
  /// Area by the shoelace formula, outer minus holes (ring orientations taken as given:
  /// counter-clockwise positive).
  double SignedArea() const;
  const std::vector<std::vector<Eigen::Vector2d>>& rings() const { return rings_; }
  std::size_t vertex_count() const;

 private:
  struct Edge {
    double x0, y0, x1, y1;
  };
  std::vector<std::vector<Eigen::Vector2d>> rings_;
  std::vector<Edge> edges_;
  std::vector<int> slab_start_;  // edges of slab s: slab_edges_[slab_start_[s] .. slab_start_[s+1])
  std::vector<int> slab_edges_;
  double x_min_ = 0.0, x_max_ = 0.0, inv_width_ = 0.0;
  int slabs_ = 0;
};

}  // namespace heliguard::reach
