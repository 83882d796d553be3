// Direct transcription of the avoidance problems for Ipopt, with exact sparse derivatives.
// This is the only translation unit of heliguard that includes Ipopt.
#include <heliguard/reach/ipopt_validation.h>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace heliguard::reach {
namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double kInf = 2e19;  // beyond Ipopt's default nlp_{lower,upper}_bound_inf (1e19)

// Node k holds [px, py, vx, vy, ux, uy] at 6k; the slack of check 3 comes after the nodes.
constexpr int kPx = 0, kPy = 1, kVx = 2, kVy = 3, kUx = 4, kUy = 5, kPerNode = 6;

enum class Goal { kTerminalClearance, kMinimalStart, kBestMinimumDistance };

// One transcribed problem, in scaled units (length r, time sqrt(r / a)): r = a = 1.
struct Problem {
  Goal goal = Goal::kTerminalClearance;
  int intervals = 0;
  double step = 0.0;
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero();
  Eigen::Vector2d v0 = Eigen::Vector2d::Zero();
  std::vector<double> guess;
};

class TranscriptionNlp final : public Ipopt::TNLP {
 public:
  explicit TranscriptionNlp(Problem p) : p_(std::move(p)) {
    n_ = kPerNode * (p_.intervals + 1) + (has_slack() ? 1 : 0);
    int row = 0;
    dyn_row_ = row, row += 4 * p_.intervals;
    ctl_row_ = row, row += p_.intervals + 1;
    if (has_path()) {
      node_row_ = row, row += p_.intervals + 1;
      mid_row_ = row, row += p_.intervals;
      open_row_ = row, row += 1;
    }
    m_ = row;
    // Sparsity, by a dry run of the same code that fills the values.
    Jacobian(p_.guess.data(), [this](int i, int j, double) {
      jac_rows_.push_back(i);
      jac_cols_.push_back(j);
    });
    std::vector<double> ones(static_cast<std::size_t>(m_), 1.0);
    std::map<std::pair<int, int>, int> slot;
    Hessian(p_.guess.data(), 1.0, ones.data(), [&](int i, int j, double) {
      const auto key = i >= j ? std::make_pair(i, j) : std::make_pair(j, i);
      auto [it, fresh] = slot.emplace(key, static_cast<int>(hess_rows_.size()));
      if (fresh) {
        hess_rows_.push_back(key.first);
        hess_cols_.push_back(key.second);
      }
      hess_slot_.push_back(it->second);
    });
  }

  bool has_slack() const { return p_.goal == Goal::kBestMinimumDistance; }
  bool has_path() const { return p_.goal != Goal::kTerminalClearance; }
  int var(int node, int field) const { return kPerNode * node + field; }
  int slack() const { return kPerNode * (p_.intervals + 1); }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = m_;
    nnz_jac = static_cast<Index>(jac_rows_.size());
    nnz_h = static_cast<Index>(hess_rows_.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) xl[i] = -kInf, xu[i] = kInf;
    xl[var(0, kPx)] = xu[var(0, kPx)] = p_.p0.x();
    if (p_.goal == Goal::kMinimalStart) {
      xl[var(0, kPy)] = 0.0;  // the encounter is ahead: the start is not past the intruder
    } else {
      xl[var(0, kPy)] = xu[var(0, kPy)] = p_.p0.y();
    }
    xl[var(0, kVx)] = xu[var(0, kVx)] = p_.v0.x();
    xl[var(0, kVy)] = xu[var(0, kVy)] = p_.v0.y();
    if (has_slack()) xl[slack()] = 0.0;
    for (Index r = 0; r < m; ++r) gl[r] = -kInf, gu[r] = kInf;
    for (int r = dyn_row_; r < ctl_row_; ++r) gl[r] = gu[r] = 0.0;
    for (int r = ctl_row_; r < ctl_row_ + p_.intervals + 1; ++r) gu[r] = 1.0;  // |u|^2 <= a^2
    if (has_path()) {
      // |x|^2 >= r^2, or |x|^2 - s >= 0 with the slack s maximized.
      const double lo = has_slack() ? 0.0 : 1.0;
      for (int r = node_row_; r < open_row_; ++r) gl[r] = lo;
      gl[open_row_] = 0.0;  // x . v >= 0 at the end: the range is opening
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index i = 0; i < n; ++i) x[i] = p_.guess[static_cast<std::size_t>(i)];
    return true;
  }

  bool eval_f(Index, const Number* z, bool, Number& f) override {
    const int N = p_.intervals;
    switch (p_.goal) {
      case Goal::kTerminalClearance:
        f = -(z[var(N, kPx)] * z[var(N, kPx)] + z[var(N, kPy)] * z[var(N, kPy)]);
        break;
      case Goal::kMinimalStart: f = z[var(0, kPy)]; break;
      case Goal::kBestMinimumDistance: f = -z[slack()]; break;
    }
    return true;
  }

  bool eval_grad_f(Index n, const Number* z, bool, Number* g) override {
    for (Index i = 0; i < n; ++i) g[i] = 0.0;
    const int N = p_.intervals;
    switch (p_.goal) {
      case Goal::kTerminalClearance:
        g[var(N, kPx)] = -2.0 * z[var(N, kPx)];
        g[var(N, kPy)] = -2.0 * z[var(N, kPy)];
        break;
      case Goal::kMinimalStart: g[var(0, kPy)] = 1.0; break;
      case Goal::kBestMinimumDistance: g[slack()] = -1.0; break;
    }
    return true;
  }

  bool eval_g(Index, const Number* z, bool, Index, Number* g) override {
    const int N = p_.intervals;
    const double h = p_.step;
    for (int k = 0; k < N; ++k) {
      for (int c = 0; c < 2; ++c) {
        g[dyn_row_ + 4 * k + c] = z[var(k + 1, kPx + c)] - z[var(k, kPx + c)] -
                                  0.5 * h * (z[var(k, kVx + c)] + z[var(k + 1, kVx + c)]);
        g[dyn_row_ + 4 * k + 2 + c] = z[var(k + 1, kVx + c)] - z[var(k, kVx + c)] -
                                      0.5 * h * (z[var(k, kUx + c)] + z[var(k + 1, kUx + c)]);
      }
    }
    for (int k = 0; k <= N; ++k) {
      g[ctl_row_ + k] = z[var(k, kUx)] * z[var(k, kUx)] + z[var(k, kUy)] * z[var(k, kUy)];
    }
    if (has_path()) {
      const double s = has_slack() ? z[slack()] : 0.0;
      for (int k = 0; k <= N; ++k) {
        g[node_row_ + k] = z[var(k, kPx)] * z[var(k, kPx)] + z[var(k, kPy)] * z[var(k, kPy)] - s;
      }
      for (int k = 0; k < N; ++k) {
        const Eigen::Vector2d mid = Midpoint(z, k);
        g[mid_row_ + k] = mid.squaredNorm() - s;
      }
      g[open_row_] = z[var(N, kPx)] * z[var(N, kVx)] + z[var(N, kPy)] * z[var(N, kVy)];
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* z, bool, Index, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      for (Index e = 0; e < nele; ++e) rows[e] = jac_rows_[e], cols[e] = jac_cols_[e];
      return true;
    }
    Index e = 0;
    Jacobian(z, [&](int, int, double v) { values[e++] = v; });
    return true;
  }

  bool eval_h(Index, const Number* z, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index nele, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      for (Index e = 0; e < nele; ++e) rows[e] = hess_rows_[e], cols[e] = hess_cols_[e];
      return true;
    }
    for (Index e = 0; e < nele; ++e) values[e] = 0.0;
    std::size_t emission = 0;
    Hessian(z, obj_factor, lambda, [&](int, int, double v) { values[hess_slot_[emission++]] += v; });
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* z, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution_.assign(z, z + n);
  }

  const std::vector<double>& solution() const { return solution_; }
  const Problem& problem() const { return p_; }

 private:
  // The trapezoidal scheme's midpoint position: x_k + h (3 v_k + v_{k+1}) / 8.
  Eigen::Vector2d Midpoint(const Number* z, int k) const {
    const double h = p_.step;
    return {z[var(k, kPx)] + h * (3.0 * z[var(k, kVx)] + z[var(k + 1, kVx)]) / 8.0,
            z[var(k, kPy)] + h * (3.0 * z[var(k, kVy)] + z[var(k + 1, kVy)]) / 8.0};
  }

  // Emits (row, column, value) of the constraint Jacobian, in a fixed order.
  template <class Emit>
  void Jacobian(const Number* z, Emit&& emit) const {
    const int N = p_.intervals;
    const double h = p_.step;
    for (int k = 0; k < N; ++k) {
      for (int c = 0; c < 2; ++c) {
        const int rp = dyn_row_ + 4 * k + c, rv = dyn_row_ + 4 * k + 2 + c;
        emit(rp, var(k + 1, kPx + c), 1.0);
        emit(rp, var(k, kPx + c), -1.0);
        emit(rp, var(k, kVx + c), -0.5 * h);
        emit(rp, var(k + 1, kVx + c), -0.5 * h);
        emit(rv, var(k + 1, kVx + c), 1.0);
        emit(rv, var(k, kVx + c), -1.0);
        emit(rv, var(k, kUx + c), -0.5 * h);
        emit(rv, var(k + 1, kUx + c), -0.5 * h);
      }
    }
    for (int k = 0; k <= N; ++k) {
      emit(ctl_row_ + k, var(k, kUx), 2.0 * z[var(k, kUx)]);
      emit(ctl_row_ + k, var(k, kUy), 2.0 * z[var(k, kUy)]);
    }
    if (!has_path()) return;
    for (int k = 0; k <= N; ++k) {
      emit(node_row_ + k, var(k, kPx), 2.0 * z[var(k, kPx)]);
      emit(node_row_ + k, var(k, kPy), 2.0 * z[var(k, kPy)]);
      if (has_slack()) emit(node_row_ + k, slack(), -1.0);
    }
    for (int k = 0; k < N; ++k) {
      const Eigen::Vector2d mid = Midpoint(z, k);
      for (int c = 0; c < 2; ++c) {
        emit(mid_row_ + k, var(k, kPx + c), 2.0 * mid[c]);
        emit(mid_row_ + k, var(k, kVx + c), 2.0 * mid[c] * 3.0 * h / 8.0);
        emit(mid_row_ + k, var(k + 1, kVx + c), 2.0 * mid[c] * h / 8.0);
      }
      if (has_slack()) emit(mid_row_ + k, slack(), -1.0);
    }
    for (int c = 0; c < 2; ++c) {
      emit(open_row_, var(N, kPx + c), z[var(N, kVx + c)]);
      emit(open_row_, var(N, kVx + c), z[var(N, kPx + c)]);
    }
  }

  // Emits (i, j, value) contributions to the Hessian of the Lagrangian; duplicates are summed.
  template <class Emit>
  void Hessian(const Number*, double obj_factor, const Number* lambda, Emit&& emit) const {
    const int N = p_.intervals;
    const double h = p_.step;
    if (p_.goal == Goal::kTerminalClearance) {
      emit(var(N, kPx), var(N, kPx), -2.0 * obj_factor);
      emit(var(N, kPy), var(N, kPy), -2.0 * obj_factor);
    }
    for (int k = 0; k <= N; ++k) {
      emit(var(k, kUx), var(k, kUx), 2.0 * lambda[ctl_row_ + k]);
      emit(var(k, kUy), var(k, kUy), 2.0 * lambda[ctl_row_ + k]);
    }
    if (!has_path()) return;
    for (int k = 0; k <= N; ++k) {
      emit(var(k, kPx), var(k, kPx), 2.0 * lambda[node_row_ + k]);
      emit(var(k, kPy), var(k, kPy), 2.0 * lambda[node_row_ + k]);
    }
    // |m|^2 with m = p_k + (3h/8) v_k + (h/8) v_{k+1} per coordinate: 2 lambda c_i c_j.
    const double coef[3] = {1.0, 3.0 * h / 8.0, h / 8.0};
    for (int k = 0; k < N; ++k) {
      const double l = lambda[mid_row_ + k];
      for (int c = 0; c < 2; ++c) {
        const int ids[3] = {var(k, kPx + c), var(k, kVx + c), var(k + 1, kVx + c)};
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j <= i; ++j) emit(ids[i], ids[j], 2.0 * l * coef[i] * coef[j]);
        }
      }
    }
    for (int c = 0; c < 2; ++c) emit(var(N, kVx + c), var(N, kPx + c), lambda[open_row_]);
  }

  Problem p_;
  int n_ = 0, m_ = 0;
  int dyn_row_ = 0, ctl_row_ = 0, node_row_ = 0, mid_row_ = 0, open_row_ = 0;
  std::vector<int> jac_rows_, jac_cols_;
  std::vector<int> hess_rows_, hess_cols_, hess_slot_;
  std::vector<double> solution_;
};

std::string StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    default: return "Ipopt status " + std::to_string(static_cast<int>(s));
  }
}

void RequireFinitePositive(const char* who, const char* field, double v) {
  if (!(std::isfinite(v) && v > 0.0)) {
    std::ostringstream msg;
    msg << who << ": " << field << " = " << v << " is out of range: must be finite and > 0";
    throw std::invalid_argument(msg.str());
  }
}

struct Scale {
  double length, time, speed;  // r, sqrt(r / a), sqrt(a r)
  Scale(double a, double r) : length(r), time(std::sqrt(r / a)), speed(std::sqrt(a * r)) {}
};

// A consistent initial guess: the controls u (scaled) integrated by the same trapezoidal scheme.
std::vector<double> Guess(const Problem& p, const Eigen::Vector2d& u, double slack_guess) {
  const int N = p.intervals;
  std::vector<double> z(static_cast<std::size_t>(kPerNode * (N + 1) + (slack_guess >= 0 ? 1 : 0)));
  Eigen::Vector2d pos = p.p0, vel = p.v0;
  for (int k = 0; k <= N; ++k) {
    if (k > 0) {
      const Eigen::Vector2d v_next = vel + p.step * u;  // u constant: h/2 (u + u)
      pos += 0.5 * p.step * (vel + v_next);
      vel = v_next;
    }
    double* node = z.data() + kPerNode * k;
    node[kPx] = pos.x(), node[kPy] = pos.y(), node[kVx] = vel.x(), node[kVy] = vel.y();
    node[kUx] = u.x(), node[kUy] = u.y();
  }
  if (slack_guess >= 0) z.back() = slack_guess;
  return z;
}

struct Outcome {
  SolveReport report;
  std::vector<double> z;
};

Outcome Solve(Problem problem, const TranscriptionOptions& o) {
  if (o.intervals < 10) {
    throw std::invalid_argument("TranscriptionOptions.intervals = " + std::to_string(o.intervals) +
                                " is out of range: must be >= 10");
  }
  auto* raw = new TranscriptionNlp(std::move(problem));
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = raw;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", o.tolerance);
  app->Options()->SetIntegerValue("max_iter", o.max_iterations);
  app->Options()->SetIntegerValue("print_level", o.print_level);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", o.quasi_newton ? "limited-memory" : "exact");
  // Adaptive barrier updates: about half the iterations of the monotone default on these
  // nonconvex (reverse-convex clearance) problems, same optimum.
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  Outcome out;
  Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (status != Ipopt::Solve_Succeeded) {
    out.report.status = "Initialize: " + StatusName(status);
    return out;
  }
  const auto start = std::chrono::steady_clock::now();
  status = app->OptimizeTNLP(nlp);
  out.report.solve_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.report.status = StatusName(status);
  out.report.success = status == Ipopt::Solve_Succeeded;
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats)) {
    out.report.iterations = stats->IterationCount();
  }
  out.z = raw->solution();
  return out;
}

TranscribedTrajectory Unscale(const std::vector<double>& z, int N, double step, const Scale& s,
                              double a) {
  TranscribedTrajectory t;
  if (z.empty()) return t;
  for (int k = 0; k <= N; ++k) {
    const double* node = z.data() + kPerNode * k;
    t.time.push_back(k * step * s.time);
    t.position.emplace_back(node[kPx] * s.length, node[kPy] * s.length);
    t.control.emplace_back(node[kUx] * a, node[kUy] * a);
  }
  return t;
}

// The checks' common set-up: validated inputs, scaled start, uniform grid over the horizon.
Problem Setup(const char* who, Goal goal, double a_max, double r_min, const Eigen::Vector2d& x0,
              const Eigen::Vector2d& v0, double horizon, const TranscriptionOptions& options) {
  RequireFinitePositive(who, "a_max", a_max);
  RequireFinitePositive(who, "r_min", r_min);
  RequireFinitePositive(who, "horizon", horizon);
  const Scale s(a_max, r_min);
  Problem p;
  p.goal = goal;
  p.intervals = options.intervals;
  p.step = horizon / s.time / options.intervals;
  p.p0 = x0 / s.length;
  p.v0 = v0 / s.speed;
  return p;
}

}  // namespace

TerminalClearanceResult MaximizeTerminalClearance(double a_max, double r_min,
                                                  const Eigen::Vector2d& x0,
                                                  const Eigen::Vector2d& v0, double horizon,
                                                  const TranscriptionOptions& options) {
  Problem p = Setup("MaximizeTerminalClearance", Goal::kTerminalClearance, a_max, r_min, x0, v0, horizon, options);
  const Scale s(a_max, r_min);
  p.guess = Guess(p, Eigen::Vector2d::Zero(), -1.0);
  const Outcome out = Solve(p, options);
  TerminalClearanceResult r;
  r.report = out.report;
  r.trajectory = Unscale(out.z, p.intervals, p.step, s, a_max);
  if (!r.trajectory.position.empty()) {
    r.clearance = r.trajectory.position.back().squaredNorm() - r_min * r_min;
  }
  return r;
}

MinimalDistanceResult MinimalManeuverDistance(double a_max, double r_min, double v, double x0,
                                              double horizon, double y0_guess,
                                              const TranscriptionOptions& options) {
  constexpr const char* kWho = "MinimalManeuverDistance";
  RequireFinitePositive(kWho, "y0_guess", y0_guess);
  if (!(std::isfinite(v) && v >= 0.0) || !(std::abs(x0) < r_min)) {
    std::ostringstream msg;
    msg << kWho << ": v = " << v << " m/s must be finite and >= 0 and |x0| = " << std::abs(x0)
        << " m below r_min = " << r_min << " m";
    throw std::invalid_argument(msg.str());
  }
  Problem p = Setup(kWho, Goal::kMinimalStart, a_max, r_min, {x0, y0_guess}, {0.0, -v}, horizon, options);
  const Scale s(a_max, r_min);
  // Guess: half the acceleration pushing away laterally (right for a head-on start).
  p.guess = Guess(p, Eigen::Vector2d(x0 < 0.0 ? -0.5 : 0.5, 0.0), -1.0);
  const Outcome out = Solve(p, options);
  MinimalDistanceResult r;
  r.report = out.report;
  r.trajectory = Unscale(out.z, p.intervals, p.step, s, a_max);
  if (!r.trajectory.position.empty()) r.y0 = r.trajectory.position.front().y();
  return r;
}

BestMinimumDistanceResult MaximizeMinimumDistance(double a_max, double r_min,
                                                  const Eigen::Vector2d& x0,
                                                  const Eigen::Vector2d& v0, double horizon,
                                                  const TranscriptionOptions& options) {
  Problem p = Setup("MaximizeMinimumDistance", Goal::kBestMinimumDistance, a_max, r_min, x0, v0, horizon, options);
  const Scale s(a_max, r_min);
  p.guess = Guess(p, Eigen::Vector2d(x0.x() < 0.0 ? -0.5 : 0.5, 0.0), 0.0);
  // Start the slack at the guess trajectory's smallest squared range (a feasible value).
  double smallest = INFINITY;
  for (int k = 0; k <= p.intervals; ++k) {
    const double* node = p.guess.data() + kPerNode * k;
    smallest = std::min(smallest, node[kPx] * node[kPx] + node[kPy] * node[kPy]);
  }
  p.guess.back() = 0.5 * smallest;
  const Outcome out = Solve(p, options);
  BestMinimumDistanceResult r;
  r.report = out.report;
  r.trajectory = Unscale(out.z, p.intervals, p.step, s, a_max);
  if (!out.z.empty()) r.min_distance = std::sqrt(std::max(out.z.back(), 0.0)) * s.length;
  return r;
}

}  // namespace heliguard::reach
