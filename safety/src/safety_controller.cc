// Safety decision and control conversion.
#include <heliguard/safety/safety_controller.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace heliguard::safety {
namespace {

void Require(bool ok, const char* field, double value, const char* range) {
  common::Require(ok, "SafetyParams", field, value, range);
}

constexpr double kNoThreat = 1e9;  // margin without any track, m: finite, for the root finder

}  // namespace

void VerticalParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* range) {
    common::Require(ok, "VerticalParams", field, value, range);
  };
  require(std::isfinite(threshold) && threshold > 0.0, "threshold", threshold, "finite and > 0 m");
  require(std::isfinite(rate_margin) && rate_margin >= 0.0, "rate_margin", rate_margin, "finite and >= 0 m/s");
  require(std::isfinite(horizon_margin) && horizon_margin >= 0.0, "horizon_margin", horizon_margin,
          "finite and >= 0 s");
  require(std::isfinite(pressure_uncertainty) && pressure_uncertainty >= 0.0, "pressure_uncertainty",
          pressure_uncertainty, "finite and >= 0 m");
}

void SafetyParams::Validate() const {
  Require(std::isfinite(max_acceleration) && max_acceleration > 0.0, "max_acceleration", max_acceleration,
          "finite and > 0 m/s^2");
  Require(std::isfinite(min_separation) && min_separation > 0.0, "min_separation", min_separation, "finite and > 0 m");
  Require(std::isfinite(reaction_time) && reaction_time >= 0.0, "reaction_time", reaction_time, "finite and >= 0 s");
  Require(std::isfinite(max_latency) && max_latency >= 0.0, "max_latency", max_latency, "finite and >= 0 s");
  Require(std::isfinite(inflation) && inflation >= 0.0, "inflation", inflation, "finite and >= 0 m");
  Require(risk_budget >= 0.0 && risk_budget < 1.0, "risk_budget", risk_budget, "in [0, 1)");
  Require(std::isfinite(own_position_sigma) && own_position_sigma >= 0.0, "own_position_sigma", own_position_sigma,
          "finite and >= 0 m");
  Require(std::isfinite(speed_quantum) && speed_quantum > 0.0, "speed_quantum", speed_quantum, "finite and > 0 m/s");
  Require(std::isfinite(heading_margin) && heading_margin >= 0.0, "heading_margin", heading_margin, "finite and >= 0 m");
  Require(std::isfinite(wind_bound) && wind_bound >= 0.0, "wind_bound", wind_bound, "finite and >= 0 m/s");
  Require(std::isfinite(envelope_margin) && envelope_margin >= 0.0, "envelope_margin", envelope_margin,
          "finite and >= 0 m/s");
  track.Validate();
  vertical.Validate();
  if (wcert_table) {
    const WcertTable& t = *wcert_table;
    std::ostringstream msg;
    if (t.compensate_drag != compensate_drag) {
      msg << "SafetyParams.wcert_table was computed for the " << (t.compensate_drag ? "drag-compensating" : "paper's")
          << " maneuver; compensate_drag says the other";
    } else if (t.r_min != min_separation) {
      msg << "SafetyParams.wcert_table is for r_min " << t.r_min << " m, min_separation is " << min_separation << " m";
    } else if (!(max_acceleration >= t.grid.a_min - 1e-9 &&
                 max_acceleration <= t.grid.a(t.grid.a_count() - 1) + 1e-9)) {
      msg << "SafetyParams.wcert_table covers a_max " << t.grid.a_min << " to " << t.grid.a(t.grid.a_count() - 1)
          << " m/s^2, max_acceleration is " << max_acceleration << " m/s^2";
    }
    if (!msg.str().empty()) throw std::invalid_argument(msg.str());
  }
  for (std::size_t i = 0; i < widened_wcert_tables.size(); ++i) {
    std::string why = WidenedTableMismatch(widened_wcert_tables[i].get(), min_separation, compensate_drag,
                                           max_acceleration, max_acceleration);
    if (why.empty() && !wcert_table) why = " needs wcert_table, the table for r_min itself";
    if (!why.empty()) {
      throw std::invalid_argument("SafetyParams.widened_wcert_tables[" + std::to_string(i) + "]" + why);
    }
  }
  for (std::size_t i = 0; i < out_of_trim_tables.size(); ++i) {
    std::string why = OutOfTrimTableMismatch(out_of_trim_tables[i].get(), min_separation, compensate_drag,
                                             max_acceleration, max_acceleration);
    if (why.empty() && !wcert_table) why = " needs wcert_table, the table in trim";
    if (!why.empty()) throw std::invalid_argument("SafetyParams.out_of_trim_tables[" + std::to_string(i) + "]" + why);
  }
  if (widen_separation && avoid_set && !avoid_set->Widened(0.0)) {
    throw std::invalid_argument("SafetyParams.widen_separation: the avoid_set model cannot widen");
  }
  if (avoid_set &&
      (avoid_set->max_acceleration() != max_acceleration || avoid_set->min_separation() != min_separation)) {
    std::ostringstream msg;
    msg << "SafetyParams.avoid_set is for a_max " << avoid_set->max_acceleration() << " m/s^2 and r_min "
        << avoid_set->min_separation() << " m, the parameters say " << max_acceleration << " m/s^2 and "
        << min_separation << " m";
    throw std::invalid_argument(msg.str());
  }
  Require(std::isfinite(maneuvering_clear) && maneuvering_clear > 0.0, "maneuvering_clear", maneuvering_clear,
          "finite and > 0 m");
  Require(std::isfinite(return_margin) && return_margin >= 0.0, "return_margin", return_margin, "finite and >= 0 m");
  if (maneuvering) {
    const reach::ManeuveringSetParams& m = maneuvering->params();
    std::ostringstream msg;
    if (m.max_acceleration != max_acceleration || m.min_separation != min_separation) {
      msg << "SafetyParams.maneuvering is for a_max " << m.max_acceleration << " m/s^2 and r_min " << m.min_separation
          << " m, the parameters say " << max_acceleration << " m/s^2 and " << min_separation << " m";
    } else if (track.latency_mode != LatencyMode::kPropagateByAge) {
      msg << "SafetyParams.maneuvering needs track.latency_mode kPropagateByAge: its margin covers the track's age";
    }
    if (!msg.str().empty()) throw std::invalid_argument(msg.str());
  }
}

namespace {

// Why `table` was not computed for the maneuver `compensate_drag` and a_max over [a_lo, a_hi]
// (m/s^2); empty when it was.
std::string ManeuverMismatch(const WcertTable& table, bool compensate_drag, double a_lo, double a_hi) {
  std::ostringstream msg;
  if (table.compensate_drag != compensate_drag) {
    msg << " was computed for the " << (table.compensate_drag ? "drag-compensating" : "paper's")
        << " maneuver, not the " << (compensate_drag ? "drag-compensating" : "paper's") << " one";
  } else if (table.grid.a_min > a_lo + 1e-9 || table.grid.a(table.grid.a_count() - 1) < a_hi - 1e-9) {
    msg << " covers a_max [" << table.grid.a_min << ", " << table.grid.a(table.grid.a_count() - 1)
        << "] m/s^2, not [" << a_lo << ", " << a_hi << "]";
  }
  return msg.str();
}

}  // namespace

std::string WidenedTableMismatch(const WcertTable* table, double r_min, bool compensate_drag, double a_lo,
                                 double a_hi) {
  if (table == nullptr) return " is empty";
  if (!(table->r_min > r_min)) {
    std::ostringstream msg;
    msg << " is for r_min " << table->r_min << " m, not above r_min " << r_min << " m";
    return msg.str();
  }
  return ManeuverMismatch(*table, compensate_drag, a_lo, a_hi);
}

std::string OutOfTrimTableMismatch(const WcertTable* table, double r_min, bool compensate_drag, double a_lo,
                                   double a_hi) {
  if (table == nullptr) return " is empty";
  if (!(table->start_acceleration > 0.0)) return " starts in trim (start_acceleration 0): it belongs in wcert_table";
  if (table->r_min != r_min) {
    std::ostringstream msg;
    msg << " is for r_min " << table->r_min << " m, not r_min " << r_min << " m";
    return msg.str();
  }
  return ManeuverMismatch(*table, compensate_drag, a_lo, a_hi);
}

namespace {

// A table's bound at (a, v, air speed); tables at rest alone (the paper's) are read at rest
// whatever the air speed, as the paper uses them.
WcertBound BoundOf(const WcertTable& t, double a, double v, double airspeed) {
  return t.Bound(a, v, t.grid.s_max > 0.0 ? airspeed : 0.0);
}

// SafetyParams::OutOfTrimExcess, given `trim`, wcert_table's bound at (v, airspeed), which the
// callers have at hand.
WcertBound ExcessOver(const SafetyParams& p, const WcertBound& trim, double v, double airspeed, double acceleration) {
  if (!p.wcert_table || p.out_of_trim_tables.empty() || acceleration == 0.0) return {0.0, false};
  // The smallest start acceleration at or above the ownship's (none: beyond them all).
  double level = INFINITY;
  for (const std::shared_ptr<const WcertTable>& t : p.out_of_trim_tables) {
    if (t->start_acceleration >= acceleration) level = std::min(level, t->start_acceleration);
  }
  const bool beyond = !std::isfinite(level);
  WcertBound worst{trim.wcert, beyond};
  for (const std::shared_ptr<const WcertTable>& t : p.out_of_trim_tables) {
    if (!beyond && t->start_acceleration > level) continue;
    const WcertBound b = BoundOf(*t, p.max_acceleration, v, airspeed);
    worst = {std::max(worst.wcert, b.wcert), worst.outside || b.outside};
  }
  return {worst.wcert - trim.wcert, worst.outside || trim.outside};
}

}  // namespace

WcertBound SafetyParams::OutOfTrimExcess(double v, double airspeed, double acceleration) const {
  if (!wcert_table) return {0.0, false};
  return ExcessOver(*this, BoundOf(*wcert_table, max_acceleration, v, airspeed), v, airspeed, acceleration);
}

WcertBound SafetyParams::ReactionTimeFor(double v, double airspeed, double acceleration) const {
  if (!wcert_table) return {EffectiveReactionTime(), false};
  WcertBound b = BoundOf(*wcert_table, max_acceleration, v, airspeed);
  const WcertBound excess = ExcessOver(*this, b, v, airspeed, acceleration);
  b = {b.wcert + excess.wcert + AddedLatency(), b.outside || excess.outside};
  return b;
}

std::optional<WcertBound> SafetyParams::WidenedReactionTimeFor(double v, double airspeed, double inflation,
                                                               double acceleration) const {
  // Widened above the braking speed of K_h for r + rho only (see widen_separation).
  if (!widen_separation || !(v * v > 2.0 * max_acceleration * (min_separation + inflation))) return std::nullopt;
  if (!wcert_table) return WcertBound{EffectiveReactionTime(), false};
  const WcertTable* best = nullptr;
  for (const std::shared_ptr<const WcertTable>& t : widened_wcert_tables) {
    if (t->r_min >= min_separation + inflation && (best == nullptr || t->r_min < best->r_min)) best = t.get();
  }
  if (best == nullptr) return std::nullopt;
  // The largest of that table's and every smaller r_min's, the base table's included: the
  // searched reaction times rise with r_min, but not at every node (a few fall by a search step
  // or three where the maneuver saturates), and a larger separation never needs less.
  const WcertBound trim = BoundOf(*wcert_table, max_acceleration, v, airspeed);
  WcertBound b = trim;
  for (const std::shared_ptr<const WcertTable>& t : widened_wcert_tables) {
    if (t->r_min > best->r_min) continue;
    const WcertBound w = BoundOf(*t, max_acceleration, v, airspeed);
    b = {std::max(b.wcert, w.wcert), b.outside || w.outside};
  }
  const WcertBound excess = ExcessOver(*this, trim, v, airspeed, acceleration);
  b = {b.wcert + excess.wcert + AddedLatency(), b.outside || excess.outside};
  return b;
}

double SafetyParams::RiskRadius(double track_sigma) const {
  if (!(risk_budget > 0.0)) return 0.0;
  const double k = std::sqrt(2.0 * std::log(1.0 / risk_budget));
  return k * std::hypot(own_position_sigma, track_sigma);
}

double SafetyParams::InflationFor(double own_speed, double track_sigma) const {
  const double base = std::max(inflation, std::ceil(RiskRadius(track_sigma) / kInflationStep) * kInflationStep);
  if (track.latency_mode != LatencyMode::kAddToReactionTime) return base;
  return base + max_latency * std::ceil(own_speed / kOwnSpeedStep) * kOwnSpeedStep;
}

double SafetyParams::CruiseCap() const {
  if (!envelope_protection || !wcert_table || wcert_table->grid.s_max <= 0.0) return INFINITY;
  return std::max(wcert_table->grid.s_max - wind_bound - envelope_margin, kSlowestCruise);
}

SafetyController::SafetyController(const SafetyParams& params)
    : params_((params.Validate(), params)), avoid_(AvoidSetOf(params_)) {}

std::shared_ptr<const reach::AvoidSetModel> AvoidSetOf(const SafetyParams& params) {
  if (params.avoid_set) return params.avoid_set;
  return std::make_shared<const reach::AvoidSet>(params.max_acceleration, params.min_separation);
}

ReportResult SafetyController::OnReport(const dynamics::AdsbReport& report, const Eigen::Vector2d& own_velocity) {
  return OnReport(report, own_velocity, PutOff{Eigen::Vector2d::Constant(INFINITY), 0.0, 0.0});
}

ReportResult SafetyController::OnReport(const dynamics::AdsbReport& report, const Eigen::Vector2d& own_velocity,
                                        const PutOff& put_off) {
  Entry* entry = nullptr;
  for (Entry& e : tracks_) {
    if (e.track.address() == report.address) entry = &e;
  }
  if (entry == nullptr) {
    tracks_.push_back(Entry{IntruderTrack(params_.track, report.address), nullptr, -1.0});
    entry = &tracks_.back();
  }
  ReportResult result{entry->track.Update(report), static_cast<std::size_t>(entry - tracks_.data())};
  if (result.outcome != ReportOutcome::kUsed && result.outcome != ReportOutcome::kRestarted) return result;
  const double range = (put_off.own_position - entry->track.PositionAt(report.time_of_receipt)).norm();
  result.outside_envelope = UpdateSet(*entry, report.time_of_receipt, own_velocity, range, put_off);
  return result;
}

void SafetyController::Maintain(double t, const Eigen::Vector2d& own_velocity, const PutOff& put_off,
                                std::vector<std::uint32_t>* outside) {
  for (Entry& e : tracks_) {
    if (!e.track.initialized()) continue;
    if (UpdateSet(e, t, own_velocity, (put_off.own_position - e.track.PositionAt(t)).norm(), put_off) && outside) {
      outside->push_back(e.track.address());
    }
  }
}

double SafetyController::Extent(double v, double reaction_time, double inflation, bool widened) {
  if (widened) return Widened(inflation).Extent(v) + v * reaction_time;
  return avoid_->Extent(v) + v * reaction_time + inflation;
}

const reach::AvoidSetModel& SafetyController::Widened(double inflation) {
  auto it = widened_.find(inflation);
  if (it == widened_.end()) it = widened_.emplace(inflation, avoid_->Widened(inflation)).first;
  return *it->second;
}

bool SafetyController::VerticalThreat(const IntruderTrack& track, double t, double range, double speed) const {
  const VerticalParams& v = params_.vertical;
  if (!v.enabled || !own_vertical_) return true;
  const OwnVertical& own = *own_vertical_;
  double threshold = v.threshold;
  double z = track.AltitudeAt(t);
  if (track.pressure_altitude()) {
    if (own.pressure_offset) {
      z -= *own.pressure_offset;  // the ownship's barometer relates the two references
    } else {
      threshold += v.pressure_uncertainty;
    }
  }
  const double horizon = std::isfinite(range) ? range / std::max(speed, 1.0) + v.horizon_margin : INFINITY;
  // Where the intruder can be within the horizon: from z, at its reported rate give or take
  // the margin (a rate of either sign keeps z itself in the range).
  const double rate_lo = std::min(track.vertical_rate() - v.rate_margin, 0.0);
  const double rate_hi = std::max(track.vertical_rate() + v.rate_margin, 0.0);
  const double own_lo = own.z_min - own.rate_bound * horizon, own_hi = own.z_max + own.rate_bound * horizon;
  // Interval arithmetic with an infinite horizon: a zero rate adds nothing.
  const double intruder_lo = rate_lo < 0.0 ? z + rate_lo * horizon : z;
  const double intruder_hi = rate_hi > 0.0 ? z + rate_hi * horizon : z;
  // A threat when the two ranges come closer than the threshold.
  return intruder_lo - own_hi < threshold && own_lo - intruder_hi < threshold;
}

SafetyController::SetTerms SafetyController::TermsFor(double speed, const Eigen::Vector2d& own_velocity,
                                                      double track_sigma, double acceleration) const {
  const double q = params_.speed_quantum;
  return TermsAt(std::ceil(speed / q) * q, own_velocity.norm() + params_.wind_bound,
                 params_.InflationFor(own_velocity.norm(), track_sigma), acceleration);
}

SafetyController::SetTerms SafetyController::TermsAt(double rounded_speed, double airspeed, double inflation,
                                                     double acceleration) const {
  if (const std::optional<WcertBound> w =
          params_.WidenedReactionTimeFor(rounded_speed, airspeed, inflation, acceleration)) {
    return {rounded_speed, *w, inflation, true};
  }
  return {rounded_speed, params_.ReactionTimeFor(rounded_speed, airspeed, acceleration), inflation, false};
}

bool SafetyController::UpdateSet(Entry& e, double t, const Eigen::Vector2d& own_velocity, double range,
                                 const PutOff& put_off) {
  if (e.set && frozen_ == e.track.address()) return false;
  const double speed = (own_velocity - e.track.velocity()).norm();
  e.threat = VerticalThreat(e.track, t, range, speed);
  const auto [rounded, reaction, inflation, widened] =
      TermsFor(speed, own_velocity, e.track.PositionSigmaAt(t), own_acceleration_);
  // A set inflated by at most kInflationStep more than needed is kept (risk_budget): the track's
  // sigma grows between reports and falls at each, and a rebuild per swing buys nothing.
  const double spare = e.set ? e.set->inflation() - inflation : -1.0;
  if (e.set && e.set_speed == rounded && e.set->reaction_time() == reaction.wcert && spare >= 0.0 &&
      spare <= SafetyParams::kInflationStep && (e.set->widened_model() != nullptr) == widened) {
    e.confirmed_speed = speed;
    return false;
  }
  if (std::isfinite(range)) {
    // Within the horizon the range shrinks by at most the closing speed (below rounded) plus
    // what the ownship's acceleration (under 20 m/s^2) adds, and the fix may jump; 50 m to spare.
    const double h = put_off.horizon;
    const double shrink = (rounded + 20.0 * h) * h + put_off.fix_jump + 50.0;
    const double old_reaction = e.set ? e.set->reaction_time() : 0.0, old_inflation = e.set ? e.set->inflation() : 0.0;
    const bool old_widened = e.set && e.set->widened_model() != nullptr;
    double extent = Extent(std::max(rounded, e.set_speed), std::max(reaction.wcert, old_reaction),
                           std::max(inflation, old_inflation), widened || old_widened);
    if (params_.UsesManeuveringSet(e.track.emitter_category())) {
      // The maneuvering set reaches farther (the intruder may turn toward the ownship, and its
      // report ages): its bound at the end of the horizon, when the set is looked at next.
      const double age = t + h - e.track.estimate_time();
      extent = std::max(extent, params_.maneuvering->Extent(e.track.velocity().norm(), age,
                                                            std::max(reaction.wcert, old_reaction),
                                                            std::max(inflation, old_inflation)));
    }
    if (range > extent + shrink) return false;
  }
  e.set = SetFor(rounded, reaction.wcert, inflation, widened);
  e.set_speed = rounded;
  e.confirmed_speed = speed;
  e.outside = reaction.outside;
  if (reaction.outside) ++outside_builds_;
  return reaction.outside;
}

std::shared_ptr<const reach::GuardedSet> SafetyController::SetFor(double rounded_speed, double reaction_time,
                                                                  double inflation, bool widened) {
  const std::array<double, 4> key{rounded_speed, reaction_time, inflation, widened ? 1.0 : 0.0};
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  if (cache_.size() >= kCacheSize) cache_.clear();  // tracks keep theirs alive
  reach::GuardedSetOptions options;
  options.widen_separation = widened;
  auto set = std::make_shared<const reach::GuardedSet>(*avoid_, rounded_speed, reaction_time, inflation, options);
  cache_.emplace(key, set);
  return set;
}

void SafetyController::DropStale(double t, std::vector<std::uint32_t>& dropped) {
  for (std::size_t i = 0; i < tracks_.size();) {
    if (tracks_[i].track.Stale(t)) {
      dropped.push_back(tracks_[i].track.address());
      tracks_.erase(tracks_.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
}

reach::RelativeState SafetyController::Relative(const Entry& e, double t, const Eigen::Vector2d& own_position,
                                                const Eigen::Vector2d& own_velocity) const {
  return {own_position - e.track.PositionAt(t), own_velocity - e.track.velocity()};
}

reach::ManeuveringMargin SafetyController::TubeMargin(const Entry& e, double t, const Eigen::Vector2d& own_position,
                                                     const Eigen::Vector2d& own_velocity, double reaction_time,
                                                     double inflation) const {
  const reach::ManeuveringQuery query{own_position - e.track.PositionAt(t), own_velocity, e.track.velocity(),
                                      t - e.track.estimate_time(), reaction_time, inflation};
  return params_.maneuvering->Evaluate(query);
}

double SafetyController::SetMargin(const Entry& e, const reach::GuardedSet& set, double t,
                                   const Eigen::Vector2d& own_position, const Eigen::Vector2d& own_velocity,
                                   bool* maneuvering) const {
  const double set_margin = set.VerticalMargin(Relative(e, t, own_position, own_velocity));
  if (maneuvering) *maneuvering = false;
  if (!params_.UsesManeuveringSet(e.track.emitter_category())) return set_margin;
  const reach::ManeuveringMargin m =
      TubeMargin(e, t, own_position, own_velocity, set.reaction_time(), set.inflation());
  if (!m.covered || !(m.margin < set_margin)) return set_margin;
  if (maneuvering) *maneuvering = true;
  return m.margin;
}

double SafetyController::Margin(double t, const Eigen::Vector2d& own_position,
                                const Eigen::Vector2d& own_velocity) const {
  double m = kNoThreat;
  for (const Entry& e : tracks_) {
    if (e.set && e.threat) m = std::min(m, EntryMargin(e, t, own_position, own_velocity));
  }
  return m;
}

double SafetyController::MarginExcept(std::uint32_t address, double t, const Eigen::Vector2d& own_position,
                                      const Eigen::Vector2d& own_velocity) const {
  double m = kNoThreat;
  for (const Entry& e : tracks_) {
    if (e.set && e.threat && e.track.address() != address) {
      m = std::min(m, EntryMargin(e, t, own_position, own_velocity));
    }
  }
  return m;
}

SafetyDecision SafetyController::Decide(double t, const Eigen::Vector2d& own_position,
                                        const Eigen::Vector2d& own_velocity) const {
  SafetyDecision d;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Entry& e = tracks_[i];
    if (!e.set || !e.threat) continue;
    const reach::RelativeState rel = Relative(e, t, own_position, own_velocity);
    bool maneuvering = false;
    const double margin = EntryMargin(e, t, own_position, own_velocity, &maneuvering);
    const double urgency = margin / std::max(rel.velocity.norm(), 1e-6);
    if (urgency < d.urgency) {
      d.intruder = i;
      d.margin = margin;
      d.urgency = urgency;
      d.range = rel.position.norm();
      d.maneuvering = maneuvering;
      // Eq. 6's heading, whichever set decides: the tube's gradient is optimal for its 2 s
      // game, which running ahead of the helicopter along its path wins by delaying the
      // encounter, not by resolving it (docs/reachability.md).
      // With widen_separation, the widened set's heading: the one that covers the estimate's error.
      const reach::AvoidSetModel* widened = e.set->widened_model();
      d.heading = (widened ? *widened : *avoid_).OptimalHeading(rel);
    }
  }
  d.inside = d.intruder.has_value() && d.margin <= 0.0;
  d.acceleration = d.inside ? params_.max_acceleration : 0.0;
  return d;
}

double SafetyController::ManeuveringMarginNow(std::size_t i, double t, const Eigen::Vector2d& own_position,
                                              const Eigen::Vector2d& own_velocity) const {
  const Entry& e = tracks_.at(i);
  if (!params_.UsesManeuveringSet(e.track.emitter_category())) return -INFINITY;
  const SetTerms now = TermsFor((own_velocity - e.track.velocity()).norm(), own_velocity, e.track.PositionSigmaAt(t),
                                own_acceleration_);
  const reach::ManeuveringMargin m = TubeMargin(e, t, own_position, own_velocity, now.reaction.wcert, now.inflation);
  return m.covered ? m.margin : -INFINITY;
}

double SafetyController::ReturnMargin(double t, const control::PredictedReturn& path) {
  double m = kNoThreat;
  if (path.count <= 0) return m;
  const int end = std::clamp(path.settled, 0, path.count - 1);
  for (const Entry& e : tracks_) {
    if (!e.set || !e.threat) continue;
    const Eigen::Vector2d heli_v = e.track.velocity();
    // The track's sigma when the sets would be built (along the return it only grows while the
    // track coasts, and a report brings it back).
    const double sigma = e.track.PositionSigmaAt(t);
    if (end > 0) {
      // And the largest acceleration on them (from one sample to the next, and the ownship's
      // now): a conflict on the way back starts a maneuver out of trim.
      double relative = 0.0, own = 0.0, acceleration = own_acceleration_;
      for (int k = 0; k < end; ++k) {
        const control::ReturnSample& s = path.samples[static_cast<std::size_t>(k)];
        relative = std::max(relative, (s.velocity - heli_v).norm());
        own = std::max(own, s.velocity.norm());
        const control::ReturnSample& next = path.samples[static_cast<std::size_t>(k + 1)];
        acceleration = std::max(acceleration, (next.velocity - s.velocity).norm() / (next.time - s.time));
      }
      const SetTerms terms = TermsAt(std::ceil(relative / kReturnSpeedStep) * kReturnSpeedStep,
                                     own + params_.wind_bound, params_.InflationFor(own, sigma), acceleration);
      const std::shared_ptr<const reach::GuardedSet> set =
          SetFor(terms.rounded, terms.reaction.wcert, terms.inflation, terms.widened);
      for (int k = 0; k < end; ++k) {
        const control::ReturnSample& s = path.samples[static_cast<std::size_t>(k)];
        m = std::min(m, SetMargin(e, *set, t + s.time, s.position, s.velocity));
      }
    }
    const control::ReturnSample& settled = path.samples[static_cast<std::size_t>(end)];
    // Settled is cruise: its acceleration is below kSettledAcceleration.
    const SetTerms terms = TermsFor((settled.velocity - heli_v).norm(), settled.velocity, sigma,
                                    control::PredictedReturn::kSettledAcceleration);
    const std::shared_ptr<const reach::GuardedSet> set =
        SetFor(terms.rounded, terms.reaction.wcert, terms.inflation, terms.widened);
    m = std::min(m, SetMargin(e, *set, t + settled.time, settled.position, settled.velocity));
  }
  return m;
}

std::optional<std::size_t> SafetyController::FindTrack(std::uint32_t address) const {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (tracks_[i].track.address() == address) return i;
  }
  return std::nullopt;
}

double SafetyController::RangeTo(std::size_t i, double t, const Eigen::Vector2d& own_position) const {
  return (own_position - tracks_.at(i).track.PositionAt(t)).norm();
}

double MaxManeuverForce(const dynamics::QuadrotorParams& quad) {
  const double f = quad.MaxThrust() / quad.mass;
  return std::sqrt(std::max(f * f - quad.gravity * quad.gravity, 0.0));
}

ManeuverForce ManeuverForceFor(double heading, double acceleration, bool compensate_drag, double drag_per_mass,
                               const Eigen::Vector2d& ground_velocity, const Eigen::Vector2d& wind_drag,
                               double max_force) {
  if (!compensate_drag) return {heading, acceleration};
  const Eigen::Vector2d f =
      acceleration * Eigen::Vector2d(std::cos(heading), std::sin(heading)) + drag_per_mass * ground_velocity + wind_drag;
  return {std::atan2(f.y(), f.x()), std::min(f.norm(), max_force)};
}

control::AttitudeReference SafetyController::AttitudeFor(double heading, double acceleration, double yaw,
                                                          double yaw_reference, bool exact) const {
  constexpr double g = dynamics::kGravity;
  const double ax = acceleration * std::cos(heading - yaw);
  const double ay = acceleration * std::sin(heading - yaw);
  control::AttitudeReference ref;
  if (exact) {
    const double theta = std::atan2(-ax, g);
    ref.angles << std::atan2(ay * std::cos(theta), g), theta, yaw_reference;
  } else {
    ref.angles << std::atan2(ay, g), -std::atan2(ax, g), yaw_reference;
  }
  return ref;
}

}  // namespace heliguard::safety
