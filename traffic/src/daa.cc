// DAIDALUS .daa files: the header and its units, rows to State, the writer, and the wire format
// (each aircraft named in the file gets a self-assigned address in order of appearance; the
// first row's aircraft is the ownship).
#include <heliguard/traffic/daa.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>

#include "wire_formats.h"

namespace heliguard::traffic::daa {
namespace {

constexpr double kFoot = 0.3048;
constexpr double kKnot = 1852.0 / 3600.0;
constexpr std::size_t kMaxLine = 4096;

enum Field : int { kName, kLat, kLon, kAlt, kTrack, kGroundSpeed, kVerticalSpeed, kTime, kFieldCount, kIgnored = -1 };
enum class Kind { kNone, kAngle, kLength, kSpeed, kTime };

struct Column {
  std::string_view name;
  Kind kind;
};
constexpr std::array<Column, kFieldCount> kColumns = {{{"name", Kind::kNone},
                                                       {"lat", Kind::kAngle},
                                                       {"lon", Kind::kAngle},
                                                       {"alt", Kind::kLength},
                                                       {"trk", Kind::kAngle},
                                                       {"gs", Kind::kSpeed},
                                                       {"vs", Kind::kSpeed},
                                                       {"time", Kind::kTime}}};

struct Unit {
  std::string_view name;
  Kind kind;
  double factor;  // to metres, m/s, seconds, or degrees
};
constexpr std::array<Unit, 19> kUnits = {{{"none", Kind::kNone, 1.0},
                                          {"unitless", Kind::kNone, 1.0},
                                          {"deg", Kind::kAngle, 1.0},
                                          {"rad", Kind::kAngle, 180.0 / std::numbers::pi},
                                          {"ft", Kind::kLength, kFoot},
                                          {"m", Kind::kLength, 1.0},
                                          {"nmi", Kind::kLength, 1852.0},
                                          {"km", Kind::kLength, 1000.0},
                                          {"knot", Kind::kSpeed, kKnot},
                                          {"kn", Kind::kSpeed, kKnot},
                                          {"kts", Kind::kSpeed, kKnot},
                                          {"m/s", Kind::kSpeed, 1.0},
                                          {"fpm", Kind::kSpeed, kFoot / 60.0},
                                          {"ft/min", Kind::kSpeed, kFoot / 60.0},
                                          {"km/h", Kind::kSpeed, 1.0 / 3.6},
                                          {"s", Kind::kTime, 1.0},
                                          {"ms", Kind::kTime, 1e-3},
                                          {"min", Kind::kTime, 60.0},
                                          {"h", Kind::kTime, 3600.0}}};

const char* KindName(Kind k) {
  switch (k) {
    case Kind::kNone: return "none";
    case Kind::kAngle: return "an angle (deg, rad)";
    case Kind::kLength: return "a length (ft, m, nmi, km)";
    case Kind::kSpeed: return "a speed (knot, kn, kts, m/s, fpm, ft/min, km/h)";
    case Kind::kTime: return "a time (s, ms, min, h)";
  }
  return "?";
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Tokens separated by commas, blanks or both (an empty token between two commas is kept, so
// that a row with a field left out has the wrong count).
std::vector<std::string_view> Tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  auto blank = [](char c) { return c == ' ' || c == '\t'; };
  while (i < line.size() && blank(line[i])) ++i;
  if (i == line.size()) return out;
  for (;;) {
    std::size_t end = i;
    while (end < line.size() && line[end] != ',' && !blank(line[end])) ++end;
    out.push_back(line.substr(i, end - i));
    i = end;
    while (i < line.size() && blank(line[i])) ++i;
    if (i == line.size()) break;
    if (line[i] == ',') {
      ++i;
      while (i < line.size() && blank(line[i])) ++i;
      if (i == line.size()) {
        out.push_back({});  // a trailing comma: an empty last field
        break;
      }
    }
  }
  return out;
}

std::string_view StripBrackets(std::string_view unit) {
  if (unit.size() >= 2 && unit.front() == '[' && unit.back() == ']') return unit.substr(1, unit.size() - 2);
  return unit;
}

}  // namespace

void Reader::Feed(std::span<const std::uint8_t> bytes) {
  Feed(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void Reader::Feed(std::string_view text) {
  while (!text.empty()) {
    const std::size_t newline = text.find('\n');
    if (newline == std::string_view::npos) {
      pending_.append(text);
      if (pending_.size() > kMaxLine) {  // not a .daa line: drop it whole when it ends
        pending_.resize(kMaxLine + 1);
      }
      return;
    }
    pending_.append(text.substr(0, newline));
    text.remove_prefix(newline + 1);
    EndLine();
  }
}

void Reader::Finish() {
  if (!pending_.empty()) EndLine();
}

void Reader::EndLine() {
  std::string line;
  line.swap(pending_);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.size() > kMaxLine) {
    skipped_.Add(SkipReason::kBadSyntax);
  } else {
    Line(line);
  }
}

std::vector<State> Reader::TakeStates() {
  std::vector<State> out;
  out.swap(states_);
  return out;
}

void Reader::Line(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t");
  if (first == std::string_view::npos || line[first] == '#') return;  // blank or a comment
  if (!header_done_) {
    if (names_line_.empty()) {
      names_line_.assign(line);
    } else {
      Header(names_line_, line);
      header_done_ = true;
    }
    return;
  }
  Row(line);
}

void Reader::Header(std::string_view names_line, std::string_view units_line) {
  const std::vector<std::string_view> names = Tokens(names_line), units = Tokens(units_line);
  if (names.size() != units.size()) {
    header_error_ = "the header names " + std::to_string(names.size()) + " columns and its units line gives " +
                    std::to_string(units.size()) + " units";
    return;
  }
  field_of_column_.assign(names.size(), kIgnored);
  factor_.assign(names.size(), 1.0);
  std::array<bool, kFieldCount> seen{};
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string name = Lower(names[c]);
    if (name == "sx" || name == "sy" || name == "sz") {
      header_error_ = "the Euclidean form (sx, sy, sz) is not read: give lat, lon and alt";
      return;
    }
    for (int f = 0; f < kFieldCount; ++f) {
      if (name != kColumns[static_cast<std::size_t>(f)].name) continue;
      if (seen[static_cast<std::size_t>(f)]) {
        header_error_ = "column '" + std::string(names[c]) + "' is named twice";
        return;
      }
      seen[static_cast<std::size_t>(f)] = true;
      field_of_column_[c] = f;
    }
    if (field_of_column_[c] == kIgnored) continue;
    const Kind want = kColumns[static_cast<std::size_t>(field_of_column_[c])].kind;
    const std::string unit = Lower(StripBrackets(units[c]));
    const auto u = std::find_if(kUnits.begin(), kUnits.end(), [&unit](const Unit& k) { return k.name == unit; });
    if (u == kUnits.end() || u->kind != want) {
      header_error_ = "column '" + std::string(names[c]) + "' has unit '" + std::string(units[c]) + "', not " +
                      KindName(want);
      return;
    }
    factor_[c] = u->factor;
  }
  for (int f = 0; f < kFieldCount; ++f) {
    if (!seen[static_cast<std::size_t>(f)]) {
      header_error_ = "required column '" + std::string(kColumns[static_cast<std::size_t>(f)].name) +
                      "' is missing (NAME, lat, lon, alt, trk, gs, vs and time are required)";
      return;
    }
  }
}

void Reader::Row(std::string_view line) {
  ++decoded_;
  const std::vector<std::string_view> fields = Tokens(line);
  if (!header_error_.empty() || fields.size() != field_of_column_.size()) {
    skipped_.Add(SkipReason::kBadSyntax);
    return;
  }
  State s;
  std::array<double, kFieldCount> value{};
  for (std::size_t c = 0; c < fields.size(); ++c) {
    const int f = field_of_column_[c];
    if (f == kIgnored) continue;
    if (f == kName) {
      if (fields[c].empty()) {
        skipped_.Add(SkipReason::kBadSyntax);
        return;
      }
      s.name.assign(fields[c]);
      continue;
    }
    std::string_view text = fields[c];
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
      skipped_.Add(SkipReason::kBadSyntax);
      return;
    }
    if (!std::isfinite(v)) {
      skipped_.Add(SkipReason::kNonFinite);
      return;
    }
    value[static_cast<std::size_t>(f)] = v * factor_[c];
  }
  s.lat = value[kLat];
  s.lon = value[kLon];
  s.alt = value[kAlt];
  s.track = value[kTrack];
  s.ground_speed = value[kGroundSpeed];
  s.vertical_speed = value[kVerticalSpeed];
  s.time = value[kTime];
  if (!(std::isfinite(s.lat) && std::isfinite(s.lon) && std::isfinite(s.alt) && std::isfinite(s.ground_speed) &&
        std::isfinite(s.vertical_speed) && std::isfinite(s.time) && std::isfinite(s.track))) {
    skipped_.Add(SkipReason::kNonFinite);  // finite in its unit, not once scaled
    return;
  }
  if (std::abs(s.lat) > 90.0 || std::abs(s.lon) > 180.0 || s.ground_speed < 0.0) {
    skipped_.Add(SkipReason::kOutOfRange);
    return;
  }
  if (ownship_.empty()) ownship_ = s.name;
  states_.push_back(std::move(s));
}

std::string HeaderLines() {
  return "NAME lat lon alt trk gs vs time\n[none] [deg] [deg] [ft] [deg] [knot] [fpm] [s]\n";
}

std::string FormatRow(const State& s) {
  if (s.name.empty() || s.name.find_first_of(", \t#") != std::string::npos) {
    throw std::invalid_argument("daa::FormatRow: the name '" + s.name + "' is empty or holds a comma, a blank or a '#'");
  }
  // + 0.0: a negative zero is written as 0.
  const double values[] = {s.lat + 0.0,         s.lon + 0.0,  s.alt / kFoot + 0.0, s.track + 0.0, s.ground_speed / kKnot + 0.0,
                           s.vertical_speed / (kFoot / 60.0) + 0.0, s.time + 0.0};
  for (double v : values) {
    if (!(std::abs(v) <= 1e15)) {
      throw std::invalid_argument("daa::FormatRow: " + s.name + "'s values must be finite and within 1e15 in their units");
    }
  }
  char text[320];  // seven numbers of at most 16 digits, 9 decimals and a sign
  std::snprintf(text, sizeof text, ", %.9f, %.9f, %.4f, %.6f, %.6f, %.4f, %.6f", values[0], values[1], values[2], values[3],
                values[4], values[5], values[6]);
  return s.name + text;
}

}  // namespace heliguard::traffic::daa

namespace heliguard::traffic {
namespace {

// Rows to records: each name gets a self-assigned address (1, 2, ... in order of appearance),
// and the first row's aircraft is the ownship.
class DaaDecoder final : public StreamDecoder {
 public:
  void Feed(std::span<const std::uint8_t> bytes) override { reader_.Feed(bytes); }
  void Finish() override { reader_.Finish(); }
  void TakeRecords(std::vector<TrafficRecord>& out) override {
    for (const daa::State& s : reader_.TakeStates()) {
      auto [it, added] = addresses_.try_emplace(s.name, static_cast<std::uint32_t>(addresses_.size() + 1));
      (void)added;
      TrafficRecord r;
      r.time_s = s.time;
      r.address = it->second;
      r.self_assigned = true;
      r.callsign = s.name;
      r.latitude_deg = s.lat;
      r.longitude_deg = s.lon;
      r.altitude_m = s.alt;
      r.ground_speed_mps = s.ground_speed;
      r.track_deg = s.track;
      r.vertical_rate_mps = s.vertical_speed;
      r.ownship = s.name == reader_.ownship();
      out.push_back(r);
    }
  }
  long decoded() const override { return reader_.decoded(); }
  SkipCounts skipped() const override { return reader_.skipped(); }
  std::string header_error() const override { return reader_.header_error(); }

 private:
  daa::Reader reader_;
  std::map<std::string, std::uint32_t> addresses_;
};

// Each record as a row, named by its callsign (else its address in hexadecimal), in the records'
// order. The file's first aircraft is its ownship: with an ownship among the records, its record
// must come first; without one, the first record's aircraft reads back as the ownship.
class DaaEncoder final : public StreamEncoder {
 public:
  void Begin(std::vector<std::uint8_t>& out) override {
    const std::string header = daa::HeaderLines();
    out.insert(out.end(), header.begin(), header.end());
  }
  void Append(const TrafficRecord& r, std::vector<std::uint8_t>& out) override {
    if (!r.altitude_m) throw std::invalid_argument("daa: a record without an altitude cannot be written");
    if (first_) {
      first_ = false;
      first_is_ownship_ = r.ownship;
    } else if (r.ownship && !first_is_ownship_) {
      throw std::invalid_argument("daa: the ownship's record must come first (a .daa file names its ownship first)");
    }
    daa::State s;
    if (r.callsign.empty()) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "%06X", static_cast<unsigned>(r.address));
      s.name = hex;
    } else {
      s.name = r.callsign;
    }
    s.time = *r.time_s;
    s.lat = r.latitude_deg;
    s.lon = r.longitude_deg;
    s.alt = *r.altitude_m;
    s.track = r.track_deg.value_or(0.0);
    s.ground_speed = r.ground_speed_mps.value_or(0.0);
    s.vertical_speed = r.vertical_rate_mps.value_or(0.0);
    const std::string row = daa::FormatRow(s) + "\n";
    out.insert(out.end(), row.begin(), row.end());
  }

 private:
  bool first_ = true, first_is_ownship_ = false;
};

// A .daa stream: comments, then a complete names line and units line the reader accepts (its
// whole lines are read; a last line cut off by the head's end is not).
bool LooksLikeDaa(std::span<const std::uint8_t> head) {
  const std::string_view text(reinterpret_cast<const char*>(head.data()), head.size());
  const std::size_t last_newline = text.rfind('\n');
  if (last_newline == std::string_view::npos) return false;
  daa::Reader reader;
  reader.Feed(text.substr(0, last_newline + 1));
  return reader.header_read() && reader.header_error().empty();
}

}  // namespace

WireFormat DaaFormat() {
  return {"daa", {".daa"}, [] { return std::make_unique<DaaDecoder>(); }, [] { return std::make_unique<DaaEncoder>(); },
          LooksLikeDaa};
}

}  // namespace heliguard::traffic
