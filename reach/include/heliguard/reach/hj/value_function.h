// A computed value function: its grid, its values, what produced it; interpolation, files.
#pragma once

#include <heliguard/reach/hj/grid.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace heliguard::reach::hj {

/// A value-function file that cannot be read: missing, malformed, truncated or edited.
class ValueFunctionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Values on a grid at one horizon, with the words that say what they are. Immutable; the
/// queries allocate nothing and are safe from any number of threads.
class ValueFunction {
 public:
  /// Throws std::invalid_argument for a size that is not the grid's, a non-finite value or
  /// horizon, or a description or scheme holding a line break.
  ValueFunction(Grid grid, std::vector<double> values, double horizon, std::string description,
                std::string scheme);

  const Grid& grid() const { return grid_; }
  const std::vector<double>& values() const { return values_; }
  double horizon() const { return horizon_; }              ///< the time the values are at
  const std::string& description() const { return description_; }  ///< the problem, one line
  const std::string& scheme() const { return scheme_; }    ///< hj::Describe of the solver's options

  /// Whether x lies in the grid's box (periodic axes always do).
  bool Covers(const double* x) const;
  /// The multilinear interpolation of the values at x (periodic axes wrapped); NaN outside the
  /// grid's box.
  double ValueAt(const double* x) const;
  /// The value at x, and in `gradient` (dimensions() entries) the multilinear interpolation of
  /// the nodes' central differences (one-sided at bounded edges): continuous across cells, unlike
  /// the interpolant's own derivative. NaN (value and gradient) outside the grid's box.
  double GradientAt(const double* x, double* gradient) const;

  /// Writes a text header (format, description, horizon, scheme, axes, node count, FNV-1a 64 of
  /// the data) and the values as little-endian float64, to a temporary file renamed into place.
  /// Throws std::runtime_error if the file cannot be written.
  void Save(const std::filesystem::path& path) const;
  /// Reads what Save wrote. Throws ValueFunctionError naming the file and what is wrong.
  static ValueFunction Load(const std::filesystem::path& path);

 private:
  // The central difference along axis d at the node with flat index i and index j on that axis.
  double CentralDifference(int d, std::size_t i, int j) const;

  Grid grid_;
  std::vector<double> values_;
  double horizon_ = 0.0;
  std::string description_, scheme_;
};

}  // namespace heliguard::reach::hj
