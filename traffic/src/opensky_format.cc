// OpenSky state vectors (CSV) as a wire format: the reader's rows, and an encoder that writes
// the header and one row per record with lastposupdate = time.
#include <heliguard/traffic/opensky.h>

#include <algorithm>
#include <span>
#include <string>

#include "record_decoder.h"
#include "wire_formats.h"

namespace heliguard::traffic {
namespace {

class OpenSkyDecoder final : public RecordDecoder<opensky::Reader, &opensky::Reader::TakeStates> {
 public:
  std::string header_error() const override { return decoder_.header_error(); }
};

class OpenSkyEncoder final : public StreamEncoder {
 public:
  void Begin(std::vector<std::uint8_t>& out) override {
    const std::string header = opensky::HeaderLine() + "\n";
    out.insert(out.end(), header.begin(), header.end());
  }
  void Append(const TrafficRecord& r, std::vector<std::uint8_t>& out) override {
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
    (r.pressure_altitude ? s.baroaltitude : s.geoaltitude) = r.altitude_m;
    s.lastposupdate = r.time_s;
    const std::string row = opensky::FormatRow(s) + "\n";
    out.insert(out.end(), row.begin(), row.end());
  }
};

// A state-vector file starts with a complete header line that has the required columns.
bool LooksLikeStateVectors(std::span<const std::uint8_t> head) {
  const auto newline = std::find(head.begin(), head.end(), static_cast<std::uint8_t>('\n'));
  if (newline == head.end()) return false;
  opensky::Reader reader;
  reader.Feed(std::span<const std::uint8_t>(head.begin(), newline + 1));
  return reader.header_error().empty();
}

}  // namespace

WireFormat OpenSkyFormat() {
  return {"opensky", {".csv"}, [] { return std::make_unique<OpenSkyDecoder>(); },
          [] { return std::make_unique<OpenSkyEncoder>(); }, LooksLikeStateVectors};
}

}  // namespace heliguard::traffic
