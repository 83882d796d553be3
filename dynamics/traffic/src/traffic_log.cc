// Decoding whole files and building recorded tracks from them.
#include <heliguard/traffic/traffic_log.h>

#include <heliguard/traffic/gdl90.h>
#include <heliguard/traffic/mavlink.h>
#include <heliguard/traffic/opensky.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

namespace heliguard::traffic {
namespace {

// Runs a decoder over the whole stream and keeps what it decoded (`take` is its Take...()),
// counting reports without a valid position as no_position.
template <typename Decoder, typename Take>
void Drain(TrafficLog& log, Decoder& d, std::span<const std::uint8_t> bytes, Take take) {
  d.Feed(bytes);
  d.Finish();
  const auto messages = (d.*take)();
  log.records.reserve(log.records.size() + messages.size());
  for (const auto& m : messages) {
    if (!HasPosition(m)) {
      log.skipped.Add(SkipReason::kNoPosition);
      continue;
    }
    log.records.push_back(ToRecord(m));
  }
  log.decoded = d.decoded();
  log.skipped += d.skipped();
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  // `suffix` is lower case; `s` may be in any case.
  return s.size() >= suffix.size() && std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(), [](char low, char c) {
           return low == (c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c);
         });
}

}  // namespace

TrafficLog DecodeTraffic(std::span<const std::uint8_t> bytes, Format format) {
  TrafficLog log;
  log.format = format;
  log.bytes = static_cast<long>(bytes.size());
  switch (format) {
    case Format::kGdl90: {
      gdl90::Decoder d;
      Drain(log, d, bytes, &gdl90::Decoder::TakeTraffic);
      break;
    }
    case Format::kMavlink: {
      mavlink::Decoder d;
      Drain(log, d, bytes, &mavlink::Decoder::TakeVehicles);
      break;
    }
    case Format::kOpenSky: {
      opensky::Reader r;
      Drain(log, r, bytes, &opensky::Reader::TakeStates);
      log.header_error = r.header_error();
      break;
    }
  }
  return log;
}

namespace {

// What an encoder carries from one record to the next.
struct EncoderState {
  std::optional<double> second;  // GDL90: the whole second of the last Heartbeat
  std::uint8_t sequence = 0;     // MAVLink
};

void EncodeGdl90(const TrafficRecord& r, EncoderState& state, std::vector<std::uint8_t>& out) {
  auto append = [&out](const std::vector<std::uint8_t>& message) {
    const std::vector<std::uint8_t> f = gdl90::Frame(message);
    out.insert(out.end(), f.begin(), f.end());
  };
  const double s = std::floor(*r.time_s);
  if (!state.second || s != *state.second) {
    gdl90::Heartbeat h;
    h.status1 = 0x81;  // GPS position valid, initialised
    h.status2 = 0x01;  // UTC OK
    h.timestamp_s = static_cast<std::uint32_t>(std::fmod(std::fmod(s, 86400.0) + 86400.0, 86400.0));
    append(gdl90::EncodeHeartbeat(h));
    state.second = s;
  }
  gdl90::TrafficReport g;
  g.ownship = r.ownship;
  g.address_type = r.self_assigned ? 1 : 0;
  g.address = r.address;
  g.latitude_deg = r.latitude_deg;
  g.longitude_deg = r.longitude_deg;
  if (r.altitude_m) g.pressure_altitude_ft = *r.altitude_m / 0.3048;
  g.misc = static_cast<std::uint8_t>((r.on_ground ? 0 : 0x08) | (r.track_deg ? 0x01 : 0x00));
  g.nic = 8;
  g.nacp = 8;
  if (r.ground_speed_mps) g.horizontal_velocity_kt = *r.ground_speed_mps * 3600.0 / 1852.0;
  if (r.vertical_rate_mps) g.vertical_velocity_fpm = *r.vertical_rate_mps * 60.0 / 0.3048;
  g.track_deg = r.track_deg.value_or(0.0);
  g.callsign = r.callsign;
  append(gdl90::EncodeTraffic(g));
}

std::int32_t Scaled(double value, double scale, const char* field) {
  const double v = std::round(value * scale);
  if (!(v >= -2147483648.0 && v <= 2147483647.0)) throw std::invalid_argument(std::string(field) + " does not fit");
  return static_cast<std::int32_t>(v);
}

void EncodeMavlink(const TrafficRecord& r, EncoderState& state, std::vector<std::uint8_t>& out) {
  if (!(*r.time_s >= 946684800.0 && *r.time_s < 4102444800.0)) {
    throw std::invalid_argument("time_s is not a UNIX time in 2000..2099, as a telemetry log needs");
  }
  mavlink::AdsbVehicle v;
  v.icao_address = r.address;
  v.lat_e7 = Scaled(r.latitude_deg, 1e7, "latitude_deg");
  v.lon_e7 = Scaled(r.longitude_deg, 1e7, "longitude_deg");
  v.flags = mavlink::kValidCoords;
  if (r.altitude_m) {
    v.altitude_mm = Scaled(*r.altitude_m, 1e3, "altitude_m");
    v.flags |= mavlink::kValidAltitude;
  }
  if (r.track_deg) {
    if (!(*r.track_deg >= 0.0 && *r.track_deg <= 360.0)) throw std::invalid_argument("track_deg is not in [0, 360]");
    v.heading_cdeg = static_cast<std::uint16_t>(static_cast<int>(std::round(*r.track_deg * 100.0)) % 36000);
    v.flags |= mavlink::kValidHeading;
  }
  if (r.ground_speed_mps) {
    const double cms = std::round(*r.ground_speed_mps * 100.0);
    if (!(cms >= 0.0 && cms <= 65535.0)) throw std::invalid_argument("ground_speed_mps does not fit");
    v.hor_velocity_cms = static_cast<std::uint16_t>(cms);
    v.flags |= mavlink::kValidVelocity;
  }
  if (r.vertical_rate_mps) {
    const double cms = std::round(*r.vertical_rate_mps * 100.0);
    if (!(cms >= -32768.0 && cms <= 32767.0)) throw std::invalid_argument("vertical_rate_mps does not fit");
    v.ver_velocity_cms = static_cast<std::int16_t>(cms);
    v.flags |= mavlink::kVerticalVelocityValid;
  }
  if (!r.callsign.empty()) {
    v.callsign = r.callsign;
    v.flags |= mavlink::kValidCallsign;
  }
  v.altitude_type = 1;  // geometric
  v.sequence = state.sequence++;
  v.system_id = 1;
  v.component_id = 156;  // MAV_COMP_ID_ADSB
  mavlink::AppendTlog(out, static_cast<std::uint64_t>(std::llround(*r.time_s * 1e6)), mavlink::EncodeAdsbVehicle(v));
}

void EncodeOpenSky(const TrafficRecord& r, EncoderState&, std::vector<std::uint8_t>& out) {
  opensky::StateVector s;
  s.time = *r.time_s;
  s.icao24 = r.address;
  s.lat = r.latitude_deg;
  s.lon = r.longitude_deg;
  s.velocity = r.ground_speed_mps;
  s.heading = r.track_deg;
  s.vertrate = r.vertical_rate_mps;
  s.callsign = r.callsign;
  s.onground = r.on_ground;
  s.geoaltitude = r.altitude_m;
  s.lastposupdate = r.time_s;
  const std::string row = opensky::FormatRow(s) + "\n";
  out.insert(out.end(), row.begin(), row.end());
}

}  // namespace

std::vector<std::uint8_t> EncodeTraffic(const std::vector<TrafficRecord>& records, Format format) {
  std::vector<std::uint8_t> out;
  if (format == Format::kOpenSky) {
    const std::string header = opensky::HeaderLine() + "\n";
    out.assign(header.begin(), header.end());
  }
  EncoderState state;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::string where = std::string("EncodeTraffic (") + FormatName(format) + "): record " + std::to_string(i);
    if (!records[i].time_s || !std::isfinite(*records[i].time_s)) throw std::invalid_argument(where + ": no finite time_s");
    try {
      switch (format) {
        case Format::kGdl90: EncodeGdl90(records[i], state, out); break;
        case Format::kMavlink: EncodeMavlink(records[i], state, out); break;
        case Format::kOpenSky: EncodeOpenSky(records[i], state, out); break;
      }
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
  }
  return out;
}

std::optional<Format> FormatFromPath(const std::string& path) {
  if (EndsWith(path, ".gdl90") || EndsWith(path, ".gdl")) return Format::kGdl90;
  if (EndsWith(path, ".tlog") || EndsWith(path, ".mavlink")) return Format::kMavlink;
  if (EndsWith(path, ".csv")) return Format::kOpenSky;
  return std::nullopt;
}

TrafficLog ReadTrafficFile(const std::string& path, Format format) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": read error");
  TrafficLog log = DecodeTraffic(bytes, format);
  if (!log.header_error.empty()) throw std::invalid_argument(path + ": " + log.header_error);
  return log;
}

std::optional<Geodetic> FirstPosition(const std::vector<TrafficRecord>& records) {
  const TrafficRecord* first = nullptr;
  for (const TrafficRecord& r : records) {
    if (r.ownship || !r.time_s || !r.altitude_m) continue;
    if (first == nullptr || *r.time_s < *first->time_s) first = &r;
  }
  if (first == nullptr) return std::nullopt;
  return Geodetic{first->latitude_deg, first->longitude_deg, *first->altitude_m};
}

TrackSet BuildTracks(const std::vector<TrafficRecord>& records, const LocalNed& frame, const TrackOptions& options) {
  if (!(options.max_gap > 0.0)) throw std::invalid_argument("TrackOptions.max_gap must be > 0 s");
  if (options.start_time && !std::isfinite(*options.start_time)) {
    throw std::invalid_argument("TrackOptions.start_time must be finite");
  }
  TrackSet set;
  std::map<std::pair<bool, std::uint32_t>, std::vector<const TrafficRecord*>> by_address;
  std::optional<double> earliest;
  for (const TrafficRecord& r : records) {
    if (r.ownship) {
      ++set.ownship;
    } else if (!r.time_s) {
      ++set.no_time;
    } else if (!r.altitude_m) {
      ++set.no_altitude;
    } else {
      by_address[{r.self_assigned, r.address}].push_back(&r);
      earliest = earliest ? std::min(*earliest, *r.time_s) : *r.time_s;
    }
  }
  set.start_time = options.start_time ? *options.start_time : earliest.value_or(0.0);
  for (auto& [key, reports] : by_address) {
    double latest = -std::numeric_limits<double>::infinity();
    for (const TrafficRecord* r : reports) {
      if (*r->time_s < latest) ++set.reordered;
      latest = std::max(latest, *r->time_s);
    }
    std::stable_sort(reports.begin(), reports.end(),
                     [](const TrafficRecord* a, const TrafficRecord* b) { return *a->time_s < *b->time_s; });
    std::vector<dynamics::TrackSample> samples;
    std::string callsign;
    for (const TrafficRecord* r : reports) {
      const double t = *r->time_s - set.start_time;
      if (!samples.empty() && t == samples.back().t) {
        ++set.duplicates;
        continue;
      }
      samples.push_back({t, frame.ToNed({r->latitude_deg, r->longitude_deg, *r->altitude_m})});
      if (!r->callsign.empty()) callsign = r->callsign;
    }
    if (samples.size() < 2) {
      ++set.short_tracks;
      continue;
    }
    set.used += static_cast<long>(samples.size());
    set.aircraft.push_back({key.second, key.first, callsign, dynamics::RecordedTrack(std::move(samples), options.max_gap)});
  }
  return set;
}

}  // namespace heliguard::traffic
