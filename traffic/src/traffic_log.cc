// Decoding whole files and building recorded tracks from them.
#include <heliguard/traffic/traffic_log.h>

#include <heliguard/traffic/wire_format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

namespace heliguard::traffic {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  // `suffix` is lower case; `s` may be in any case.
  return s.size() >= suffix.size() && std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(), [](char low, char c) {
           return low == (c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c);
         });
}

}  // namespace

TrafficLog DecodeTraffic(std::span<const std::uint8_t> bytes, Format format) {
  const WireFormat& wire = FindWireFormat(format);
  TrafficLog log;
  log.format = Format(wire.name);
  log.bytes = static_cast<long>(bytes.size());
  const std::unique_ptr<StreamDecoder> decoder = wire.make_decoder();
  decoder->Feed(bytes);
  decoder->Finish();
  decoder->TakeRecords(log.records);
  log.decoded = decoder->decoded();
  log.skipped += decoder->skipped();
  log.header_error = decoder->header_error();
  return log;
}

std::vector<std::uint8_t> EncodeTraffic(const std::vector<TrafficRecord>& records, Format format) {
  const WireFormat& wire = FindWireFormat(format);
  if (!wire.make_encoder) throw std::invalid_argument("EncodeTraffic: format '" + wire.name + "' cannot be written");
  const std::unique_ptr<StreamEncoder> encoder = wire.make_encoder();
  std::vector<std::uint8_t> out;
  encoder->Begin(out);
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::string where = "EncodeTraffic (" + wire.name + "): record " + std::to_string(i);
    if (!records[i].time_s || !std::isfinite(*records[i].time_s)) throw std::invalid_argument(where + ": no finite time_s");
    try {
      encoder->Append(records[i], out);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
  }
  return out;
}

std::optional<Format> FormatFromPath(const std::string& path) {
  for (const std::string& name : WireFormatNames()) {
    const WireFormat& wire = FindWireFormat(Format(name));
    for (const std::string& suffix : wire.suffixes) {
      if (EndsWith(path, suffix)) return Format(wire.name);
    }
  }
  return std::nullopt;
}

std::optional<Format> FormatFromContent(std::span<const std::uint8_t> head) {
  head = head.first(std::min(head.size(), kSniffBytes));
  std::optional<Format> found;
  for (const std::string& name : WireFormatNames()) {
    const WireFormat& wire = FindWireFormat(Format(name));
    if (!wire.sniff || !wire.sniff(head)) continue;
    if (found) return std::nullopt;  // two formats claim it: not recognized
    found = Format(wire.name);
  }
  return found;
}

std::optional<Format> FormatFromFileContent(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  std::vector<std::uint8_t> head(kSniffBytes);
  in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  if (in.bad()) throw std::runtime_error(path + ": read error");
  head.resize(static_cast<std::size_t>(in.gcount()));
  return FormatFromContent(head);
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

std::optional<Geodetic> FirstPosition(const std::vector<TrafficRecord>& records, bool ownship) {
  const TrafficRecord* first = nullptr;
  for (const TrafficRecord& r : records) {
    if (r.ownship != ownship || !r.time_s || !r.altitude_m) continue;
    if (first == nullptr || *r.time_s < *first->time_s) first = &r;
  }
  if (first == nullptr) return std::nullopt;
  return Geodetic{first->latitude_deg, first->longitude_deg, *first->altitude_m};
}

namespace {

// Moves the outliers of a time-ordered track out of `samples` (see TrackOptions::max_speed):
// a sample too far from the last one kept, while the sample after it is not.
std::vector<dynamics::TrackSample> SetOutliersApart(std::vector<dynamics::TrackSample>& samples, double max_speed) {
  auto too_far = [max_speed](const dynamics::TrackSample& a, const dynamics::TrackSample& b) {
    return (b.position_ned - a.position_ned).norm() > max_speed * (b.t - a.t);
  };
  std::vector<dynamics::TrackSample> kept, outliers;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const bool next_agrees = k + 1 < samples.size() && !kept.empty() && !too_far(kept.back(), samples[k + 1]);
    if (!kept.empty() && too_far(kept.back(), samples[k]) && next_agrees) {
      outliers.push_back(samples[k]);
    } else {
      kept.push_back(samples[k]);
    }
  }
  // The first report has no predecessor: it is an outlier when the next two agree without it.
  if (kept.size() >= 3 && too_far(kept[0], kept[1]) && !too_far(kept[1], kept[2])) {
    outliers.insert(outliers.begin(), kept.front());
    kept.erase(kept.begin());
  }
  samples = std::move(kept);
  return outliers;
}

}  // namespace

TrackSet BuildTracks(const std::vector<TrafficRecord>& records, const LocalNed& frame, const TrackOptions& options) {
  if (!(options.max_gap > 0.0)) throw std::invalid_argument("TrackOptions.max_gap must be > 0 s");
  if (!(options.max_speed > 0.0)) throw std::invalid_argument("TrackOptions.max_speed must be > 0 m/s");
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
    bool pressure = false;
    std::uint8_t category = 0;
    for (const TrafficRecord* r : reports) {
      pressure = pressure || r->pressure_altitude;
      if (r->emitter_category != 0) category = r->emitter_category;
      const double t = *r->time_s - set.start_time;
      if (!samples.empty() && t == samples.back().t) {
        ++set.duplicates;
        continue;
      }
      samples.push_back({t, frame.ToNed({r->latitude_deg, r->longitude_deg, *r->altitude_m})});
      if (!r->callsign.empty()) callsign = r->callsign;
    }
    std::vector<dynamics::TrackSample> outliers = SetOutliersApart(samples, options.max_speed);
    if (samples.size() < 2) {
      ++set.short_tracks;
      continue;
    }
    set.used += static_cast<long>(samples.size());
    set.outliers += static_cast<long>(outliers.size());
    set.aircraft.push_back({key.second, key.first, callsign, dynamics::RecordedTrack(std::move(samples), options.max_gap),
                            pressure, std::move(outliers), category});
  }
  return set;
}

}  // namespace heliguard::traffic
