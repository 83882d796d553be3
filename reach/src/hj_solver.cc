// The level-set solver: derivatives, Lax-Friedrichs Hamiltonian and TVD Runge-Kutta steps, swept
// line by line along the grid's contiguous axis so each line's work stays in cache.
#include <heliguard/reach/hj/solver.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace heliguard::reach::hj {

std::string Describe(const SolverOptions& options) {
  std::ostringstream out;
  out << (options.spatial == SpatialScheme::kEno2 ? "eno2" : "weno5") << '-'
      << (options.time == TimeScheme::kRk2 ? "rk2" : "rk3") << '-'
      << (options.dissipation == Dissipation::kGlobal ? "global" : "local") << "-cfl" << options.cfl
      << (options.monotone ? "-monotone" : "");
  return out.str();
}

namespace {

// Stencil rows either side of a node: WENO5 reaches three nodes out, ENO2 two.
constexpr int kGhost = 3;
constexpr int kRows = 2 * kGhost + 1;
using Rows = std::array<const double*, kRows>;  // rows[kGhost + m]: the nodes m steps along the axis

// The sweeps are compiled twice, for x86-64-v3 (AVX2) and the baseline, and the loader picks the
// one the processor runs. Contraction into FMA is off for this file (CMakeLists), so both give
// the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define HELIGUARD_HJ_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define HELIGUARD_HJ_CLONES
#endif

// Nodes per block of the update pass; values beyond kHuge in magnitude count as lost.
constexpr std::size_t kBlock = 512;
constexpr double kHuge = 1e300;

// Extends [lo, hi] over values[0, count), four running extremes at a time so the loop vectorizes.
void Extend(const double* values, int count, double& lo, double& hi) {
  double l[4] = {lo, lo, lo, lo}, h[4] = {hi, hi, hi, hi};
  int k = 0;
  for (; k + 4 <= count; k += 4) {
    for (int j = 0; j < 4; ++j) {
      l[j] = std::min(l[j], values[k + j]);
      h[j] = std::max(h[j], values[k + j]);
    }
  }
  for (; k < count; ++k) {
    l[0] = std::min(l[0], values[k]);
    h[0] = std::max(h[0], values[k]);
  }
  lo = std::min(std::min(l[0], l[1]), std::min(l[2], l[3]));
  hi = std::max(std::max(h[0], h[1]), std::max(h[2], h[3]));
}

// ENO's choice between two second differences: the smaller in magnitude, the first on a tie.
[[gnu::always_inline]] inline double MinAbs(double a, double b) { return std::abs(a) <= std::abs(b) ? a : b; }

// Second-order ENO one-sided derivatives (Osher & Fedkiw, section 3.3) of `count` nodes.
HELIGUARD_HJ_CLONES void Eno2(const Rows& s, int count, double inv_dx, double* __restrict left,
                              double* __restrict right) {
  const double* __restrict sm2 = s[kGhost - 2];
  const double* __restrict sm1 = s[kGhost - 1];
  const double* __restrict s0 = s[kGhost];
  const double* __restrict sp1 = s[kGhost + 1];
  const double* __restrict sp2 = s[kGhost + 2];
  for (int k = 0; k < count; ++k) {
    const double d2m = sm2[k] - 2.0 * sm1[k] + s0[k];  // second differences at i-1, i, i+1
    const double d20 = sm1[k] - 2.0 * s0[k] + sp1[k];
    const double d2p = s0[k] - 2.0 * sp1[k] + sp2[k];
    left[k] = (s0[k] - sm1[k] + 0.5 * MinAbs(d2m, d20)) * inv_dx;
    right[k] = (sp1[k] - s0[k] - 0.5 * MinAbs(d20, d2p)) * inv_dx;
  }
}

// Fifth-order WENO of five consecutive first differences, v3 the one next to the node on the
// upwind side (Osher & Fedkiw, section 3.4, with Jiang & Peng's smoothness indicators).
[[gnu::always_inline]] inline double Weno(double v1, double v2, double v3, double v4, double v5) {
  const double p1 = v1 / 3.0 - 7.0 * v2 / 6.0 + 11.0 * v3 / 6.0;
  const double p2 = -v2 / 6.0 + 5.0 * v3 / 6.0 + v4 / 3.0;
  const double p3 = v3 / 3.0 + 5.0 * v4 / 6.0 - v5 / 6.0;
  const double a = v1 - 2.0 * v2 + v3, b = v1 - 4.0 * v2 + 3.0 * v3;
  const double c = v2 - 2.0 * v3 + v4, d = v2 - v4;
  const double e = v3 - 2.0 * v4 + v5, f = 3.0 * v3 - 4.0 * v4 + v5;
  const double s1 = 13.0 / 12.0 * a * a + 0.25 * b * b;
  const double s2 = 13.0 / 12.0 * c * c + 0.25 * d * d;
  const double s3 = 13.0 / 12.0 * e * e + 0.25 * f * f;
  // The weights w_k = c_k / (s_k + eps)^2, over a common denominator: one division, not four.
  // eps has a floor of 1e-40 (undivided differences) so the products cannot underflow where the
  // value is flat; there the weights are the linear ones, as they should be.
  const double eps =
      1e-6 * std::max(std::max(std::max(v1 * v1, v2 * v2), std::max(v3 * v3, v4 * v4)), v5 * v5) + 1e-40;
  const double q1 = (s1 + eps) * (s1 + eps), q2 = (s2 + eps) * (s2 + eps), q3 = (s3 + eps) * (s3 + eps);
  const double w1 = 0.1 * q2 * q3, w2 = 0.6 * q1 * q3, w3 = 0.3 * q1 * q2;
  return (w1 * p1 + w2 * p2 + w3 * p3) / (w1 + w2 + w3);
}

HELIGUARD_HJ_CLONES void Weno5(const Rows& s, int count, double inv_dx, double* __restrict left,
                               double* __restrict right) {
  const double* __restrict s0 = s[0];
  const double* __restrict s1 = s[1];
  const double* __restrict s2 = s[2];
  const double* __restrict s3 = s[3];
  const double* __restrict s4 = s[4];
  const double* __restrict s5 = s[5];
  const double* __restrict s6 = s[6];
  for (int k = 0; k < count; ++k) {
    const double d0 = s1[k] - s0[k];  // d_m = phi_{i+m-2} - phi_{i+m-3}
    const double d1 = s2[k] - s1[k];
    const double d2 = s3[k] - s2[k];
    const double d3 = s4[k] - s3[k];
    const double d4 = s5[k] - s4[k];
    const double d5 = s6[k] - s5[k];
    left[k] = Weno(d0, d1, d2, d3, d4) * inv_dx;
    right[k] = Weno(d5, d4, d3, d2, d1) * inv_dx;
  }
}

// Ghost node e steps beyond an edge whose value is `edge` and whose inner neighbour is `inner`:
// linear extrapolation with the slope's magnitude and the edge value's sign, away from zero.
inline double Ghost(double edge, double inner, int e) {
  return edge + e * std::copysign(std::abs(edge - inner), edge);
}

// A fixed set of worker threads that run one job over `parts` parts, the caller taking part 0.
class Workers {
 public:
  explicit Workers(int threads) : parts_(threads) {
    for (int id = 1; id < threads; ++id) threads_.emplace_back([this, id] { Loop(id); });
  }
  ~Workers() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  int parts() const { return parts_; }

  // Runs job(part) for every part; rethrows the first exception once all parts are done.
  template <class Job>
  void Run(Job& job) {
    job_ = [](void* context, int part) { (*static_cast<Job*>(context))(part); };
    context_ = &job;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = parts_ - 1;
      ++generation_;
    }
    wake_.notify_all();
    RunPart(0);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
    if (error_) {
      std::exception_ptr error = error_;
      error_ = nullptr;
      std::rethrow_exception(error);
    }
  }

 private:
  void RunPart(int part) {
    try {
      job_(context_, part);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
  void Loop(int id) {
    unsigned long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      RunPart(id);
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }

  int parts_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  unsigned long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  void (*job_)(void*, int) = nullptr;
  void* context_ = nullptr;
  std::exception_ptr error_;
};

}  // namespace

struct LevelSetSolver::Impl {
  // One worker's scratch rows (each `n0` long unless noted) and its share of the reductions.
  struct Scratch {
    std::vector<double> padded;  // axis 0's line with kGhost ghost nodes each side
    std::vector<double> ghost;   // up to 2 kGhost ghost rows of another axis
    std::vector<double> left, right, mid, lo, hi, alpha;  // one row per axis
    std::vector<double> h, rates;
    std::array<double, kMaxDimensions> p_min{}, p_max{};
    double rate = 0.0;  // max over its nodes of sum_i alpha_i / dx_i (local dissipation)
    bool finite = true;
  };

  Impl(Grid g, const Hamiltonian& ham, SolverOptions o)
      : grid(std::move(g)), hamiltonian(ham), options(o), workers(o.threads) {}

  Grid grid;
  const Hamiltonian& hamiltonian;
  SolverOptions options;
  Workers workers;
  std::vector<double> x0;                      // axis 0's coordinates
  std::vector<double> stage1, stage2, rhs;     // Runge-Kutta stages, -H_num without global dissipation
  std::array<std::vector<double>, kMaxDimensions> half_jump;  // (right - left) / 2, global dissipation
  std::array<double, kMaxDimensions> global_alpha{};
  std::vector<Scratch> scratch;

  std::size_t lines() const { return grid.size() / static_cast<std::size_t>(grid.nodes(0)); }
  std::size_t FirstLine(int part) const {
    return lines() * static_cast<std::size_t>(part) / static_cast<std::size_t>(workers.parts());
  }

  // The stencil rows of axis d >= 1 around the line at index j on that axis, starting at `base`.
  void RowsAlong(int d, int j, const double* phi, std::size_t base, Scratch& s, Rows& rows) const {
    const int n = grid.nodes(d), n0 = grid.nodes(0);
    const auto stride = static_cast<std::ptrdiff_t>(grid.stride(d));
    const double* line = phi + base;
    int ghosts = 0;
    for (int m = -kGhost; m <= kGhost; ++m) {
      const int at = j + m;
      if (at >= 0 && at < n) {
        rows[static_cast<std::size_t>(kGhost + m)] = line + m * stride;
      } else if (grid.axis(d).periodic) {
        const int wrapped = (at % n + n) % n;
        rows[static_cast<std::size_t>(kGhost + m)] = line + (wrapped - j) * stride;
      } else {
        const bool low = at < 0;
        const double* edge = line + ((low ? 0 : n - 1) - j) * stride;
        const double* inner = edge + (low ? stride : -stride);
        const int e = low ? -at : at - (n - 1);
        double* row = s.ghost.data() + static_cast<std::size_t>(ghosts++) * static_cast<std::size_t>(n0);
        for (int k = 0; k < n0; ++k) row[k] = Ghost(edge[k], inner[k], e);
        rows[static_cast<std::size_t>(kGhost + m)] = row;
      }
    }
  }

  // The stencil rows along axis 0 itself: the line copied between its ghost nodes.
  void RowsAlongLine(const double* line, Scratch& s, Rows& rows) const {
    const int n = grid.nodes(0);
    double* pad = s.padded.data();
    std::copy(line, line + n, pad + kGhost);
    for (int e = 1; e <= kGhost; ++e) {
      if (grid.axis(0).periodic) {
        pad[kGhost - e] = line[(n - e % n) % n];
        pad[kGhost + n - 1 + e] = line[(e - 1) % n];
      } else {
        pad[kGhost - e] = Ghost(line[0], line[1], e);
        pad[kGhost + n - 1 + e] = Ghost(line[n - 1], line[n - 2], e);
      }
    }
    for (int m = 0; m < kRows; ++m) rows[static_cast<std::size_t>(m)] = pad + m;
  }

  // Pass one over lines [first, last): derivatives, H and (local) dissipation into rhs.
  HELIGUARD_HJ_CLONES void EvaluateLines(int part, const double* phi) {
    Scratch& s = scratch[static_cast<std::size_t>(part)];
    const int dims = grid.dimensions(), n0 = grid.nodes(0);
    const auto n0z = static_cast<std::size_t>(n0);
    const bool local = options.dissipation == Dissipation::kLocal;
    const bool costate_bounds = hamiltonian.BoundsDependOnCostate();
    const std::size_t first = FirstLine(part), last = FirstLine(part + 1);
    Line line;
    line.count = n0;
    line.x0 = x0.data();
    std::array<const double*, kMaxDimensions> lo{}, hi{};
    std::array<double*, kMaxDimensions> alpha{};
    std::array<double, kMaxDimensions> inv_dx{};
    for (int d = 0; d < dims; ++d) {
      const auto dz = static_cast<std::size_t>(d);
      line.p[dz] = s.mid.data() + dz * n0z;
      lo[dz] = s.lo.data() + dz * n0z;
      hi[dz] = s.hi.data() + dz * n0z;
      alpha[dz] = s.alpha.data() + dz * n0z;
      inv_dx[dz] = 1.0 / grid.spacing(d);
    }
    std::array<int, kMaxDimensions> j{};
    for (std::size_t l = first; l < last; ++l) {
      std::size_t rest = l;
      for (int d = 1; d < dims; ++d) {
        const auto n = static_cast<std::size_t>(grid.nodes(d));
        j[static_cast<std::size_t>(d)] = static_cast<int>(rest % n);
        rest /= n;
        line.x[static_cast<std::size_t>(d)] = grid.Coordinate(d, j[static_cast<std::size_t>(d)]);
      }
      const std::size_t base = l * n0z;
      for (int d = 0; d < dims; ++d) {
        const auto dz = static_cast<std::size_t>(d);
        Rows rows;
        if (d == 0) {
          RowsAlongLine(phi + base, s, rows);
        } else {
          RowsAlong(d, j[dz], phi, base, s, rows);
        }
        double* left = s.left.data() + dz * n0z;
        double* right = s.right.data() + dz * n0z;
        if (options.spatial == SpatialScheme::kEno2) {
          Eno2(rows, n0, inv_dx[dz], left, right);
        } else {
          Weno5(rows, n0, inv_dx[dz], left, right);
        }
        double* mid = s.mid.data() + dz * n0z;
        for (int k = 0; k < n0; ++k) mid[k] = 0.5 * (left[k] + right[k]);
      }
      hamiltonian.ValueLine(line, s.h.data());
      double* out = rhs.data() + base;
      if (local) {
        for (int d = 0; d < dims && costate_bounds; ++d) {
          const auto dz = static_cast<std::size_t>(d);
          const double* left = s.left.data() + dz * n0z;
          const double* right = s.right.data() + dz * n0z;
          double* l_out = s.lo.data() + dz * n0z;
          double* h_out = s.hi.data() + dz * n0z;
          for (int k = 0; k < n0; ++k) {
            l_out[k] = std::min(left[k], right[k]);
            h_out[k] = std::max(left[k], right[k]);
          }
        }
        hamiltonian.PartialBoundsLine(line, lo, hi, alpha);
        double* rate = s.rates.data();
        for (int k = 0; k < n0; ++k) {
          out[k] = -s.h[static_cast<std::size_t>(k)];
          rate[k] = 0.0;
        }
        for (int d = 0; d < dims; ++d) {
          const auto dz = static_cast<std::size_t>(d);
          const double* __restrict a = alpha[dz];
          const double* __restrict left = s.left.data() + dz * n0z;
          const double* __restrict right = s.right.data() + dz * n0z;
          const double w = inv_dx[dz];
          for (int k = 0; k < n0; ++k) {
            out[k] += a[k] * 0.5 * (right[k] - left[k]);
            rate[k] += a[k] * w;
          }
        }
        double ignored = 0.0;
        Extend(rate, n0, ignored, s.rate);
      } else {
        for (int k = 0; k < n0; ++k) out[k] = -s.h[static_cast<std::size_t>(k)];
        for (int d = 0; d < dims; ++d) {
          const auto dz = static_cast<std::size_t>(d);
          const double* left = s.left.data() + dz * n0z;
          const double* right = s.right.data() + dz * n0z;
          double* jump = half_jump[dz].data() + base;
          for (int k = 0; k < n0; ++k) jump[k] = 0.5 * (right[k] - left[k]);
          if (costate_bounds) {
            Extend(left, n0, s.p_min[dz], s.p_max[dz]);
            Extend(right, n0, s.p_min[dz], s.p_max[dz]);
          }
        }
      }
    }
  }

  // Pass two over the part's nodes: out = c_base base + c_in (in + dt L), then min with target;
  // in blocks, so global dissipation's per-axis sums stay in cache and every loop vectorizes.
  HELIGUARD_HJ_CLONES void Update(int part, const double* in, const double* base, double* out, double c_base,
                                  double c_in, double dt, const double* target) {
    Scratch& s = scratch[static_cast<std::size_t>(part)];
    const auto n0 = static_cast<std::size_t>(grid.nodes(0));
    const std::size_t first = FirstLine(part) * n0, last = FirstLine(part + 1) * n0;
    const int dims = grid.dimensions();
    const bool global = options.dissipation == Dissipation::kGlobal;
    unsigned bad = 0;
    for (std::size_t begin = first; begin < last; begin += kBlock) {
      const std::size_t count = std::min(kBlock, last - begin);
      double* __restrict rate = rhs.data() + begin;
      if (global) {
        for (int d = 0; d < dims; ++d) {
          const double a = global_alpha[static_cast<std::size_t>(d)];
          const double* __restrict jump = half_jump[static_cast<std::size_t>(d)].data() + begin;
          for (std::size_t k = 0; k < count; ++k) rate[k] += a * jump[k];
        }
      }
      if (options.monotone) {
        for (std::size_t k = 0; k < count; ++k) rate[k] = std::min(rate[k], 0.0);
      }
      const double* __restrict from = in + begin;
      const double* back = base + begin;
      double* to = out + begin;
      // `to` may be `back` itself (the last stage writes over the step's start): each node reads
      // its own entries before it writes them. A monotone tube keeps each node at or below the
      // stage's start and the step's; the clamp is exact, where a convex combination of values
      // that did not rise can still round up by an ulp (1/3 and 2/3 are not exact).
      if (c_base == 0.0 && !options.monotone) {
        for (std::size_t k = 0; k < count; ++k) to[k] = from[k] + dt * rate[k];
      } else if (c_base == 0.0) {
        for (std::size_t k = 0; k < count; ++k) to[k] = std::min(from[k] + dt * rate[k], from[k]);
      } else if (!options.monotone) {
        for (std::size_t k = 0; k < count; ++k) to[k] = c_base * back[k] + c_in * (from[k] + dt * rate[k]);
      } else {
        for (std::size_t k = 0; k < count; ++k) {
          const double start = back[k];
          to[k] = std::min(c_base * start + c_in * (from[k] + dt * rate[k]), start);
        }
      }
      if (target != nullptr) {
        const double* __restrict goal = target + begin;
        for (std::size_t k = 0; k < count; ++k) to[k] = std::min(to[k], goal[k]);
      }
      for (std::size_t k = 0; k < count; ++k) bad |= static_cast<unsigned>(!(std::abs(to[k]) <= kHuge));
    }
    s.finite = bad == 0;
  }

  // One stage: L(in) and its combination into out. The first stage of a step sets dt.
  void Stage(const double* in, const double* base, double* out, double c_base, double c_in, bool first_stage,
             double& dt, double max_dt, const double* target) {
    const int dims = grid.dimensions();
    for (Scratch& s : scratch) {
      s.p_min.fill(std::numeric_limits<double>::infinity());
      s.p_max.fill(-std::numeric_limits<double>::infinity());
      s.rate = 0.0;
    }
    auto evaluate = [&](int part) { EvaluateLines(part, in); };
    workers.Run(evaluate);
    double rate = 0.0;
    if (options.dissipation == Dissipation::kGlobal) {
      std::array<double, kMaxDimensions> p_min{}, p_max{};
      p_min.fill(std::numeric_limits<double>::infinity());
      p_max.fill(-std::numeric_limits<double>::infinity());
      for (const Scratch& s : scratch) {
        for (int d = 0; d < dims; ++d) {
          const auto dz = static_cast<std::size_t>(d);
          p_min[dz] = std::min(p_min[dz], s.p_min[dz]);
          p_max[dz] = std::max(p_max[dz], s.p_max[dz]);
        }
      }
      hamiltonian.GlobalPartialBounds(grid, p_min.data(), p_max.data(), global_alpha.data());
      for (int d = 0; d < dims; ++d) rate += global_alpha[static_cast<std::size_t>(d)] / grid.spacing(d);
    } else {
      for (const Scratch& s : scratch) rate = std::max(rate, s.rate);
    }
    if (first_stage) dt = rate > 0.0 ? std::min(max_dt, options.cfl / rate) : max_dt;
    auto update = [&](int part) { Update(part, in, base, out, c_base, c_in, dt, target); };
    workers.Run(update);
    for (const Scratch& s : scratch) {
      if (!s.finite) throw std::runtime_error("hj::LevelSetSolver: the value stopped being finite");
    }
  }
};

LevelSetSolver::LevelSetSolver(Grid grid, const Hamiltonian& hamiltonian, SolverOptions options) {
  const char* who = "hj::SolverOptions";
  common::Require(std::isfinite(options.cfl) && options.cfl > 0.0 && options.cfl <= 1.0, who, "cfl", options.cfl,
                  "in (0, 1]");
  common::Require(options.threads >= 1 && options.threads <= 256, who, "threads", options.threads, "in [1, 256]");
  if (grid.dimensions() < 2) throw std::invalid_argument("hj::LevelSetSolver: the grid has no axes");
  if (hamiltonian.dimensions() != grid.dimensions()) {
    throw std::invalid_argument("hj::LevelSetSolver: the Hamiltonian has " + std::to_string(hamiltonian.dimensions()) +
                                " dimensions, the grid " + std::to_string(grid.dimensions()));
  }
  hamiltonian.CheckGrid(grid);
  impl_ = std::make_unique<Impl>(std::move(grid), hamiltonian, options);
  Impl& m = *impl_;
  const auto size = m.grid.size();
  const auto n0 = static_cast<std::size_t>(m.grid.nodes(0));
  const auto dims = static_cast<std::size_t>(m.grid.dimensions());
  m.x0.resize(n0);
  for (std::size_t k = 0; k < n0; ++k) m.x0[k] = m.grid.Coordinate(0, static_cast<int>(k));
  m.stage1.resize(size);
  if (options.time == TimeScheme::kRk3) m.stage2.resize(size);
  m.rhs.resize(size);
  if (options.dissipation == Dissipation::kGlobal) {
    for (std::size_t d = 0; d < dims; ++d) m.half_jump[d].resize(size);
  }
  m.scratch.resize(static_cast<std::size_t>(m.workers.parts()));
  for (Impl::Scratch& s : m.scratch) {
    s.padded.resize(n0 + 2 * kGhost);
    s.ghost.resize(2 * kGhost * n0);
    for (std::vector<double>* row : {&s.left, &s.right, &s.mid, &s.lo, &s.hi, &s.alpha}) row->resize(dims * n0);
    s.h.resize(n0);
    s.rates.resize(n0);
  }
}

LevelSetSolver::~LevelSetSolver() = default;

const Grid& LevelSetSolver::grid() const { return impl_->grid; }
const SolverOptions& LevelSetSolver::options() const { return impl_->options; }

SolveStats LevelSetSolver::Advance(std::span<double> value, std::span<const double> target, double t0, double t1) {
  Impl& m = *impl_;
  if (value.size() != m.grid.size()) {
    throw std::invalid_argument("hj::LevelSetSolver::Advance: value has " + std::to_string(value.size()) +
                                " nodes, the grid " + std::to_string(m.grid.size()));
  }
  if (!target.empty() && target.size() != m.grid.size()) {
    throw std::invalid_argument("hj::LevelSetSolver::Advance: target has " + std::to_string(target.size()) +
                                " nodes, the grid " + std::to_string(m.grid.size()));
  }
  common::RequireFinite("hj::LevelSetSolver::Advance", "t0", t0, "");
  common::Require(std::isfinite(t1) && t1 > t0, "hj::LevelSetSolver::Advance", "t1", t1, "finite and > t0");
  for (double v : value) {
    if (!std::isfinite(v)) throw std::invalid_argument("hj::LevelSetSolver::Advance: value holds a non-finite node");
  }
  const double* goal = target.empty() ? nullptr : target.data();
  double* phi = value.data();
  SolveStats stats;
  stats.min_step = std::numeric_limits<double>::infinity();
  double t = t0;
  while (t < t1) {
    const double remaining = t1 - t;
    double dt = 0.0;
    if (m.options.time == TimeScheme::kRk2) {
      m.Stage(phi, phi, m.stage1.data(), 0.0, 1.0, true, dt, remaining, nullptr);
      m.Stage(m.stage1.data(), phi, phi, 0.5, 0.5, false, dt, remaining, goal);
    } else {
      m.Stage(phi, phi, m.stage1.data(), 0.0, 1.0, true, dt, remaining, nullptr);
      m.Stage(m.stage1.data(), phi, m.stage2.data(), 0.75, 0.25, false, dt, remaining, nullptr);
      m.Stage(m.stage2.data(), phi, phi, 1.0 / 3.0, 2.0 / 3.0, false, dt, remaining, goal);
    }
    if (!(dt > 0.0) || (dt < remaining && t + dt == t)) {
      throw std::runtime_error("hj::LevelSetSolver::Advance: the step " + common::FormatNumber(dt) + " at t = " +
                               common::FormatNumber(t) + " makes no progress (|dH/dp| bounds too large?)");
    }
    t = dt >= remaining ? t1 : t + dt;
    ++stats.steps;
    stats.min_step = std::min(stats.min_step, dt);
    stats.max_step = std::max(stats.max_step, dt);
  }
  return stats;
}

}  // namespace heliguard::reach::hj
