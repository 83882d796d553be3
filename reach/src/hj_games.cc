// The games' Hamiltonians: H(x, p) = -max_u min_d p . f(x, u, d), with bounds on |dH/dp|.
#include <heliguard/reach/hj/games.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>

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

}  // namespace heliguard::reach::hj
