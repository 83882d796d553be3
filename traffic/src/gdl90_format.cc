// GDL90 as a wire format: the decoder's traffic reports, and an encoder that writes a
// Heartbeat (UTC OK) whenever the whole second changes and NIC 8 / NACp 8 on every report.
#include <heliguard/traffic/gdl90.h>

#include <cmath>
#include <optional>

#include "record_decoder.h"
#include "wire_formats.h"

namespace heliguard::traffic {
namespace {

class Gdl90Encoder final : public StreamEncoder {
 public:
  void Append(const TrafficRecord& r, std::vector<std::uint8_t>& out) override {
    auto append = [&out](const std::vector<std::uint8_t>& message) {
      const std::vector<std::uint8_t> f = gdl90::Frame(message);
      out.insert(out.end(), f.begin(), f.end());
    };
    const double s = std::floor(*r.time_s);
    if (!second_ || s != *second_) {
      gdl90::Heartbeat h;
      h.status1 = 0x81;  // GPS position valid, initialised
      h.status2 = 0x01;  // UTC OK
      h.timestamp_s = static_cast<std::uint32_t>(std::fmod(std::fmod(s, 86400.0) + 86400.0, 86400.0));
      append(gdl90::EncodeHeartbeat(h));
      second_ = s;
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
    g.emitter_category = r.emitter_category;
    append(gdl90::EncodeTraffic(g));
  }

 private:
  std::optional<double> second_;  // the whole second of the last Heartbeat
};

// A capture starts with a flag and holds a frame whose CRC checks (40 bytes at most each).
bool LooksLikeGdl90(std::span<const std::uint8_t> head) {
  if (head.empty() || head[0] != 0x7E) return false;
  gdl90::Decoder decoder;
  decoder.Feed(head);
  return decoder.decoded() > 0;
}

}  // namespace

WireFormat Gdl90Format() {
  return {"gdl90", {".gdl90", ".gdl"},
          [] { return std::make_unique<RecordDecoder<gdl90::Decoder, &gdl90::Decoder::TakeTraffic>>(); },
          [] { return std::make_unique<Gdl90Encoder>(); }, LooksLikeGdl90};
}

}  // namespace heliguard::traffic
