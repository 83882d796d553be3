// Scenario validation, the Fig. 6 default, and running an encounter.
#include <heliguard/sim/scenario.h>


#include <heliguard/dynamics/intruder.h>

#include <limits>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace heliguard::sim {
namespace {

void RequireFinite(const char* field, const Eigen::Vector3d& v) {
  if (!v.allFinite()) {
    std::ostringstream msg;
    msg << "Scenario." << field << " = (" << v.transpose() << ") is out of range: must be finite";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

dynamics::QuadrotorState StartState(const Scenario& s) {
  dynamics::QuadrotorState x = dynamics::RestState(s.start_ned);
  dynamics::Velocity(x) = s.start_velocity_ned;
  return x;
}

std::vector<dynamics::AdsbReport> HeardReports(const Scenario& scenario, const std::vector<IntruderTruth>& truth) {
  std::vector<dynamics::AdsbReport> heard;
  std::vector<dynamics::AdsbReport> reports;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    dynamics::AdsbLinkParams link = scenario.link;
    link.seed = scenario.link.seed + 7919 * i;  // independent noise per aircraft
    dynamics::AdsbLink adsb(
        link, {truth[i].address, truth[i].callsign, truth[i].pressure_altitude, truth[i].emitter_category});
    reports.clear();
    adsb.Poll(scenario.duration, *truth[i].motion, reports);
    for (const dynamics::TrackSample& o : truth[i].outliers) {
      if (o.t < 0.0 || o.t + link.latency > scenario.duration) continue;
      // The glitched report takes the place of the one the link gives at that time, if any.
      auto same = std::find_if(reports.begin(), reports.end(), [&o](const dynamics::AdsbReport& r) {
        return std::abs(r.time_of_applicability - o.t) < 1e-9;
      });
      if (same == reports.end()) {
        dynamics::AdsbReport r;
        r.address = truth[i].address;
        truth[i].callsign.copy(r.callsign.data(), std::min<std::size_t>(truth[i].callsign.size(), 8));
        r.time_of_applicability = o.t;
        r.time_of_receipt = o.t + link.latency;
        r.pressure_altitude = truth[i].pressure_altitude;
        r.emitter_category = truth[i].emitter_category;
        if (truth[i].motion->Covers(o.t)) r.velocity_ned = truth[i].motion->StateAt(o.t).velocity_ned;
        same = reports.insert(reports.end(), r);
      }
      same->position_ned = o.position_ned;
    }
    heard.insert(heard.end(), reports.begin(), reports.end());
  }
  return heard;
}

long DeliverReports(const Scenario& scenario, const std::vector<IntruderTruth>& truth, HybridController& controller) {
  const std::vector<dynamics::AdsbReport> reports = HeardReports(scenario, truth);
  for (const dynamics::AdsbReport& r : reports) controller.Deliver(r);
  return static_cast<long>(reports.size());
}

bool Arrived(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, const Eigen::Vector3d& waypoint,
             double radius, double speed) {
  return (position - waypoint).norm() < radius && velocity.norm() < speed;
}

void Scenario::Validate() const {
  RequireFinite("start_ned", start_ned);
  RequireFinite("start_velocity_ned", start_velocity_ned);
  RequireFinite("waypoint_ned", waypoint_ned);
  RequireFinite("wind_ned", wind_ned);
  if (!(std::isfinite(duration) && duration > 0.0)) {
    throw std::invalid_argument("Scenario.duration = " + std::to_string(duration) +
                                " s is out of range: must be finite and > 0");
  }
  if (wind_bound && !(std::isfinite(*wind_bound) && *wind_bound >= 0.0)) {
    throw std::invalid_argument("Scenario.wind_bound = " + std::to_string(*wind_bound) +
                                " m/s is out of range: must be finite and >= 0");
  }
  if (!widened_wcert_tables.empty() && wcert_table.empty()) {
    throw std::invalid_argument("Scenario.widened_wcert_tables: given without wcert_table, the table for r_min itself");
  }
  if (!out_of_trim_tables.empty() && wcert_table.empty()) {
    throw std::invalid_argument("Scenario.out_of_trim_tables: given without wcert_table, the table in trim");
  }
  hybrid.Validate();
  link.Validate();
  if (hybrid.safety.track.latency_mode == safety::LatencyMode::kAddToReactionTime &&
      hybrid.safety.max_latency < link.latency) {
    throw std::invalid_argument("Scenario: safety.max_latency = " + std::to_string(hybrid.safety.max_latency) +
                                " s is out of range: with latency added to the reaction time it must be at least "
                                "the link latency " + std::to_string(link.latency) + " s");
  }
  for (std::size_t i = 0; i < intruders.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (intruders[j].address == intruders[i].address) {
        throw std::invalid_argument("Scenario.intruders[" + std::to_string(i) + "].address is the same as intruder " +
                                    std::to_string(j) + "'s: each aircraft needs its own ICAO address");
      }
    }
    for (std::size_t j = 0; j < recorded_intruders.size(); ++j) {
      if (recorded_intruders[j].address == intruders[i].address) {
        throw std::invalid_argument("Scenario.intruders[" + std::to_string(i) +
                                    "].address is the same as recorded intruder " + std::to_string(j) +
                                    "'s: each aircraft needs its own ICAO address");
      }
    }
    RequireFinite("intruders.position_ned", intruders[i].position_ned);
    RequireFinite("intruders.velocity_ned", intruders[i].velocity_ned);
    if (intruders[i].address > 0xFFFFFF || intruders[i].callsign.size() > 8) {
      throw std::invalid_argument("Scenario.intruders[" + std::to_string(i) +
                                  "]: address must be 24-bit and callsign at most 8 characters");
    }
  }
  for (std::size_t i = 0; i < recorded_intruders.size(); ++i) {
    const RecordedIntruderSpec& r = recorded_intruders[i];
    const std::string where = "Scenario.recorded_intruders[" + std::to_string(i) + "]";
    if (!r.track) throw std::invalid_argument(where + ".track is empty");
    if (r.address > 0xFFFFFF || r.callsign.size() > 8) {
      throw std::invalid_argument(where + ": address must be 24-bit and callsign at most 8 characters");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (recorded_intruders[j].address == r.address) {
        throw std::invalid_argument(where + ".address is the same as recorded intruder " + std::to_string(j) +
                                    "'s: each aircraft needs its own ICAO address");
      }
    }
  }
  if (!(traffic.max_gap > 0.0)) {
    throw std::invalid_argument("Scenario.traffic.max_gap = " + std::to_string(traffic.max_gap) + " s must be > 0");
  }
}

double Scenario::WorstClosingSpeed() const {
  double fastest = 0.0;
  for (const IntruderSpec& i : intruders) fastest = std::max(fastest, i.velocity_ned.head<2>().norm());
  for (const RecordedIntruderSpec& r : recorded_intruders) {
    const auto& s = r.track->samples();
    for (std::size_t k = 1; k < s.size(); ++k) {
      const double dt = s[k].t - s[k - 1].t;
      if (dt > r.track->max_gap()) continue;  // not flown: the track is broken there
      if (s[k].t < 0.0 || s[k - 1].t > duration) continue;  // outside the run
      fastest = std::max(fastest, (s[k].position_ned - s[k - 1].position_ned).head<2>().norm() / dt);
    }
  }
  return hybrid.control.position.cruise_speed + fastest;
}

std::vector<IntruderTruth> Scenario::Intruders() const {
  std::vector<IntruderTruth> all;
  for (const IntruderSpec& i : intruders) {
    all.push_back({i.address,
                   i.callsign,
                   std::make_shared<dynamics::ConstantVelocityIntruder>(i.position_ned, i.velocity_ned),
                   i.pressure_altitude,
                   {},
                   i.emitter_category});
  }
  for (const RecordedIntruderSpec& r : recorded_intruders) {
    all.push_back({r.address, r.callsign, r.track, r.pressure_altitude, r.outliers, r.emitter_category});
  }
  return all;
}

Scenario HeliguardScenario(const std::string& wcert_table, const std::vector<std::string>& widened_wcert_tables,
                           const std::vector<std::string>& out_of_trim_tables) {
  Scenario s = Fig6Scenario();
  s.name = "Fig. 6 mission, heliguard's configuration";
  s.duration = 90.0;
  s.hybrid.safety.compensate_drag = true;
  s.wcert_table = wcert_table;
  s.widened_wcert_tables = widened_wcert_tables;
  s.out_of_trim_tables = out_of_trim_tables;
  s.hybrid.safety.envelope_protection = true;
  s.hybrid.safety.vertical.enabled = true;
  s.hybrid.safety.checked_exit = true;
  s.hybrid.safety.widen_separation = true;
  s.hybrid.safety.drag_limited_heading = true;
  return s;
}

Scenario WithPapersConfiguration(Scenario s) {
  s.hybrid.safety.compensate_drag = false;
  s.hybrid.safety.reaction_time = 0.1;
  s.wcert_table.clear();
  s.hybrid.safety.wcert_table.reset();
  s.widened_wcert_tables.clear();
  s.hybrid.safety.widened_wcert_tables.clear();
  s.out_of_trim_tables.clear();
  s.hybrid.safety.out_of_trim_tables.clear();
  s.hybrid.safety.envelope_protection = false;
  s.hybrid.safety.vertical.enabled = false;
  s.hybrid.safety.checked_exit = false;
  s.hybrid.safety.widen_separation = false;
  s.hybrid.safety.drag_limited_heading = false;
  return s;
}

Scenario Fig6Scenario() {
  Scenario s;
  s.name = "paper Fig. 6";
  s.waypoint_ned = {500.0, 500.0, -100.0};
  s.wind_ned = {-10.0, -10.0, 0.0};
  s.duration = 60.0;
  s.hybrid.safety.max_acceleration = 14.0;
  s.hybrid.safety.min_separation = 20.0;
  s.hybrid.safety.reaction_time = 0.1;
  s.hybrid.safety.max_latency = 0.0;
  s.hybrid.safety.inflation = 5.0;
  s.hybrid.gps_sigma = 5.0;
  s.hybrid.safety.own_position_sigma = s.hybrid.gps_sigma;  // used with a risk budget
  s.link.latency = 0.0;
  s.link.position_sigma = 5.0;
  s.link.seed = 7;
  const double c = 70.0 / std::sqrt(2.0);
  s.intruders.push_back({"HELI1", 0xA00001, {550.0, 550.0, -100.0}, {-c, -c, 0.0}});
  return s;
}

double ArrivalTime(const automaton::Trajectory& tr, const Eigen::Vector3d& waypoint, double radius,
                   double speed) {
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const auto x = tr.state(i);
    if (Arrived(x.head<3>(), x.segment<3>(dynamics::kVelocityIndex), waypoint, radius, speed)) {
      return tr.time(i);
    }
  }
  return -1.0;
}

}  // namespace heliguard::sim
