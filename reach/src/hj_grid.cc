// The grid's checks and layout, and the Hamiltonian's node-by-node defaults.
#include <heliguard/reach/hj/grid.h>
#include <heliguard/reach/hj/hamiltonian.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace heliguard::reach::hj {

Grid::Grid(std::vector<Axis> axes) : axes_(std::move(axes)) {
  if (axes_.size() < 2 || axes_.size() > static_cast<std::size_t>(kMaxDimensions)) {
    throw std::invalid_argument("hj::Grid: " + std::to_string(axes_.size()) + " axes; must be 2 to " +
                                std::to_string(kMaxDimensions));
  }
  size_ = 1;
  for (std::size_t d = 0; d < axes_.size(); ++d) {
    const Axis& a = axes_[d];
    const std::string who = "hj::Grid.axis[" + std::to_string(d) + "]";
    common::RequireFinite(who, "lo", a.lo, "");
    common::Require(std::isfinite(a.hi) && a.hi > a.lo, who, "hi", a.hi, "finite and > lo");
    common::Require(a.nodes >= 4 && a.nodes <= 1 << 20, who, "nodes", a.nodes, "in [4, 2^20]");
    spacing_[d] = (a.hi - a.lo) / (a.periodic ? a.nodes : a.nodes - 1);
    stride_[d] = size_;
    size_ *= static_cast<std::size_t>(a.nodes);
    if (size_ > (std::size_t{1} << 32)) throw std::invalid_argument("hj::Grid: more than 2^32 nodes");
  }
}

void Grid::Node(std::size_t index, double* x) const {
  for (int d = 0; d < dimensions(); ++d) {
    const auto n = static_cast<std::size_t>(nodes(d));
    x[d] = Coordinate(d, static_cast<int>(index % n));
    index /= n;
  }
}

bool Grid::operator==(const Grid& other) const {
  if (axes_.size() != other.axes_.size()) return false;
  for (std::size_t d = 0; d < axes_.size(); ++d) {
    const Axis &a = axes_[d], &b = other.axes_[d];
    if (a.lo != b.lo || a.hi != b.hi || a.nodes != b.nodes || a.periodic != b.periodic) return false;
  }
  return true;
}

void Hamiltonian::CheckGrid(const Grid&) const {}

void Hamiltonian::ValueLine(const Line& line, double* h) const {
  const int dims = dimensions();
  double x[kMaxDimensions], p[kMaxDimensions];
  for (int d = 1; d < dims; ++d) x[d] = line.x[static_cast<std::size_t>(d)];
  for (int k = 0; k < line.count; ++k) {
    x[0] = line.x0[k];
    for (int d = 0; d < dims; ++d) p[d] = line.p[static_cast<std::size_t>(d)][k];
    h[k] = Value(x, p);
  }
}

void Hamiltonian::PartialBoundsLine(const Line& line, const std::array<const double*, kMaxDimensions>& p_lo,
                                    const std::array<const double*, kMaxDimensions>& p_hi,
                                    const std::array<double*, kMaxDimensions>& alpha) const {
  const int dims = dimensions();
  double x[kMaxDimensions], lo[kMaxDimensions], hi[kMaxDimensions], a[kMaxDimensions];
  for (int d = 1; d < dims; ++d) x[d] = line.x[static_cast<std::size_t>(d)];
  for (int k = 0; k < line.count; ++k) {
    x[0] = line.x0[k];
    for (int d = 0; d < dims; ++d) {
      lo[d] = p_lo[static_cast<std::size_t>(d)][k];
      hi[d] = p_hi[static_cast<std::size_t>(d)][k];
    }
    PartialBounds(x, lo, hi, a);
    for (int d = 0; d < dims; ++d) alpha[static_cast<std::size_t>(d)][k] = a[d];
  }
}

void Hamiltonian::GlobalPartialBounds(const Grid& grid, const double* p_lo, const double* p_hi, double* alpha) const {
  const int dims = dimensions();
  double x[kMaxDimensions], a[kMaxDimensions];
  for (int d = 0; d < dims; ++d) alpha[d] = 0.0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    grid.Node(i, x);
    PartialBounds(x, p_lo, p_hi, a);
    for (int d = 0; d < dims; ++d) alpha[d] = std::max(alpha[d], a[d]);
  }
}

}  // namespace heliguard::reach::hj
