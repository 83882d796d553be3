// A level-set solver for Hamilton-Jacobi-Isaacs equations on Cartesian grids (Osher & Fedkiw,
// "Level Set Methods and Dynamic Implicit Surfaces", chapters 3-5; Mitchell's ToolboxLS manual).
#pragma once

#include <heliguard/reach/hj/grid.h>
#include <heliguard/reach/hj/hamiltonian.h>

#include <memory>
#include <span>
#include <string>

namespace heliguard::reach::hj {

/// Upwind one-sided derivatives: ENO of second order, or WENO of fifth order (Jiang & Peng).
enum class SpatialScheme { kEno2, kWeno5 };
/// Lax-Friedrichs dissipation: alpha bounded over the whole grid (global), or at each node over
/// the costates between its left and right derivatives (local, less dissipative).
enum class Dissipation { kGlobal, kLocal };
/// TVD Runge-Kutta of second (Heun) or third order (Shu & Osher).
enum class TimeScheme { kRk2, kRk3 };

struct SolverOptions {
  SpatialScheme spatial = SpatialScheme::kEno2;
  Dissipation dissipation = Dissipation::kGlobal;
  TimeScheme time = TimeScheme::kRk2;
  /// The step is cfl / sum_i (alpha_i / dx_i), alpha from the step's first stage; in (0, 1].
  double cfl = 0.75;
  /// Worker threads across the grid's lines, >= 1.
  int threads = 1;
  /// Never let a node's value rise: each stage's rate -H_num is clipped at 0, so the tube of an
  /// avoid problem can only grow with the horizon, as the exact one does (Mitchell's
  /// phi_t + max(H, 0) = 0; ToolboxLS's termRestrictUpdate). Without it a long horizon lets the
  /// Lax-Friedrichs dissipation wear a convex corner of the set away step after step, shrinking
  /// the set where it should stand still.
  bool monotone = false;
};

/// "eno2-rk2-global-cfl0.75": the scheme as the value-function files record it.
std::string Describe(const SolverOptions& options);

struct SolveStats {
  int steps = 0;
  double min_step = 0.0;  ///< s (or the time unit of H)
  double max_step = 0.0;
};

/// Integrates phi_t + H(x, grad phi) = 0 on one grid. Non-periodic axes are closed by ghost nodes
/// extrapolated linearly away from the zero level (the slope's magnitude, the edge value's sign),
/// so the grid's edge never creates a zero level of its own. Everything a step needs is
/// allocated here, once; a step allocates nothing. Worker threads (options.threads - 1 of them,
/// the caller's thread is the last) live as long as the solver. Not safe to call from two
/// threads at once.
class LevelSetSolver {
 public:
  /// `hamiltonian` must outlive the solver. Throws std::invalid_argument for a dimension
  /// mismatch or options out of range.
  LevelSetSolver(Grid grid, const Hamiltonian& hamiltonian, SolverOptions options = {});
  ~LevelSetSolver();
  LevelSetSolver(const LevelSetSolver&) = delete;
  LevelSetSolver& operator=(const LevelSetSolver&) = delete;

  const Grid& grid() const;
  const SolverOptions& options() const;

  /// Advances `value` (grid().size() nodes) from time t0 to t1 > t0. With a `target` (same size;
  /// empty for none), value = min(value, target) after every step: the backward reachable tube
  /// of an avoid problem, whose value stays the minimum over the horizon of the target's. Throws
  /// std::invalid_argument for wrong sizes or times, std::runtime_error if the values stop being
  /// finite or a step is too small to advance the time.
  SolveStats Advance(std::span<double> value, std::span<const double> target, double t0, double t1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace heliguard::reach::hj
