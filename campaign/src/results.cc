// The results file: the row field list, reading and repairing, the campaign's identity.
#include <heliguard/campaign/results.h>

#include <heliguard/common/hash.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace heliguard::campaign {
namespace {

using Kind = RowField::Kind;

// Each field's value in a row; the casts are undone by the field's kind.
#define HELIGUARD_FIELD(name, kind, member) \
  RowField { name, kind, [](EncounterRow& r) -> void* { return &(r.member); } }

const std::vector<RowField> kFields = {
    HELIGUARD_FIELD("index", Kind::kIndex, draw.index),
    HELIGUARD_FIELD("seed", Kind::kSeed, draw.seed),
    HELIGUARD_FIELD("a_max_mps2", Kind::kReal, draw.max_acceleration),
    HELIGUARD_FIELD("quad_speed_mps", Kind::kReal, draw.quad_speed),
    HELIGUARD_FIELD("quad_course_deg", Kind::kReal, draw.quad_course),
    HELIGUARD_FIELD("heli_speed_mps", Kind::kReal, draw.helicopter_speed),
    HELIGUARD_FIELD("relative_course_deg", Kind::kReal, draw.relative_course),
    HELIGUARD_FIELD("miss_m", Kind::kReal, draw.miss_distance),
    HELIGUARD_FIELD("cpa_time_s", Kind::kReal, draw.cpa_time),
    HELIGUARD_FIELD("closing_speed_mps", Kind::kReal, draw.closing_speed),
    HELIGUARD_FIELD("latency_s", Kind::kReal, draw.latency),
    HELIGUARD_FIELD("sigma_m", Kind::kReal, draw.position_sigma),
    HELIGUARD_FIELD("wind_mps", Kind::kReal, draw.wind_speed),
    HELIGUARD_FIELD("wcert_s", Kind::kReal, draw.wcert),
    HELIGUARD_FIELD("max_turn_dps", Kind::kReal, draw.max_turn_rate),
    HELIGUARD_FIELD("vertical_miss_m", Kind::kReal, draw.vertical_miss),
    HELIGUARD_FIELD("max_vertical_rate_mps", Kind::kReal, draw.max_vertical_rate),
    HELIGUARD_FIELD("min_separation_m", Kind::kReal, min_separation),
    HELIGUARD_FIELD("min_separation_time_s", Kind::kReal, min_separation_time),
    HELIGUARD_FIELD("violation", Kind::kFlag, violation),
    HELIGUARD_FIELD("min_separation_3d_m", Kind::kReal, min_separation_3d),
    HELIGUARD_FIELD("violation_3d", Kind::kFlag, violation_3d),
    HELIGUARD_FIELD("activations", Kind::kCount, activations),
    HELIGUARD_FIELD("flight_time_s", Kind::kReal, flight_time),
    HELIGUARD_FIELD("baseline_flight_time_s", Kind::kReal, baseline_flight_time),
    HELIGUARD_FIELD("navigation_delay_s", Kind::kReal, navigation_delay),
    HELIGUARD_FIELD("reaction_time_s", Kind::kReal, reaction_time),
    HELIGUARD_FIELD("outside_envelope", Kind::kCount, outside_envelope),
    HELIGUARD_FIELD("nmac", Kind::kFlag, near_mid_air_collision),
    HELIGUARD_FIELD("well_clear_lost", Kind::kFlag, well_clear_lost),
    HELIGUARD_FIELD("unmitigated_nmac", Kind::kCount, unmitigated_near_mid_air_collision),
    HELIGUARD_FIELD("unmitigated_well_clear_lost", Kind::kCount, unmitigated_well_clear_lost),
    HELIGUARD_FIELD("unmitigated_min_separation_m", Kind::kReal, unmitigated_min_separation),
    HELIGUARD_FIELD("activation_error_m", Kind::kReal, activation_error),
    HELIGUARD_FIELD("activation_error_ratio", Kind::kReal, activation_error_ratio),
    HELIGUARD_FIELD("side_flipped", Kind::kFlag, side_flipped),
    HELIGUARD_FIELD("heading_replaced", Kind::kFlag, heading_replaced),
};
#undef HELIGUARD_FIELD

void Append(std::string& out, Kind kind, void* value) {
  char text[64];
  switch (kind) {
    case Kind::kIndex: std::snprintf(text, sizeof text, "%ld", *static_cast<long*>(value)); break;
    case Kind::kSeed: std::snprintf(text, sizeof text, "%" PRIu64, *static_cast<std::uint64_t*>(value)); break;
    case Kind::kReal: std::snprintf(text, sizeof text, "%.6f", *static_cast<double*>(value)); break;
    case Kind::kCount: std::snprintf(text, sizeof text, "%d", *static_cast<int*>(value)); break;
    case Kind::kFlag: std::snprintf(text, sizeof text, "%d", *static_cast<bool*>(value) ? 1 : 0); break;
  }
  out += text;
}

// Reads one field's text into the row; false if it is not a whole value of its kind.
bool Read(const std::string& text, Kind kind, void* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  switch (kind) {
    case Kind::kIndex: *static_cast<long*>(value) = std::strtol(text.c_str(), &end, 10); break;
    case Kind::kSeed: *static_cast<std::uint64_t*>(value) = std::strtoull(text.c_str(), &end, 10); break;
    case Kind::kReal: *static_cast<double*>(value) = std::strtod(text.c_str(), &end); break;
    case Kind::kCount: *static_cast<int*>(value) = static_cast<int>(std::strtol(text.c_str(), &end, 10)); break;
    case Kind::kFlag:
      if (text != "0" && text != "1") return false;
      *static_cast<bool*>(value) = text == "1";
      return true;
  }
  return errno == 0 && end == text.c_str() + text.size();
}

}  // namespace

const std::vector<RowField>& RowFields() { return kFields; }

int RowColumn(std::string_view name) {
  for (std::size_t i = 0; i < kFields.size(); ++i) {
    if (kFields[i].name == name) return static_cast<int>(i) + 1;
  }
  throw std::invalid_argument("RowColumn: no results column '" + std::string(name) + "'");
}

std::string RowHeader() {
  std::string header;
  for (const RowField& f : kFields) {
    if (!header.empty()) header += ',';
    header += f.name;
  }
  return header;
}

std::string FormatRow(const EncounterRow& r) {
  EncounterRow row = r;  // the field list gives mutable access; the copy keeps r const
  std::string text;
  for (const RowField& f : kFields) {
    if (!text.empty()) text += ',';
    Append(text, f.kind, f.at(row));
  }
  return text;
}

std::optional<EncounterRow> ParseRow(const std::string& line) {
  EncounterRow r;
  std::size_t at = 0;
  for (std::size_t i = 0; i < kFields.size(); ++i) {
    const std::size_t comma = i + 1 < kFields.size() ? line.find(',', at) : line.size();
    if (comma == std::string::npos) return std::nullopt;
    if (!Read(line.substr(at, comma - at), kFields[i].kind, kFields[i].at(r))) return std::nullopt;
    at = comma + 1;
  }
  if (r.draw.index < 0) return std::nullopt;
  // Only FormatRow's own text: a row cut inside its last number ("-2.") parses, but is not it.
  if (FormatRow(r) != line) return std::nullopt;
  return r;
}

std::map<long, EncounterRow> ReadResults(const std::filesystem::path& file, bool repair, bool* cut) {
  namespace fs = std::filesystem;
  if (cut) *cut = false;
  std::map<long, EncounterRow> rows;
  if (!fs::exists(file)) return rows;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be read");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t at = 0, line_number = 0, good_end = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    ++line_number;
    const bool complete = end != std::string::npos;
    const std::string line = text.substr(at, (complete ? end : text.size()) - at);
    const std::string where = file.string() + ":" + std::to_string(line_number);
    if (line_number == 1) {
      if (!complete && RowHeader().compare(0, line.size(), line) == 0) {
        // Killed while writing the header: start the file again.
        if (repair) std::ofstream(file, std::ios::trunc | std::ios::binary) << RowHeader() << '\n';
        if (cut) *cut = true;
        break;
      }
      if (!complete || line != RowHeader()) throw std::invalid_argument(where + ": not a campaign result header");
    } else if (const auto row = complete ? ParseRow(line) : std::nullopt) {
      if (!rows.emplace(row->draw.index, *row).second) {
        throw std::invalid_argument(where + ": encounter " + std::to_string(row->draw.index) + " appears twice");
      }
    } else if (complete && end + 1 < text.size()) {
      throw std::invalid_argument(where + ": not a result row");
    } else {
      // The last line, cut off: left out, and its encounter flown again.
      if (repair) fs::resize_file(file, good_end);
      if (cut) *cut = true;
      break;
    }
    if (!complete) break;
    at = end + 1;
    good_end = at;
  }
  return rows;
}

std::string ContentHash(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be read");
  char text[20];
  std::snprintf(text, sizeof text, "%016" PRIx64,
                common::Fnv1a64(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>())));
  return text;
}

std::string CampaignIdentity(const CampaignParams& p, const std::string& model_file, const std::string& wcert_file) {
  // A field added to CampaignParams changes its size: then add it here, and update the size.
  static_assert(sizeof(CampaignParams) == 424, "CampaignParams changed: describe the new field in CampaignIdentity");
  std::ostringstream id;
  id.precision(17);
  // The behaviour version, raised by every change that moves a row (results.h).
  id << "heliguard campaign v9; model " << ModelName(p.model);
  if (p.model == ModelKind::kRotorcraft) id << " (file content " << ContentHash(model_file) << ")";
  id << "; seed " << p.seed << "; ranges";
  const std::pair<const char*, const Range*> ranges[] = {
      {"helicopter_speed", &p.helicopter_speed}, {"relative_course", &p.relative_course},
      {"miss_distance", &p.miss_distance},       {"cpa_time", &p.cpa_time},
      {"quad_speed", &p.quad_speed},             {"latency", &p.latency},
      {"position_sigma", &p.position_sigma},     {"wind_speed", &p.wind_speed},
      {"max_acceleration", &p.max_acceleration}};
  for (const auto& [name, r] : ranges) id << ' ' << name << '=' << r->lo << ',' << r->hi;
  if (p.vertical) id << "; vertical geometry vertical_miss=" << p.vertical_miss.lo << ',' << p.vertical_miss.hi;
  id << "; altitude " << p.altitude << " m; r_min " << p.min_separation << " m; after_cpa " << p.after_cpa
     << " s; margin " << p.margin << " s; latency "
     << (p.latency_mode == safety::LatencyMode::kAddToReactionTime ? "added" : "propagated") << "; "
     << (p.kinematic ? std::string("kinematic") : "wcert table content " + ContentHash(wcert_file))
     << "; inflation max(" << p.inflation << " m, " << p.inflation_sigmas << " sigma); GPS correlation "
     << p.gps_correlation_time << " s; step " << p.step << " s; speed quantum " << p.speed_quantum << " m/s; "
     << (p.compensate_drag ? "drag-compensating maneuver" : "the paper's maneuver")
     << (p.setup ? "; a user's controller set-up" : "") << (p.fly_unmitigated ? "; also flown unmitigated" : "");
  if (p.risk_budget > 0.0) id << "; risk budget " << p.risk_budget;
  if (p.checked_exit) {
    id << "; checked exit, return margin " << safety::SafetyParams{}.return_margin << " m";
  } else {
    id << "; the paper's exit rule";
  }
  id << (p.widen_separation ? "; inflation by widening r" : "; inflation by a disk offset");
  if (p.drag_limited_heading) {
    id << "; eq. 6's heading checked under drag, margin " << safety::SafetyParams{}.heading_margin << " m";
  } else {
    id << "; eq. 6's heading";
  }
  for (const std::shared_ptr<const safety::WcertTable>& t : p.widened_wcert_tables) {
    // The values themselves: a table is known by its content, wherever it was read from.
    const std::string values(reinterpret_cast<const char*>(t->wcert.data()), t->wcert.size() * sizeof(double));
    id << "; widened table r_min " << t->r_min << " content " << std::hex << common::Fnv1a64(values) << std::dec;
  }
  for (const std::shared_ptr<const safety::WcertTable>& t : p.out_of_trim_tables) {
    const std::string values(reinterpret_cast<const char*>(t->wcert.data()), t->wcert.size() * sizeof(double));
    id << "; out-of-trim table " << t->start_acceleration << " m/s^2 content " << std::hex << common::Fnv1a64(values)
       << std::dec;
  }
  if (p.maneuvering) {
    const reach::ManeuveringSetParams& m = p.maneuvering->params();
    id << "; maneuvering set: a_max " << m.max_acceleration << " r_min " << m.min_separation << " turn "
       << m.turn_rate << " accel " << m.along_track_acceleration << " horizon " << m.horizon << " age "
       << m.covered_age << " speeds " << m.speed_step << ',' << m.max_speed << " own " << m.max_own_speed
       << " cells " << m.cell << ',' << m.velocity_cell << " allowance " << m.resolution_allowance << " headings "
       << m.heading_samples;
  }
  id << "; rows " << RowHeader();
  return id.str();
}

void CheckIdentity(const std::filesystem::path& dir, const std::string& identity) {
  namespace fs = std::filesystem;
  const fs::path file = dir / "campaign.json";
  if (fs::exists(file)) {
    std::ifstream in(file);
    const nlohmann::json existing = nlohmann::json::parse(in, nullptr, false);
    const bool ours = existing.is_object() && existing.contains("identity") && existing["identity"].is_string();
    if (!ours || existing["identity"].get<std::string>() != identity) {
      throw std::invalid_argument(file.string() + " describes another campaign:\n  " +
                                  (ours ? existing["identity"].get<std::string>() : std::string("(not a campaign file)")) +
                                  "\nthis one is:\n  " + identity + "\nuse another --out, or the same flags");
    }
    return;
  }
  std::ofstream(file.string() + ".partial") << nlohmann::json{{"identity", identity}}.dump() << '\n';
  fs::rename(file.string() + ".partial", file);
}

}  // namespace heliguard::campaign
