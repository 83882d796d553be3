// DAIDALUS encounter files (.daa, NASA's DAIDALUS "Scenarios/*.daa"): a line of column names, a
// line of their units, then one row per aircraft per time, the ownship's name first.
#pragma once

#include <heliguard/traffic/record.h>
#include <heliguard/traffic/skip.h>

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace heliguard::traffic::daa {

/// One row, in SI units and degrees.
struct State {
  std::string name;            ///< the aircraft's name (NAME column); the ownship's is the first row's
  double time = 0.0;           ///< s
  double lat = 0.0, lon = 0.0; ///< deg, WGS-84
  double alt = 0.0;            ///< m
  double track = 0.0;          ///< deg clockwise from true north
  double ground_speed = 0.0;   ///< m/s, >= 0
  double vertical_speed = 0.0; ///< m/s, positive up
};

/// Streaming reader. Lines starting with '#' and blank lines are skipped anywhere. The first
/// other line names the columns, the next gives their units, each token with or without square
/// brackets; tokens are separated by commas, blanks or both, and so are a row's fields. The
/// columns NAME, lat, lon, alt, trk, gs, vs and time (any case) are required, others are ignored;
/// their units must be of the right kind: angles deg or rad; lengths ft, m, nmi or km; speeds
/// knot (kn, kts), m/s, fpm (ft/min), km/h; times s, ms, min or h. The file's Euclidean form (sx,
/// sy, sz) is not read. A header that cannot be used is header_error(), and then every row is
/// skipped as bad_syntax. A row is skipped, and counted, with the wrong number of fields or a
/// number that does not parse (bad_syntax), a NaN or infinity (non_finite), or a latitude,
/// longitude or ground speed out of range (out_of_range). Lines end in LF or CRLF.
class Reader {
 public:
  void Feed(std::span<const std::uint8_t> bytes);
  void Feed(std::string_view text);
  /// Ends the input: a last line without a newline is read.
  void Finish();
  std::vector<State> TakeStates();
  const SkipCounts& skipped() const { return skipped_; }
  long decoded() const { return decoded_; }
  /// Why the header cannot be used (a required column missing, a unit unknown or of the wrong
  /// kind, more units than columns or fewer), or empty.
  const std::string& header_error() const { return header_error_; }
  /// Whether both header lines have been read (usable or not: see header_error()).
  bool header_read() const { return header_done_; }
  /// The ownship's name: the first row's; empty before it.
  const std::string& ownship() const { return ownship_; }

 private:
  // Ends the pending line: its CR dropped, too long a line skipped, else Line().
  void EndLine();
  void Line(std::string_view line);
  void Header(std::string_view names, std::string_view units);
  void Row(std::string_view line);

  std::string pending_;       // a line not yet ended
  std::string names_line_;    // the column names, until the units line comes
  bool header_done_ = false;
  std::string header_error_;
  // Per column: which field it is (kIgnored for others) and its unit's factor to SI.
  std::vector<int> field_of_column_;
  std::vector<double> factor_;
  std::string ownship_;
  std::vector<State> states_;
  SkipCounts skipped_;
  long decoded_ = 0;
};

/// The two header lines the writer uses (names, then units: deg, ft, knot, fpm, s), each ending
/// in a newline.
std::string HeaderLines();
/// One row in HeaderLines()' columns and units, without a newline: latitude and longitude to
/// 1e-9 deg, altitude to 1e-4 ft, speeds to 1e-6 knot and 1e-4 fpm, time to 1e-6 s. Throws
/// std::invalid_argument for a name that is empty or holds a comma, a blank or a '#', and for a
/// value that is not finite or beyond 1e15 in its unit.
std::string FormatRow(const State& s);

}  // namespace heliguard::traffic::daa
