// The Cartesian grid a level-set value function lives on: 2 to 5 axes, any of them periodic.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace heliguard::reach::hj {

inline constexpr int kMaxDimensions = 5;

/// One axis of a grid. A bounded axis has `nodes` nodes from lo to hi inclusive, spacing
/// (hi - lo) / (nodes - 1); a periodic axis identifies hi with lo and has `nodes` nodes from lo,
/// spacing (hi - lo) / nodes (an angle over [0, 2 pi) with 50 nodes: 0, 2 pi / 50, ...).
struct Axis {
  double lo = 0.0;
  double hi = 1.0;
  int nodes = 2;
  bool periodic = false;
};

/// Node (i_0, ..., i_{D-1}) is value number i_0 + n_0 (i_1 + n_1 (i_2 + ...)): axis 0 is the
/// contiguous one, and the solver sweeps the grid in lines along it.
class Grid {
 public:
  Grid() = default;
  /// Throws std::invalid_argument (naming the axis) for fewer than 2 or more than kMaxDimensions
  /// axes, fewer than 4 nodes on an axis, non-finite bounds or hi <= lo.
  explicit Grid(std::vector<Axis> axes);

  int dimensions() const { return static_cast<int>(axes_.size()); }
  const Axis& axis(int d) const { return axes_[static_cast<std::size_t>(d)]; }
  const std::vector<Axis>& axes() const { return axes_; }
  int nodes(int d) const { return axes_[static_cast<std::size_t>(d)].nodes; }
  double spacing(int d) const { return spacing_[static_cast<std::size_t>(d)]; }
  std::size_t stride(int d) const { return stride_[static_cast<std::size_t>(d)]; }
  /// The number of nodes.
  std::size_t size() const { return size_; }
  /// The coordinate of node i on axis d.
  double Coordinate(int d, int i) const { return axes_[static_cast<std::size_t>(d)].lo + i * spacing(d); }
  /// The coordinates of the node with flat index `index` (dimensions() of them).
  void Node(std::size_t index, double* x) const;

  bool operator==(const Grid& other) const;

 private:
  std::vector<Axis> axes_;
  std::array<double, kMaxDimensions> spacing_{};
  std::array<std::size_t, kMaxDimensions> stride_{};
  std::size_t size_ = 0;
};

}  // namespace heliguard::reach::hj
