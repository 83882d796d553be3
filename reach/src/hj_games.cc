// The games' Hamiltonians: H(x, p) = -max_u min_d p . f(x, u, d), with bounds on |dH/dp|.
#include <heliguard/reach/hj/games.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace heliguard::reach::hj {

std::vector<double> Sample(const Grid& grid, const std::function<double(const double* x)>& l) {
  std::vector<double> values(grid.size());
  double x[kMaxDimensions];
  for (std::size_t i = 0; i < grid.size(); ++i) {
    grid.Node(i, x);
    values[i] = l(x);
  }
  return values;
}

std::vector<double> DiskTarget(const Grid& grid, double radius) {
  common::RequirePositive("hj::DiskTarget", "radius", radius, "");
  return Sample(grid, [radius](const double* x) { return std::hypot(x[0], x[1]) - radius; });
}

Air3d::Air3d(Params params) : params_(params) {
  common::RequirePositive("hj::Air3d", "evader_speed", params.evader_speed, "");
  common::RequirePositive("hj::Air3d", "pursuer_speed", params.pursuer_speed, "");
  common::RequireNonNegative("hj::Air3d", "evader_turn", params.evader_turn, "rad/s");
  common::RequireNonNegative("hj::Air3d", "pursuer_turn", params.pursuer_turn, "rad/s");
}

// p . f = p1 (-v_a + v_b cos psi) + p2 v_b sin psi + a (p1 y - p2 x - p3) + b p3: the evader's
// best a is a_max sign(p1 y - p2 x - p3), the pursuer's best b is -b_max sign(p3).
double Air3d::Value(const double* x, const double* p) const {
  const Params& q = params_;
  const double drift = p[0] * (-q.evader_speed + q.pursuer_speed * std::cos(x[2])) +
                       p[1] * q.pursuer_speed * std::sin(x[2]);
  return -(drift + q.evader_turn * std::abs(p[0] * x[1] - p[1] * x[0] - p[2]) - q.pursuer_turn * std::abs(p[2]));
}

void Air3d::ValueLine(const Line& line, double* h) const {
  const Params& q = params_;
  const double y = line.x[1];
  const double fx = -q.evader_speed + q.pursuer_speed * std::cos(line.x[2]);
  const double fy = q.pursuer_speed * std::sin(line.x[2]);
  const double* p0 = line.p[0];
  const double* p1 = line.p[1];
  const double* p2 = line.p[2];
  for (int k = 0; k < line.count; ++k) {
    const double x = line.x0[k];
    h[k] = -(p0[k] * fx + p1[k] * fy + q.evader_turn * std::abs(p0[k] * y - p1[k] * x - p2[k]) -
             q.pursuer_turn * std::abs(p2[k]));
  }
}

// |dH/dp1| <= |-v_a + v_b cos psi| + a_max |y|, |dH/dp2| <= v_b |sin psi| + a_max |x|,
// |dH/dp3| <= a_max + b_max, whatever p.
void Air3d::PartialBounds(const double* x, const double*, const double*, double* alpha) const {
  const Params& q = params_;
  alpha[0] = std::abs(-q.evader_speed + q.pursuer_speed * std::cos(x[2])) + q.evader_turn * std::abs(x[1]);
  alpha[1] = q.pursuer_speed * std::abs(std::sin(x[2])) + q.evader_turn * std::abs(x[0]);
  alpha[2] = q.evader_turn + q.pursuer_turn;
}

// The bounds above separate into a function of psi plus one of y (or x): their maxima over the
// grid's nodes are the sums of the maxima over each axis's nodes.
void Air3d::GlobalPartialBounds(const Grid& grid, const double*, const double*, double* alpha) const {
  const Params& q = params_;
  double cos_term = 0.0, sin_term = 0.0, x_max = 0.0, y_max = 0.0;
  for (int k = 0; k < grid.nodes(2); ++k) {
    const double psi = grid.Coordinate(2, k);
    cos_term = std::max(cos_term, std::abs(-q.evader_speed + q.pursuer_speed * std::cos(psi)));
    sin_term = std::max(sin_term, q.pursuer_speed * std::abs(std::sin(psi)));
  }
  for (int k = 0; k < grid.nodes(0); ++k) x_max = std::max(x_max, std::abs(grid.Coordinate(0, k)));
  for (int k = 0; k < grid.nodes(1); ++k) y_max = std::max(y_max, std::abs(grid.Coordinate(1, k)));
  alpha[0] = cos_term + q.evader_turn * y_max;
  alpha[1] = sin_term + q.evader_turn * x_max;
  alpha[2] = q.evader_turn + q.pursuer_turn;
}

double Air3d::EvaderTurn(const double* x, const double* p) const {
  const double s = p[0] * x[1] - p[1] * x[0] - p[2];
  return s >= 0.0 ? params_.evader_turn : -params_.evader_turn;
}

double Air3d::PursuerTurn(const double* p) const { return p[2] >= 0.0 ? -params_.pursuer_turn : params_.pursuer_turn; }

void Air3d::Dynamics(const double* x, double a, double b, double* dx) const {
  dx[0] = -params_.evader_speed + params_.pursuer_speed * std::cos(x[2]) + a * x[1];
  dx[1] = params_.pursuer_speed * std::sin(x[2]) - a * x[0];
  dx[2] = b - a;
}

void EncounterDoubleIntegrator::CheckGrid(const Grid& grid) const {
  const Axis& s = grid.axis(2);
  if (s.periodic || !(s.lo > 0.0)) {
    throw std::invalid_argument("hj::EncounterDoubleIntegrator: axis[2] (the relative speed s) must be bounded with "
                                "lo > 0; it is [" + common::FormatNumber(s.lo) + ", " + common::FormatNumber(s.hi) +
                                "]" + (s.periodic ? ", periodic" : ""));
  }
}

double EncounterDoubleIntegrator::Value(const double* x, const double* p) const {
  const double a = (p[0] * x[1] - p[1] * x[0]) / x[2];
  return p[1] * x[2] - std::sqrt(a * a + p[2] * p[2]);
}

void EncounterDoubleIntegrator::ValueLine(const Line& line, double* h) const {
  const double eta = line.x[1], s = line.x[2], inv_s = 1.0 / s;
  const double* p0 = line.p[0];
  const double* p1 = line.p[1];
  const double* p2 = line.p[2];
  for (int k = 0; k < line.count; ++k) {
    const double a = (p0[k] * eta - p1[k] * line.x0[k]) * inv_s;
    h[k] = p1[k] * s - std::sqrt(a * a + p2[k] * p2[k]);
  }
}

// |dH/dp_xi| <= |eta| / s, |dH/dp_eta| <= s + |xi| / s, |dH/dp_s| <= 1, whatever p.
void EncounterDoubleIntegrator::PartialBounds(const double* x, const double*, const double*, double* alpha) const {
  alpha[0] = std::abs(x[1]) / x[2];
  alpha[1] = x[2] + std::abs(x[0]) / x[2];
  alpha[2] = 1.0;
}

void EncounterDoubleIntegrator::PartialBoundsLine(const Line& line, const std::array<const double*, kMaxDimensions>&,
                                                  const std::array<const double*, kMaxDimensions>&,
                                                  const std::array<double*, kMaxDimensions>& alpha) const {
  const double eta = line.x[1], s = line.x[2], inv_s = 1.0 / s;
  for (int k = 0; k < line.count; ++k) {
    alpha[0][k] = std::abs(eta) * inv_s;
    alpha[1][k] = s + std::abs(line.x0[k]) * inv_s;
    alpha[2][k] = 1.0;
  }
}

void EncounterDoubleIntegrator::GlobalPartialBounds(const Grid& grid, const double*, const double*,
                                                    double* alpha) const {
  const double xi = std::max(std::abs(grid.axis(0).lo), std::abs(grid.axis(0).hi));
  const double eta = std::max(std::abs(grid.axis(1).lo), std::abs(grid.axis(1).hi));
  const double s_lo = grid.axis(2).lo, s_hi = grid.axis(2).hi;
  alpha[0] = eta / s_lo;
  alpha[1] = s_hi + xi / s_lo;
  alpha[2] = 1.0;
}

ManeuveringIntruder::ManeuveringIntruder(IntruderManeuvers maneuvers) : m_(maneuvers) {
  const char* who = "hj::IntruderManeuvers";
  common::RequirePositive(who, "speed", m_.speed, "");
  common::Require(std::isfinite(m_.speed_spread) && m_.speed_spread >= 0.0 && m_.speed_spread < m_.speed, who,
                  "speed_spread", m_.speed_spread, "finite, >= 0 and < speed");
  common::RequireNonNegative(who, "turn_rate", m_.turn_rate, "");
}

// Axes: 0 r_x, 1 r_y, 2 q_x, 3 q_y. p_r . J r = p_ry r_x - p_rx r_y, p_q . J q = p_qy q_x - p_qx q_y.
double ManeuveringIntruder::Value(const double* x, const double* p) const {
  const double turn = p[1] * x[0] - p[0] * x[1] + p[3] * x[2] - p[2] * x[3];
  return -(p[0] * (x[2] - m_.speed) + p[1] * x[3] - m_.speed_spread * std::abs(p[0]) + std::hypot(p[2], p[3]) -
           m_.turn_rate * std::abs(turn));
}

void ManeuveringIntruder::ValueLine(const Line& line, double* h) const {
  const double ry = line.x[1], qx = line.x[2], qy = line.x[3];
  const double* p0 = line.p[0];
  const double* p1 = line.p[1];
  const double* p2 = line.p[2];
  const double* p3 = line.p[3];
  for (int k = 0; k < line.count; ++k) {
    const double turn = p1[k] * line.x0[k] - p0[k] * ry + p3[k] * qx - p2[k] * qy;
    h[k] = -(p0[k] * (qx - m_.speed) + p1[k] * qy - m_.speed_spread * std::abs(p0[k]) +
             std::sqrt(p2[k] * p2[k] + p3[k] * p3[k]) - m_.turn_rate * std::abs(turn));
  }
}

// |dH/dp_rx| <= |q_x - V| + spread + w |r_y|, |dH/dp_ry| <= |q_y| + w |r_x|,
// |dH/dp_qx| <= 1 + w |q_y|, |dH/dp_qy| <= 1 + w |q_x|, whatever p.
void ManeuveringIntruder::PartialBounds(const double* x, const double*, const double*, double* alpha) const {
  const double w = m_.turn_rate;
  alpha[0] = std::abs(x[2] - m_.speed) + m_.speed_spread + w * std::abs(x[1]);
  alpha[1] = std::abs(x[3]) + w * std::abs(x[0]);
  alpha[2] = 1.0 + w * std::abs(x[3]);
  alpha[3] = 1.0 + w * std::abs(x[2]);
}

void ManeuveringIntruder::PartialBoundsLine(const Line& line, const std::array<const double*, kMaxDimensions>&,
                                            const std::array<const double*, kMaxDimensions>&,
                                            const std::array<double*, kMaxDimensions>& alpha) const {
  const double w = m_.turn_rate, ry = line.x[1], qx = line.x[2], qy = line.x[3];
  const double a0 = std::abs(qx - m_.speed) + m_.speed_spread + w * std::abs(ry);
  const double a2 = 1.0 + w * std::abs(qy), a3 = 1.0 + w * std::abs(qx);
  for (int k = 0; k < line.count; ++k) {
    alpha[0][k] = a0;
    alpha[1][k] = std::abs(qy) + w * std::abs(line.x0[k]);
    alpha[2][k] = a2;
    alpha[3][k] = a3;
  }
}

void ManeuveringIntruder::GlobalPartialBounds(const Grid& grid, const double*, const double*, double* alpha) const {
  auto extreme = [&](int d) { return std::max(std::abs(grid.axis(d).lo), std::abs(grid.axis(d).hi)); };
  const double w = m_.turn_rate;
  const double qx_far = std::max(std::abs(grid.axis(2).lo - m_.speed), std::abs(grid.axis(2).hi - m_.speed));
  alpha[0] = qx_far + m_.speed_spread + w * extreme(1);
  alpha[1] = extreme(3) + w * extreme(0);
  alpha[2] = 1.0 + w * extreme(3);
  alpha[3] = 1.0 + w * extreme(2);
}

}  // namespace heliguard::reach::hj
