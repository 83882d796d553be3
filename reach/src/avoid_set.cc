// Closed-form avoid set: boundary, inversion, area and queries.
#include <heliguard/reach/avoid_set.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace heliguard::reach {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

void Require(bool ok, const char* field, double value, const char* range) {
  common::Require(ok, "AvoidSet", field, value, range);
}

double WrapPi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace

// ---- EncounterFrame -----------------------------------------------------------------------

EncounterFrame::EncounterFrame(double rotation)
    : rotation_(rotation), c_(std::cos(rotation)), s_(std::sin(rotation)) {}

EncounterFrame EncounterFrame::For(const Eigen::Vector2d& velocity) {
  if (velocity.squaredNorm() == 0.0) return EncounterFrame(0.0);
  // Rotate the velocity's direction alpha onto -pi/2.
  return EncounterFrame(WrapPi(-0.5 * kPi - std::atan2(velocity.y(), velocity.x())));
}

Eigen::Vector2d EncounterFrame::ToEncounter(const Eigen::Vector2d& w) const {
  return {c_ * w.x() - s_ * w.y(), s_ * w.x() + c_ * w.y()};
}

Eigen::Vector2d EncounterFrame::ToWorld(const Eigen::Vector2d& e) const {
  return {c_ * e.x() + s_ * e.y(), -s_ * e.x() + c_ * e.y()};
}

double EncounterFrame::AngleToWorld(double encounter_angle) const {
  return WrapPi(encounter_angle - rotation_);
}

// ---- AvoidSet ------------------------------------------------------------------------------

AvoidSet::AvoidSet(double max_acceleration, double min_separation)
    : a_(max_acceleration), r_(min_separation) {
  Require(std::isfinite(a_) && a_ > 0.0, "max_acceleration", a_, "finite and > 0 m/s^2");
  Require(std::isfinite(r_) && r_ > 0.0, "min_separation", r_, "finite and > 0 m");
}

std::shared_ptr<const AvoidSetModel> AvoidSet::Widened(double inflation) const {
  Require(std::isfinite(inflation) && inflation >= 0.0, "inflation", inflation, "finite and >= 0 m");
  return std::make_shared<const AvoidSet>(a_, r_ + inflation);
}

void AvoidSet::CheckSpeed(double v) const {
  Require(std::isfinite(v) && v >= 0.0, "relative speed", v, "finite and >= 0 m/s");
}

double AvoidSet::CriticalAngle(double v) const {
  CheckSpeed(v);
  if (v * v <= 2.0 * a_ * r_) return 0.5 * kPi;
  return std::asin(std::sqrt(2.0 * a_ * r_) / v);
}

Eigen::Vector2d AvoidSet::BoundaryPoint(double theta, double v) const {
  const double k = v * v / (2.0 * a_);
  const double s = std::sin(theta), c = std::cos(theta);
  return {(r_ - k * s * s) * c, (r_ + k * (1.0 + c * c)) * s};
}

double AvoidSet::ManeuverTime(double theta, double v) const { return v * std::sin(theta) / a_; }

double AvoidSet::Extent(double v) const {
  CheckSpeed(v);
  return std::max(v * std::sqrt(2.0 * r_ / a_), r_ + v * v / (2.0 * a_)) + r_;
}

double AvoidSet::Wcmmd(double v) const {
  return BoundaryPoint(CriticalAngle(v), v).y();
}

double AvoidSet::HeadingAtOffset(double x, double v) const {
  const double th_c = CriticalAngle(v);
  const double target = std::min(std::abs(x), r_);
  const double k = v * v / (2.0 * a_);
  // X(th) = (r - k sin^2) cos falls from r at 0 to 0 at th_c; X' = -sin (r + 2k - 3k sin^2).
  double lo = 0.0, hi = th_c;
  double th = th_c * (1.0 - target / r_);
  for (int i = 0; i < 100 && hi - lo > 1e-15; ++i) {
    const double s = std::sin(th), c = std::cos(th);
    const double f = (r_ - k * s * s) * c - target;
    if (f > 0.0) lo = th; else hi = th;
    const double df = -s * (r_ + 2.0 * k - 3.0 * k * s * s);
    double next = df != 0.0 ? th - f / df : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - th) < 1e-16) break;
    th = next;
  }
  return x >= 0.0 ? th : kPi - th;
}

double AvoidSet::UpperBoundary(double x, double v) const {
  return BoundaryPoint(HeadingAtOffset(x, v), v).y();
}

double AvoidSet::Area(double v) const {
  const double th = CriticalAngle(v);
  const double k = v * v / (2.0 * a_);
  const double A = r_ + 2.0 * k;
  const double s2 = std::sin(2 * th), s4 = std::sin(4 * th), s6 = std::sin(6 * th);
  const double i2 = th / 2 - s2 / 4;
  const double i4 = 3 * th / 8 - s2 / 4 + s4 / 32;
  const double i6 = 5 * th / 16 - 15 * s2 / 64 + 3 * s4 / 64 - s6 / 192;
  // Under one branch: int_0^th_c y(th) (-x'(th)) dth with y (-x') = A^2 s^2 - 4 A k s^4 + 3 k^2 s^6.
  const double under_branch = A * A * i2 - 4.0 * A * k * i4 + 3.0 * k * k * i6;
  return 0.5 * kPi * r_ * r_ + 2.0 * under_branch;
}

std::vector<BoundarySample> AvoidSet::SampleBoundary(double v, int per_branch) const {
  if (per_branch < 2) {
    throw std::invalid_argument("AvoidSet::SampleBoundary: per_branch = " +
                                std::to_string(per_branch) + " is out of range: must be >= 2");
  }
  const double th_c = CriticalAngle(v);
  std::vector<BoundarySample> out;
  out.reserve(2 * static_cast<std::size_t>(per_branch));
  for (int i = 0; i < per_branch; ++i) {
    const double th = th_c * i / (per_branch - 1);
    out.push_back({th, BoundaryPoint(th, v)});
  }
  for (int i = per_branch - 1; i >= 0; --i) {
    const double th = kPi - th_c * i / (per_branch - 1);
    out.push_back({th, BoundaryPoint(th, v)});
  }
  return out;
}

bool AvoidSet::Contains(const RelativeState& s) const {
  const double v = s.velocity.norm();
  CheckSpeed(v);
  const Eigen::Vector2d p = EncounterFrame::For(s.velocity).ToEncounter(s.position);
  if (std::abs(p.x()) >= r_) return false;
  if (p.y() <= 0.0) return p.squaredNorm() < r_ * r_;
  return p.y() < UpperBoundary(p.x(), v);
}

double AvoidSet::DistanceToRightBranch(const Eigen::Vector2d& p, double v) const {
  const double th_c = CriticalAngle(v);
  auto d2 = [&](double th) { return (BoundaryPoint(th, v) - p).squaredNorm(); };
  constexpr int kCoarse = 64;
  int best = 0;
  double best_d2 = kInf;
  for (int i = 0; i <= kCoarse; ++i) {
    const double d = d2(th_c * i / kCoarse);
    if (d < best_d2) best_d2 = d, best = i;
  }
  // Golden-section search around the best coarse sample (the distance is unimodal there).
  double lo = th_c * std::max(best - 1, 0) / kCoarse, hi = th_c * std::min(best + 1, kCoarse) / kCoarse;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = d2(x1), f2 = d2(x2);
  for (int i = 0; i < 80 && hi - lo > 1e-13; ++i) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = d2(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = d2(x2);
    }
  }
  return std::sqrt(std::min({best_d2, f1, f2}));
}

double AvoidSet::SignedDistance(const RelativeState& s) const {
  const double v = s.velocity.norm();
  CheckSpeed(v);
  const Eigen::Vector2d p = EncounterFrame::For(s.velocity).ToEncounter(s.position);
  // The nearer branch to a point with x >= 0 is the right one (mirror symmetry).
  double d = DistanceToRightBranch({std::abs(p.x()), p.y()}, v);
  if (p.y() <= 0.0) d = std::min(d, std::abs(p.norm() - r_));  // the lower half circle
  return Contains(s) ? -d : d;
}

double AvoidSet::OptimalHeading(const RelativeState& s) const {
  const double v = s.velocity.norm();
  CheckSpeed(v);
  const EncounterFrame frame = EncounterFrame::For(s.velocity);
  const Eigen::Vector2d p = frame.ToEncounter(s.position);
  return frame.AngleToWorld(HeadingAtOffset(std::clamp(p.x(), -r_, r_), v));
}

double AvoidSet::OptimalHeadingNearest(const RelativeState& s, int grid_points) const {
  if (grid_points < 4 || grid_points % 2 != 0) {
    throw std::invalid_argument("AvoidSet::OptimalHeadingNearest: grid_points = " +
                                std::to_string(grid_points) + " must be even and >= 4");
  }
  const double v = s.velocity.norm();
  CheckSpeed(v);
  const EncounterFrame frame = EncounterFrame::For(s.velocity);
  const Eigen::Vector2d p = frame.ToEncounter(s.position);
  const double th_c = CriticalAngle(v);
  const int n = grid_points / 2;
  double best_th = 0.0, best_d2 = kInf;
  for (int i = 0; i < n; ++i) {
    const double th = th_c * i / (n - 1);
    for (double candidate : {th, kPi - th}) {
      const double d = (BoundaryPoint(candidate, v) - p).squaredNorm();
      if (d < best_d2) best_d2 = d, best_th = candidate;
    }
  }
  return frame.AngleToWorld(best_th);
}

double AvoidSet::TimeToManeuver(const RelativeState& s) const {
  const double v = s.velocity.norm();
  CheckSpeed(v);
  const Eigen::Vector2d p = EncounterFrame::For(s.velocity).ToEncounter(s.position);
  const bool in_circle = p.squaredNorm() < r_ * r_;
  if (v == 0.0) return in_circle ? 0.0 : kInf;
  if (std::abs(p.x()) >= r_) return kInf;
  if (p.y() <= 0.0 && !in_circle) return kInf;
  return (p.y() - UpperBoundary(p.x(), v)) / v;
}

double MinimumRangeUnderOptimalHeading(const AvoidSet& set, const RelativeState& start,
                                       double horizon, double dt) {
  Require(std::isfinite(horizon) && horizon > 0.0, "horizon", horizon, "finite and > 0 s");
  Require(std::isfinite(dt) && dt > 0.0 && dt <= horizon, "dt", dt, "in (0, horizon] s");
  const double heading = set.OptimalHeading(start);
  const Eigen::Vector2d acc = set.max_acceleration() * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  auto range = [&](double t) { return (start.position + start.velocity * t + 0.5 * t * t * acc).norm(); };
  const long n = static_cast<long>(std::ceil(horizon / dt));
  long best = 0;
  double best_range = range(0.0);
  for (long i = 1; i <= n; ++i) {
    const double r = range(std::min(horizon, i * dt));
    if (r < best_range) best_range = r, best = i;
  }
  double lo = std::max(0.0, (best - 1) * dt), hi = std::min(horizon, (best + 1) * dt);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 100 && hi - lo > 1e-12; ++i) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    if (range(x1) < range(x2)) hi = x2; else lo = x1;
  }
  return std::min(best_range, range(0.5 * (lo + hi)));
}

}  // namespace heliguard::reach
