// OpenSky state-vector CSV: header by name, rows to StateVector, and the writer for round trips.
#include <heliguard/traffic/opensky.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "callsign.h"

namespace heliguard::traffic::opensky {
namespace {

constexpr std::size_t kNone = static_cast<std::size_t>(-1);
constexpr std::size_t kMaxLine = 4096;  // a state vector is ~150 characters

constexpr std::array<std::string_view, 12> kNames = {
    "time", "icao24", "lat", "lon", "velocity", "heading", "vertrate", "callsign", "onground", "baroaltitude",
    "geoaltitude", "lastposupdate"};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Splits at commas outside double quotes; false if a quote is left open.
bool Split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') quoted = !quoted;  // "" inside quotes toggles twice
    if (line[i] == ',' && !quoted) {
      out.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
  out.push_back(line.substr(start));
  return !quoted;
}

// A field without its quotes ("" as "); false if quoted text is followed by anything.
bool Unquote(std::string_view field, std::string& out) {
  out.clear();
  field = Trim(field);
  if (field.empty() || field.front() != '"') {
    out.assign(field);
    return true;
  }
  for (std::size_t i = 1; i < field.size(); ++i) {
    if (field[i] != '"') {
      out.push_back(field[i]);
    } else if (i + 1 < field.size() && field[i + 1] == '"') {
      out.push_back('"');
      ++i;
    } else {
      return i + 1 == field.size();
    }
  }
  return false;
}

// Parses an optional number: empty is nullopt; otherwise a reason on failure.
struct Number {
  std::optional<double> value;
  std::optional<SkipReason> error;
};

Number ParseNumber(std::string_view text) {
  text = Trim(text);
  if (text.empty()) return {};
  if (text.front() == '+') {  // from_chars takes no plus sign
    text.remove_prefix(1);
    if (text.empty() || text.front() == '-' || text.front() == '+') return {std::nullopt, SkipReason::kBadSyntax};
  }
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return {std::nullopt, SkipReason::kBadSyntax};
  if (!std::isfinite(v)) return {std::nullopt, SkipReason::kNonFinite};
  return {v, std::nullopt};
}

bool EqualsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const char x = (a[i] >= 'A' && a[i] <= 'Z') ? static_cast<char>(a[i] - 'A' + 'a') : a[i];
    if (x != b[i]) return false;
  }
  return true;
}

}  // namespace

TrafficRecord ToRecord(const StateVector& s) {
  TrafficRecord r;
  r.time_s = (s.lastposupdate && *s.lastposupdate <= s.time) ? *s.lastposupdate : s.time;
  r.address = s.icao24;
  r.callsign = s.callsign;
  r.latitude_deg = s.lat;
  r.longitude_deg = s.lon;
  r.altitude_m = s.geoaltitude ? s.geoaltitude : s.baroaltitude;
  r.pressure_altitude = !s.geoaltitude && s.baroaltitude;
  r.ground_speed_mps = s.velocity;
  r.track_deg = s.heading;
  r.vertical_rate_mps = s.vertrate;
  r.on_ground = s.onground;
  return r;
}

void Reader::Feed(std::string_view text) {
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view piece = text.substr(0, end);  // up to the newline, or all that is left
    if (!discarding_) {
      if (line_.size() + piece.size() > kMaxLine) {
        skipped_.Add(SkipReason::kBadSyntax);
        discarding_ = true;
        line_.clear();
      } else {
        line_.append(piece);
      }
    }
    if (end == std::string_view::npos) break;
    if (!discarding_) Line(line_);
    line_.clear();
    discarding_ = false;
    text.remove_prefix(end + 1);
  }
}

void Reader::Feed(std::span<const std::uint8_t> bytes) {
  Feed(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void Reader::Finish() {
  if (!discarding_ && !line_.empty()) Line(line_);
  line_.clear();
  discarding_ = false;
}

void Reader::Line(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (Trim(line).empty()) return;
  if (!have_header_) {
    Header(line);
  } else {
    Row(line);
  }
}

void Reader::Header(std::string_view line) {
  have_header_ = true;
  index_.fill(kNone);
  if (!Split(line, split_)) {
    header_error_ = "the header line has an unclosed quote";
    return;
  }
  fields_ = split_.size();
  for (std::size_t f = 0; f < split_.size(); ++f) {
    if (!Unquote(split_[f], unquoted_)) {
      header_error_ = "header field " + std::to_string(f + 1) + " is badly quoted";
      return;
    }
    for (std::size_t c = 0; c < kNames.size(); ++c) {
      if (unquoted_ != kNames[c]) continue;
      if (index_[c] != kNone) {
        header_error_ = "the header names column '" + std::string(kNames[c]) + "' twice";
        return;
      }
      index_[c] = f;
    }
  }
  for (Column c : {kTime, kIcao24, kLat, kLon}) {
    if (index_[c] == kNone) {
      header_error_ = "the header has no '" + std::string(kNames[c]) + "' column (it needs time, icao24, lat, lon)";
      return;
    }
  }
}

void Reader::Row(std::string_view line) {
  if (!header_error_.empty() || !Split(line, split_) || split_.size() != fields_) {
    skipped_.Add(SkipReason::kBadSyntax);
    return;
  }
  StateVector s;
  std::optional<SkipReason> error;
  auto number = [&](Column c) -> std::optional<double> {
    if (index_[c] == kNone) return std::nullopt;
    if (!Unquote(split_[index_[c]], unquoted_)) {
      error = error ? error : SkipReason::kBadSyntax;
      return std::nullopt;
    }
    const Number n = ParseNumber(unquoted_);
    if (n.error && !error) error = n.error;
    return n.value;
  };
  auto in = [&error](const std::optional<double>& v, double lo, double hi) {
    if (v && !(*v >= lo && *v <= hi) && !error) error = SkipReason::kOutOfRange;
  };
  const std::optional<double> time = number(kTime);
  const std::optional<double> lat = number(kLat), lon = number(kLon);
  s.velocity = number(kVelocity);
  s.heading = number(kHeading);
  s.vertrate = number(kVertrate);
  s.baroaltitude = number(kBaroaltitude);
  s.geoaltitude = number(kGeoaltitude);
  s.lastposupdate = number(kLastposupdate);
  in(time, 0.0, 1e11);
  in(lat, -90.0, 90.0);
  in(lon, -180.0, 180.0);
  in(s.velocity, 0.0, 1500.0);
  in(s.heading, 0.0, 360.0);
  in(s.vertrate, -500.0, 500.0);
  in(s.baroaltitude, -1e5, 1e5);
  in(s.geoaltitude, -1e5, 1e5);
  in(s.lastposupdate, 0.0, 1e11);
  if (!error && !time) error = SkipReason::kBadSyntax;  // a row needs its time
  // icao24: one to six hexadecimal digits.
  if (!error) {
    if (!Unquote(split_[index_[kIcao24]], unquoted_)) {
      error = SkipReason::kBadSyntax;
    } else {
      const std::string_view hex = Trim(unquoted_);
      std::uint32_t address = 0;
      const auto [end, ec] = std::from_chars(hex.data(), hex.data() + hex.size(), address, 16);
      if (hex.empty() || ec != std::errc() || end != hex.data() + hex.size() || hex.front() == '-' ||
          hex.front() == '+') {
        error = SkipReason::kBadSyntax;
      } else if (hex.size() > 6 || address > 0xFFFFFF) {
        error = SkipReason::kOutOfRange;
      }
      s.icao24 = address;
    }
  }
  if (!error && index_[kOnground] != kNone) {
    if (!Unquote(split_[index_[kOnground]], unquoted_)) {
      error = SkipReason::kBadSyntax;
    } else {
      const std::string_view v = Trim(unquoted_);
      if (EqualsNoCase(v, "true") || v == "1") {
        s.onground = true;
      } else if (!(v.empty() || EqualsNoCase(v, "false") || v == "0")) {
        error = SkipReason::kBadSyntax;
      }
    }
  }
  if (!error && index_[kCallsign] != kNone) {
    if (!Unquote(split_[index_[kCallsign]], unquoted_)) {
      error = SkipReason::kBadSyntax;
    } else {
      s.callsign = internal::CleanCallsign(unquoted_);
    }
  }
  if (!error && (!lat || !lon)) error = SkipReason::kNoPosition;
  if (error) {
    skipped_.Add(*error);
    return;
  }
  s.time = *time;
  s.lat = *lat;
  s.lon = *lon;
  states_.push_back(std::move(s));
  ++decoded_;
}

std::vector<StateVector> Reader::TakeStates() { return std::exchange(states_, {}); }

std::string HeaderLine() {
  return "time,icao24,lat,lon,velocity,heading,vertrate,callsign,onground,alert,spi,squawk,baroaltitude,"
         "geoaltitude,lastposupdate,lastcontact";
}

std::string FormatRow(const StateVector& s) {
  if (s.callsign.find_first_of(",\"\r\n") != std::string::npos) {
    throw std::invalid_argument("opensky::FormatRow: callsign '" + s.callsign + "' has a comma, quote or newline");
  }
  auto num = [](const std::optional<double>& v) {
    if (!v) return std::string();
    char text[32];  // the shortest text that reads back as the same double
    const auto end = std::to_chars(text, text + sizeof text, *v).ptr;
    return std::string(text, end);
  };
  char icao[8];
  std::snprintf(icao, sizeof icao, "%06x", s.icao24 & 0xFFFFFFu);
  return num(s.time) + "," + icao + "," + num(s.lat) + "," + num(s.lon) + "," + num(s.velocity) + "," +
         num(s.heading) + "," + num(s.vertrate) + "," + s.callsign + "," + (s.onground ? "True" : "False") +
         ",False,False,," + num(s.baroaltitude) + "," + num(s.geoaltitude) + "," + num(s.lastposupdate) + "," +
         num(s.time);
}

}  // namespace heliguard::traffic::opensky
