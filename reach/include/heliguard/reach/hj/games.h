// Hamiltonians of the games heliguard solves, and the targets they start from.
#pragma once

#include <heliguard/reach/hj/grid.h>
#include <heliguard/reach/hj/hamiltonian.h>

#include <functional>
#include <vector>

namespace heliguard::reach::hj {

/// l(x) at every node of the grid, in the grid's order.
std::vector<double> Sample(const Grid& grid, const std::function<double(const double* x)>& l);

/// The signed distance to the disk of radius r about the origin of axes 0 and 1 (negative
/// inside): the capture set of a collision-avoidance game.
std::vector<double> DiskTarget(const Grid& grid, double radius);

/// Mitchell's Air3D: two identical planar vehicles at speed v, the evader (turn rate a, control)
/// avoiding the pursuer (turn rate b, disturbance), in the evader's frame: relative position
/// (x, y) and heading psi,
///   dx/dt = -v_a + v_b cos psi + a y,  dy/dt = v_b sin psi - a x,  dpsi/dt = b - a.
/// Axes: x, y, psi (rad). The defaults are the benchmark's.
struct Air3dParams {
  double evader_speed = 5.0;   ///< v_a
  double pursuer_speed = 5.0;  ///< v_b
  double evader_turn = 1.0;    ///< |a| <= this, rad/s
  double pursuer_turn = 1.0;   ///< |b| <= this, rad/s
};

class Air3d final : public Hamiltonian {
 public:
  using Params = Air3dParams;
  explicit Air3d(Params params = {});

  const Params& params() const { return params_; }
  int dimensions() const override { return 3; }
  double Value(const double* x, const double* p) const override;
  void PartialBounds(const double* x, const double* p_lo, const double* p_hi, double* alpha) const override;
  bool BoundsDependOnCostate() const override { return false; }
  void ValueLine(const Line& line, double* h) const override;
  void GlobalPartialBounds(const Grid& grid, const double* p_lo, const double* p_hi, double* alpha) const override;

  /// The players' optimal turn rates for costate p at x (the gradient of the value): the evader
  /// maximizes p . f, the pursuer minimizes it.
  double EvaderTurn(const double* x, const double* p) const;
  double PursuerTurn(const double* p) const;
  /// f(x, a, b).
  void Dynamics(const double* x, double a, double b, double* dx) const;

 private:
  Params params_;
};

/// The paper's avoidance problem as a game: the quadrotor a planar double integrator with
/// |u| <= a_max, the helicopter straight and level at constant speed. Nondimensional: lengths in
/// r_min, times in sqrt(r_min / a_max), speeds in sqrt(a_max r_min), so |u| <= 1 and capture is
/// the unit disk, and one grid serves every (a_max, v, r_min). The problem is invariant under
/// rotations of relative position and velocity together, so the state is reduced to three
/// axes in the encounter frame (relative velocity along -y, as eq. 7 draws it):
///   xi, eta: the relative position (ownship minus intruder), s = |relative velocity| > 0.
/// With u = (u_x, u_y) in that frame, which turns at u_x / s as the relative velocity does,
///   dxi/dt = u_x eta / s,  deta/dt = -s - u_x xi / s,  ds/dt = -u_y,
/// and H(x, p) = p_eta s - sqrt(A^2 + p_s^2), A = (p_xi eta - p_eta xi) / s: the ownship
/// maximizes p . f over the unit disk. The slice of the tube at s = v / sqrt(a_max r_min) is
/// K_h at relative speed v, scaled by 1 / r_min. The grid's s axis must be bounded and keep
/// away from 0, where the frame's turn rate is singular.
class EncounterDoubleIntegrator final : public Hamiltonian {
 public:
  int dimensions() const override { return 3; }
  void CheckGrid(const Grid& grid) const override;
  double Value(const double* x, const double* p) const override;
  void PartialBounds(const double* x, const double* p_lo, const double* p_hi, double* alpha) const override;
  bool BoundsDependOnCostate() const override { return false; }
  void ValueLine(const Line& line, double* h) const override;
  void PartialBoundsLine(const Line& line, const std::array<const double*, kMaxDimensions>& p_lo,
                         const std::array<const double*, kMaxDimensions>& p_hi,
                         const std::array<double*, kMaxDimensions>& alpha) const override;
  void GlobalPartialBounds(const Grid& grid, const double* p_lo, const double* p_hi, double* alpha) const override;
};

/// How the intruder may maneuver, nondimensional like the state (speeds in sqrt(a_max r_min),
/// turn rates in sqrt(a_max / r_min)).
struct IntruderManeuvers {
  double speed = 4.0;         ///< its nominal speed V along its own x axis, > 0
  double speed_spread = 0.0;  ///< its speed may be anywhere in [V - spread, V + spread], >= 0, < V
  double turn_rate = 0.0;     ///< |omega| <= this, >= 0
};

/// The quadrotor (a planar double integrator, |u| <= 1) avoiding an intruder that turns and
/// changes speed as a disturbance, in the intruder's own frame (x along its velocity, rotating
/// with it). Axes: the relative position r = (r_x, r_y) (ownship minus intruder) and the
/// quadrotor's own velocity q = (q_x, q_y), both in that frame:
///   dr/dt = q - V e_x - omega J r,  dq/dt = u - omega J q,  J (a, b) = (-b, a),
/// |u| <= 1, V in [V - spread, V + spread], |omega| <= turn_rate. The ownship keeps out of the
/// unit disk, the intruder drives it in:
///   H(x, p) = -(p_r . q - V p_rx - spread |p_rx| + |p_q| - turn_rate |p_r . J r + p_q . J q|).
/// Bounded speed changes are covered by the spread (any speed in the interval, at any time); a
/// speed change of the intruder's over the horizon T at up to a_h is covered by spread = a_h T.
class ManeuveringIntruder final : public Hamiltonian {
 public:
  /// Throws std::invalid_argument for a maneuver bound out of range.
  explicit ManeuveringIntruder(IntruderManeuvers maneuvers);
  const IntruderManeuvers& maneuvers() const { return m_; }
  int dimensions() const override { return 4; }
  double Value(const double* x, const double* p) const override;
  void PartialBounds(const double* x, const double* p_lo, const double* p_hi, double* alpha) const override;
  bool BoundsDependOnCostate() const override { return false; }
  void ValueLine(const Line& line, double* h) const override;
  void PartialBoundsLine(const Line& line, const std::array<const double*, kMaxDimensions>& p_lo,
                         const std::array<const double*, kMaxDimensions>& p_hi,
                         const std::array<double*, kMaxDimensions>& alpha) const override;
  void GlobalPartialBounds(const Grid& grid, const double* p_lo, const double* p_hi, double* alpha) const override;

 private:
  IntruderManeuvers m_;
};

}  // namespace heliguard::reach::hj
