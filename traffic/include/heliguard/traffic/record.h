// One traffic report in common units, whatever wire format it came in.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace heliguard::traffic {

/// A wire format, by the name it is registered under (wire_format.h): the shipped ones are
/// the constants below; a program may register more. Compared by name.
class Format {
 public:
  static const Format kGdl90, kMavlink, kOpenSky, kDaa;
  /// `name` must outlive the Format (a literal, or a registered format's name).
  constexpr explicit Format(std::string_view name) : name_(name) {}
  constexpr std::string_view name() const { return name_; }
  friend constexpr bool operator==(const Format& a, const Format& b) { return a.name_ == b.name_; }

 private:
  std::string_view name_;
};
inline constexpr Format Format::kGdl90{"gdl90"};
inline constexpr Format Format::kMavlink{"mavlink"};
inline constexpr Format Format::kOpenSky{"opensky"};
inline constexpr Format Format::kDaa{"daa"};

/// The format's name, NUL-terminated ("gdl90", "mavlink", "opensky", "daa", or a registered one's).
const char* FormatName(Format f);
/// The registered format of that name; throws std::invalid_argument naming the text and the
/// choices.
Format ParseFormat(const std::string& name);

/// A decoded position report of one aircraft, SI units and degrees. Optional fields are empty
/// where the format has no value or flags it invalid.
struct TrafficRecord {
  /// Time of the report, s. GDL90: UTC seconds since 0000Z of the first day of the stream (from
  /// the last Heartbeat, 1 s resolution); MAVLink telemetry log: UNIX time; OpenSky: UNIX time.
  /// Empty where the stream carries no clock (a raw MAVLink stream, GDL90 before a Heartbeat).
  std::optional<double> time_s;
  std::uint32_t address = 0;  ///< 24-bit ICAO address
  std::string callsign;       ///< trailing spaces and NULs removed
  double latitude_deg = 0.0;  ///< WGS-84, [-90, 90]
  double longitude_deg = 0.0; ///< WGS-84, [-180, 180]
  /// Altitude, m, as the format gives it: GDL90 pressure altitude; MAVLink altitude (pressure
  /// or geometric, as its altitude_type says); OpenSky geometric altitude, else barometric. No
  /// QNH or geoid correction is applied (none of the formats carries what it would need).
  std::optional<double> altitude_m;
  /// altitude_m is barometric (pressure altitude): GDL90's always, MAVLink's with altitude_type
  /// 0, OpenSky's when it has no geometric altitude; else geometric (a WGS-84 height).
  bool pressure_altitude = false;
  std::optional<double> ground_speed_mps;   ///< horizontal speed, m/s
  std::optional<double> track_deg;          ///< course over ground, deg clockwise from true north
  std::optional<double> vertical_rate_mps;  ///< positive up, m/s
  bool on_ground = false;
  bool ownship = false;  ///< GDL90 Ownship Report: the receiver's own aircraft, not traffic
  /// The address is not an ICAO one (GDL90 address types 1, self-assigned, and 3, TIS-B track
  /// file): it names another aircraft than the ICAO address with the same 24 bits.
  bool self_assigned = false;
  /// ADS-B emitter category (dynamics::kEmitter...: 7 rotorcraft), 0 where the format has none:
  /// GDL90's and MAVLink's; OpenSky's REST states and .daa files carry none here.
  std::uint8_t emitter_category = 0;
};

}  // namespace heliguard::traffic
