// The ADS-B link: reports produced at a rate, delivered after a latency, possibly dropped.
#pragma once

#include <heliguard/dynamics/intruder.h>
#include <heliguard/dynamics/random.h>
#include <heliguard/dynamics/sensors.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace heliguard::dynamics {

/// ADS-B emitter categories in the numbering DO-260B, GDL90 and MAVLink's ADSB_EMITTER_TYPE
/// share: 0 no information, 1 light, 2 small, 3 large, 4 high vortex large, 5 heavy, 6 highly
/// maneuverable, 7 rotorcraft, 9 glider, 10 lighter than air, 11 parachutist, 12 ultralight,
/// 14 unmanned, 15 space vehicle, 17 to 21 surface vehicles and obstacles.
inline constexpr std::uint8_t kEmitterNoInformation = 0;
inline constexpr std::uint8_t kEmitterRotorcraft = 7;

/// One traffic report as the receiver sees it.
struct AdsbReport {
  std::uint32_t address = 0;          ///< 24-bit ICAO address
  std::array<char, 9> callsign{};     ///< up to 8 characters, NUL-terminated
  double time_of_applicability = 0.0;  ///< s, when the position was true
  double time_of_receipt = 0.0;       ///< s, when the receiver got it
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();  ///< m, with the GPS error
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();  ///< m/s, as broadcast
  /// The altitude (position_ned's z) is barometric (pressure altitude on the standard setting,
  /// as GDL90 and many ADS-B reports carry it), not a geometric height like the ownship's GNSS.
  bool pressure_altitude = false;
  std::uint8_t emitter_category = kEmitterNoInformation;  ///< what kind of aircraft it is (kEmitter...)

  /// Age of the report at its receipt, s.
  double latency() const { return time_of_receipt - time_of_applicability; }
};

/// Link parameters. Defaults: 2 Hz reports, the paper's 2 s worst-case ADS-B latency, no drops,
/// 5 m horizontal GPS error on the broadcast position.
struct AdsbLinkParams {
  double report_rate = 2.0;        ///< Hz, > 0
  double latency = 2.0;            ///< s, >= 0 (0 is an ideal link)
  double drop_probability = 0.0;   ///< in [0, 1]
  double position_sigma = 5.0;     ///< horizontal GPS error of the transmitter, m, >= 0
  double first_report_time = 0.0;  ///< s, time of applicability of report 0
  std::uint64_t seed = 1;          ///< drops and position noise

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// Identity broadcast with each report.
struct AdsbIdentity {
  std::uint32_t address = 0;      ///< ICAO address, <= 0xFFFFFF
  std::string_view callsign = "";  ///< at most 8 characters
  bool pressure_altitude = false;  ///< the reports' altitudes are barometric (AdsbReport::pressure_altitude)
  std::uint8_t emitter_category = kEmitterNoInformation;  ///< AdsbReport::emitter_category
};

/// Transmitter, channel and receiver in one: report k has time of applicability
/// t_k = first_report_time + k / report_rate, carries the intruder's state at t_k (position with
/// the GPS error), and arrives at t_k + latency unless dropped. Reports are drawn in order of k
/// from one seeded stream, so a run is reproducible however Poll() is called. Where the
/// intruder's motion is unknown at t_k (outside a recorded track) no report is sent.
class AdsbLink {
 public:
  /// Throws std::invalid_argument for invalid parameters or identity.
  AdsbLink(const AdsbLinkParams& params, const AdsbIdentity& identity);

  /// Appends to `out` every report received in (previous poll time, t] and returns how many.
  /// `t` must not decrease between calls (std::invalid_argument otherwise). Allocation-free
  /// when `out` has capacity.
  int Poll(double t, const Intruder& truth, std::vector<AdsbReport>& out);

  long sent() const { return sent_; }        ///< reports transmitted so far
  long dropped() const { return dropped_; }  ///< of those, lost on the link
  const AdsbLinkParams& params() const { return params_; }

 private:
  AdsbLinkParams params_;
  std::uint32_t address_;
  std::array<char, 9> callsign_{};
  bool pressure_altitude_ = false;
  std::uint8_t emitter_category_ = kEmitterNoInformation;
  GaussianNoise drops_;
  GpsSensor gps_;
  long next_report_ = 0;
  double last_poll_ = -1e300;
  long sent_ = 0;
  long dropped_ = 0;
};

}  // namespace heliguard::dynamics
