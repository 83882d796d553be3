// Marching squares over a plane of a value function, rings checked with CGAL: the one translation
// unit of heliguard that includes it.
#include <heliguard/reach/hj/slice.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace heliguard::reach::hj {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// The plane's samples with one ring of positive padding around them, so every contour closes:
// node (i, j) of the padded lattice is grid node (i - 1, j - 1); the padding sits a hair beyond
// the edge, so a closing crossing lands on the edge itself.
struct Plane {
  int na = 0, nb = 0;  // padded sizes
  std::vector<double> xa, xb, f;
  double at(int i, int j) const { return f[static_cast<std::size_t>(i + na * j)]; }
};

Plane Sample(const ValueFunction& v, int a, int b, const double* fixed) {
  const Grid& g = v.grid();
  Plane p;
  p.na = g.nodes(a) + 2;
  p.nb = g.nodes(b) + 2;
  p.xa.resize(static_cast<std::size_t>(p.na));
  p.xb.resize(static_cast<std::size_t>(p.nb));
  const double pad_a = 1e-9 * g.spacing(a), pad_b = 1e-9 * g.spacing(b);
  for (int i = 0; i < p.na; ++i) {
    p.xa[static_cast<std::size_t>(i)] = i == 0 ? g.axis(a).lo - pad_a
                                        : i == p.na - 1 ? g.axis(a).hi + pad_a
                                                        : g.Coordinate(a, i - 1);
  }
  for (int j = 0; j < p.nb; ++j) {
    p.xb[static_cast<std::size_t>(j)] = j == 0 ? g.axis(b).lo - pad_b
                                        : j == p.nb - 1 ? g.axis(b).hi + pad_b
                                                        : g.Coordinate(b, j - 1);
  }
  double x[kMaxDimensions];
  for (int d = 0; d < g.dimensions(); ++d) x[d] = fixed[d];
  p.f.assign(static_cast<std::size_t>(p.na) * static_cast<std::size_t>(p.nb), 1.0);
  for (int j = 1; j < p.nb - 1; ++j) {
    for (int i = 1; i < p.na - 1; ++i) {
      x[a] = p.xa[static_cast<std::size_t>(i)];
      x[b] = p.xb[static_cast<std::size_t>(j)];
      p.f[static_cast<std::size_t>(i + p.na * j)] = v.ValueAt(x);
    }
  }
  return p;
}

}  // namespace

FlatPolygon ZeroLevelSlice(const ValueFunction& value, int axis_a, int axis_b, const double* fixed) {
  const Grid& g = value.grid();
  const int dims = g.dimensions();
  if (axis_a < 0 || axis_a >= dims || axis_b < 0 || axis_b >= dims || axis_a == axis_b) {
    throw std::invalid_argument("hj::ZeroLevelSlice: axes " + std::to_string(axis_a) + " and " +
                                std::to_string(axis_b) + " are not two different axes of a " +
                                std::to_string(dims) + "-axis grid");
  }
  if (g.axis(axis_a).periodic || g.axis(axis_b).periodic) {
    throw std::invalid_argument("hj::ZeroLevelSlice: the plane's axes must be bounded");
  }
  for (int d = 0; d < dims; ++d) {
    if (d == axis_a || d == axis_b) continue;
    const Axis& ax = g.axis(d);
    if (!std::isfinite(fixed[d]) || (!ax.periodic && (fixed[d] < ax.lo || fixed[d] > ax.hi))) {
      throw std::invalid_argument("hj::ZeroLevelSlice: fixed[" + std::to_string(d) + "] = " +
                                  std::to_string(fixed[d]) + " is outside the grid's axis");
    }
  }
  const Plane p = Sample(value, axis_a, axis_b, fixed);

  // Crossing points on the lattice's edges: edge 2 (i + na j) runs from node (i, j) to (i + 1, j),
  // edge 2 (i + na j) + 1 from (i, j) to (i, j + 1).
  auto edge_id = [&](int i, int j, bool vertical) {
    return 2 * (static_cast<std::size_t>(i) + static_cast<std::size_t>(p.na) * static_cast<std::size_t>(j)) +
           (vertical ? 1 : 0);
  };
  auto crossing = [&](int i0, int j0, int i1, int j1) {
    const double f0 = p.at(i0, j0), f1 = p.at(i1, j1);
    // Kept a millionth of the edge away from its nodes: a node whose value is exactly zero would
    // otherwise put the crossings of its two or four edges on one point, and the ring would touch
    // itself there.
    const double t = std::clamp(f0 / (f0 - f1), 1e-6, 1.0 - 1e-6);
    const double x0 = p.xa[static_cast<std::size_t>(i0)], x1 = p.xa[static_cast<std::size_t>(i1)];
    const double y0 = p.xb[static_cast<std::size_t>(j0)], y1 = p.xb[static_cast<std::size_t>(j1)];
    return Eigen::Vector2d(x0 + t * (x1 - x0), y0 + t * (y1 - y0));
  };

  // Each cell's segments, oriented with the negative region on their left: a segment starts
  // where the counter-clockwise walk round the cell leaves the negative region and ends where it
  // comes back in. next[start edge] = end edge.
  constexpr std::size_t kNone = SIZE_MAX;
  std::vector<std::size_t> next(2 * p.f.size(), kNone);
  std::vector<Eigen::Vector2d> point(2 * p.f.size());
  for (int j = 0; j + 1 < p.nb; ++j) {
    for (int i = 0; i + 1 < p.na; ++i) {
      // Corners counter-clockwise, and the edge leaving each toward the next.
      const int ci[4] = {i, i + 1, i + 1, i}, cj[4] = {j, j, j + 1, j + 1};
      const std::size_t edges[4] = {edge_id(i, j, false), edge_id(i + 1, j, true), edge_id(i, j + 1, false),
                                    edge_id(i, j, true)};
      bool neg[4];
      for (int k = 0; k < 4; ++k) neg[k] = p.at(ci[k], cj[k]) < 0.0;
      int exits[2], entries[2], n_exit = 0, n_entry = 0;
      for (int k = 0; k < 4; ++k) {
        const int k1 = (k + 1) % 4;
        if (neg[k] == neg[k1]) continue;
        point[edges[k]] = crossing(ci[k], cj[k], ci[k1], cj[k1]);
        (neg[k] ? exits[n_exit++] : entries[n_entry++]) = k;
      }
      if (n_exit == 0) continue;
      if (n_exit == 1) {
        next[edges[exits[0]]] = edges[entries[0]];
        continue;
      }
      // A saddle: a negative mean joins the negative corners through the middle (each exit goes
      // to the next entry counter-clockwise), a non-negative one separates them.
      const double mean = 0.25 * (p.at(ci[0], cj[0]) + p.at(ci[1], cj[1]) + p.at(ci[2], cj[2]) + p.at(ci[3], cj[3]));
      for (int e = 0; e < 2; ++e) {
        const int k = exits[e];
        int pick = -1;
        for (int step = 1; step < 4 && pick < 0; ++step) {
          const int candidate = mean < 0.0 ? (k + step) % 4 : (k - step + 4) % 4;
          if (candidate == entries[0] || candidate == entries[1]) pick = candidate;
        }
        next[edges[k]] = edges[pick];
      }
    }
  }

  std::vector<std::vector<Eigen::Vector2d>> rings;
  for (std::size_t start = 0; start < next.size(); ++start) {
    if (next[start] == kNone) continue;
    std::vector<Eigen::Vector2d> ring;
    std::size_t at = start;
    while (next[at] != kNone) {
      ring.push_back(point[at]);
      const std::size_t to = next[at];
      next[at] = kNone;
      at = to;
    }
    if (at != start) throw std::logic_error("hj::ZeroLevelSlice: a contour did not close");
    if (ring.size() < 3) continue;  // a sliver below the lattice's resolution
    CGAL::Polygon_2<Kernel> polygon;
    for (const Eigen::Vector2d& q : ring) polygon.push_back(Kernel::Point_2(q.x(), q.y()));
    if (!polygon.is_simple()) throw std::logic_error("hj::ZeroLevelSlice: a contour crosses itself");
    rings.push_back(std::move(ring));
  }
  if (rings.empty()) return FlatPolygon();
  return FlatPolygon(std::move(rings));
}

}  // namespace heliguard::reach::hj
