// ADS-B link simulation.
#include <heliguard/dynamics/adsb_link.h>

#include <cmath>
#include <string>

#include <heliguard/common/validate.h>

namespace heliguard::dynamics {

void AdsbLinkParams::Validate() const {
  constexpr const char* kWho = "AdsbLinkParams";
  common::RequirePositive(kWho, "report_rate", report_rate, "Hz");
  common::RequireNonNegative(kWho, "latency", latency, "s");
  common::RequireInRange(kWho, "drop_probability", drop_probability, "", 0.0, 1.0);
  common::RequireNonNegative(kWho, "position_sigma", position_sigma, "m");
  common::RequireFinite(kWho, "first_report_time", first_report_time, "s");
}

AdsbLink::AdsbLink(const AdsbLinkParams& params, const AdsbIdentity& identity)
    : params_((params.Validate(), params)),
      address_(identity.address),
      pressure_altitude_(identity.pressure_altitude),
      emitter_category_(identity.emitter_category),
      // Separate streams for drops and for position noise: changing the drop probability
      // leaves the noise of the reports that do arrive unchanged.
      drops_(params.seed ^ 0x9E3779B97F4A7C15ULL),
      gps_(params.position_sigma, params.seed) {
  if (identity.address > 0xFFFFFFu) {
    throw std::invalid_argument("AdsbIdentity.address = " + std::to_string(identity.address) +
                                " is out of range: must be a 24-bit ICAO address (<= 0xFFFFFF)");
  }
  if (identity.callsign.size() > 8) {
    throw std::invalid_argument("AdsbIdentity.callsign = \"" + std::string(identity.callsign) +
                                "\" is out of range: at most 8 characters");
  }
  identity.callsign.copy(callsign_.data(), identity.callsign.size());
}

int AdsbLink::Poll(double t, const Intruder& truth, std::vector<AdsbReport>& out) {
  if (!std::isfinite(t)) {
    throw std::invalid_argument("AdsbLink::Poll: t = " + common::FormatNumber(t) + " s is not finite");
  }
  if (!(t >= last_poll_)) {
    throw std::invalid_argument("AdsbLink::Poll: t = " + common::FormatNumber(t) +
                                " s is before the previous poll at " +
                                common::FormatNumber(last_poll_) + " s");
  }
  last_poll_ = t;
  int received = 0;
  for (;;) {
    const double t_k =
        params_.first_report_time + static_cast<double>(next_report_) / params_.report_rate;
    const double arrival = t_k + params_.latency;
    if (arrival > t) break;
    ++next_report_;
    if (!truth.Covers(t_k)) continue;
    ++sent_;
    // Draw the noise whether or not the report is dropped, so the stream stays aligned with k.
    const IntruderState s = truth.StateAt(t_k);
    const Eigen::Vector3d measured = gps_.Measure(s.position_ned);
    if (drops_.Uniform() < params_.drop_probability) {
      ++dropped_;
      continue;
    }
    AdsbReport& r = out.emplace_back();
    r.address = address_;
    r.callsign = callsign_;
    r.pressure_altitude = pressure_altitude_;
    r.emitter_category = emitter_category_;
    r.time_of_applicability = t_k;
    r.time_of_receipt = arrival;
    r.position_ned = measured;
    r.velocity_ned = s.velocity_ned;
    ++received;
  }
  return received;
}

}  // namespace heliguard::dynamics
