// What a user supplies to the level-set solver: the Hamiltonian and bounds on its partials.
#pragma once

#include <heliguard/reach/hj/grid.h>

#include <array>

namespace heliguard::reach::hj {

/// A run of grid nodes along axis 0, every other coordinate fixed: the unit the solver hands a
/// Hamiltonian, so an implementation can hoist what depends only on the fixed coordinates
/// (a heading's sine and cosine) out of its loop.
struct Line {
  int count = 0;
  const double* x0 = nullptr;                ///< the axis-0 coordinate of each node
  std::array<double, kMaxDimensions> x{};    ///< coordinates on axes 1.. (x[0] is unused)
  std::array<const double*, kMaxDimensions> p{};  ///< the costate of each node, one array per axis
};

/// H in the level-set equation phi_t + H(x, grad phi) = 0, integrated forward in t (for a
/// reachability problem, t is the time horizon). For a backward reachable tube of an avoid game
/// with dynamics f(x, u, d), control u keeping the state out of the target and disturbance d
/// driving it in, H(x, p) = -max_u min_d p . f(x, u, d).
///
/// The numerical Hamiltonian is Lax-Friedrichs: it needs alpha_i >= |dH/dp_i| over the costates
/// the scheme sees. Bounds that are too small make the scheme unstable; bounds that are too large
/// only add dissipation and shrink the time step. Implementations are immutable and may be called
/// from several threads at once; none of the calls may allocate.
class Hamiltonian {
 public:
  virtual ~Hamiltonian() = default;

  /// The state's dimension; the solver requires the grid's to match.
  virtual int dimensions() const = 0;
  /// Throws std::invalid_argument, naming the axis, if the grid does not suit this Hamiltonian
  /// (an axis that must be periodic, or must keep away from a singularity). The solver calls it
  /// once, at construction. The default accepts every grid.
  virtual void CheckGrid(const Grid& grid) const;
  /// H(x, p).
  virtual double Value(const double* x, const double* p) const = 0;
  /// alpha[i] >= |dH/dp_i (x, p)| for every p in the box [p_lo, p_hi].
  virtual void PartialBounds(const double* x, const double* p_lo, const double* p_hi, double* alpha) const = 0;

  /// Whether PartialBounds reads its costate box. False lets the solver skip building the boxes:
  /// the costates' range over the grid for global dissipation, each node's for local (the bounds
  /// are then called with unspecified boxes).
  virtual bool BoundsDependOnCostate() const { return true; }

  /// h[k] = H at node k of the line, with costate (line.p[0][k], ...). The default calls Value
  /// node by node; override it to hoist work out of the loop.
  virtual void ValueLine(const Line& line, double* h) const;
  /// alpha[i][k] >= |dH/dp_i| at node k of the line over the box [p_lo[i][k], p_hi[i][k]]. The
  /// default calls PartialBounds node by node.
  virtual void PartialBoundsLine(const Line& line, const std::array<const double*, kMaxDimensions>& p_lo,
                                 const std::array<const double*, kMaxDimensions>& p_hi,
                                 const std::array<double*, kMaxDimensions>& alpha) const;
  /// alpha[i] >= |dH/dp_i| over every node of the grid and every p in [p_lo, p_hi] (global
  /// Lax-Friedrichs). The default visits every node with PartialBounds; override it where the
  /// maximum over the grid has a closed form.
  virtual void GlobalPartialBounds(const Grid& grid, const double* p_lo, const double* p_hi, double* alpha) const;
};

}  // namespace heliguard::reach::hj
