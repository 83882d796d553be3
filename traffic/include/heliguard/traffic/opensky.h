// OpenSky Network state vectors, as its historical CSV files publish them.
#pragma once

#include <heliguard/traffic/record.h>
#include <heliguard/traffic/skip.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace heliguard::traffic::opensky {

/// One row. Units as OpenSky publishes them: s (UNIX), degrees, m/s, metres.
struct StateVector {
  double time = 0.0;  ///< s, when the state vector was valid
  std::uint32_t icao24 = 0;
  double lat = 0.0, lon = 0.0;  ///< deg; rows without a position are skipped (no_position)
  std::optional<double> velocity;       ///< ground speed, m/s
  std::optional<double> heading;        ///< track, deg clockwise from north
  std::optional<double> vertrate;       ///< m/s, positive up
  std::string callsign;
  bool onground = false;
  std::optional<double> baroaltitude;   ///< m
  std::optional<double> geoaltitude;    ///< m
  std::optional<double> lastposupdate;  ///< s, when the position was last updated
};

/// In common units. The time is lastposupdate where given (OpenSky repeats the last known
/// position in later rows; its own time is when it was received), else time; the altitude is
/// geoaltitude, else baroaltitude.
TrafficRecord ToRecord(const StateVector& s);
/// Always true: the Reader skips rows without a position.
inline bool HasPosition(const StateVector&) { return true; }

/// Streaming CSV reader. The first non-empty line is the header; columns are found by name
/// (time, icao24, lat, lon are required; velocity, heading, vertrate, callsign, onground,
/// baroaltitude, geoaltitude, lastposupdate are used when present; any other is ignored).
/// Fields may be double-quoted. A row is skipped, and counted, when it has the wrong number of
/// fields or a number that does not parse (bad_syntax), a NaN or infinity (non_finite), a value
/// out of range (out_of_range), or an empty lat or lon (no_position). Lines end in LF or CRLF.
class Reader {
 public:
  void Feed(std::span<const std::uint8_t> bytes);
  void Feed(std::string_view text);
  /// Ends the input: a last line without a newline is read.
  void Finish();
  std::vector<StateVector> TakeStates();
  const SkipCounts& skipped() const { return skipped_; }
  long decoded() const { return decoded_; }
  /// Why the header cannot be used (a required column missing, a name repeated), or empty.
  /// With a bad header every row is skipped as bad_syntax.
  const std::string& header_error() const { return header_error_; }

 private:
  enum Column : std::size_t {
    kTime, kIcao24, kLat, kLon, kVelocity, kHeading, kVertrate, kCallsign, kOnground, kBaroaltitude, kGeoaltitude,
    kLastposupdate, kColumns
  };
  void Line(std::string_view line);
  void Header(std::string_view line);
  void Row(std::string_view line);

  std::string line_;
  bool discarding_ = false;  // in a line too long to be a state vector
  bool have_header_ = false;
  std::string header_error_;
  std::size_t fields_ = 0;                      // columns in the header
  std::array<std::size_t, kColumns> index_{};   // field index of each column, or npos
  std::vector<std::string_view> split_;         // scratch
  std::string unquoted_;                        // scratch
  std::vector<StateVector> states_;
  SkipCounts skipped_;
  long decoded_ = 0;
};

/// The header line OpenSky's historical files use (with its columns not read here).
std::string HeaderLine();
/// One row under HeaderLine(); "" for an empty optional. Throws std::invalid_argument for a
/// callsign with a comma, quote or newline.
std::string FormatRow(const StateVector& s);

}  // namespace heliguard::traffic::opensky
