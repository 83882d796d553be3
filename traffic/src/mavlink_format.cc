// MAVLink 2 ADSB_VEHICLE as a wire format: the decoder's vehicles, and an encoder that writes a
// telemetry log (.tlog: UNIX time in microseconds before each frame).
#include <heliguard/traffic/mavlink.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "record_decoder.h"
#include "wire_formats.h"

namespace heliguard::traffic {
namespace {

std::int32_t Scaled(double value, double scale, const char* field) {
  const double v = std::round(value * scale);
  if (!(v >= -2147483648.0 && v <= 2147483647.0)) throw std::invalid_argument(std::string(field) + " does not fit");
  return static_cast<std::int32_t>(v);
}

class MavlinkEncoder final : public StreamEncoder {
 public:
  void Append(const TrafficRecord& r, std::vector<std::uint8_t>& out) override {
    if (!(*r.time_s >= 946684800.0 && *r.time_s < 4102444800.0)) {
      throw std::invalid_argument("time_s is not a UNIX time in 2000..2099, as a telemetry log needs");
    }
    mavlink::AdsbVehicle v = mavlink::FromRecord(r);
    v.sequence = sequence_++;
    v.system_id = 1;
    v.component_id = 156;  // MAV_COMP_ID_ADSB
    mavlink::AppendTlog(out, static_cast<std::uint64_t>(std::llround(*r.time_s * 1e6)), mavlink::EncodeAdsbVehicle(v));
  }

 private:
  std::uint8_t sequence_ = 0;
};

// The length of the MAVLink frame at `at`, or 0 when `at` holds no start marker or its header
// is cut off.
std::size_t FrameLength(std::span<const std::uint8_t> b, std::size_t at) {
  if (at + 3 > b.size() || (b[at] != mavlink::kStx && b[at] != mavlink::kStx1)) return 0;
  return mavlink::ClaimedFrameLength(b.subspan(at));
}

bool PlausibleStamp(std::span<const std::uint8_t> b, std::size_t at, std::uint64_t& stamp) {
  if (at + 8 > b.size()) return false;
  const std::optional<std::uint64_t> us = mavlink::TlogStamp(b.subspan(at, 8));
  if (us) stamp = *us;
  return us.has_value();
}

// A telemetry log: a big-endian time stamp (mavlink::kTlogEarliestUs to kTlogLatestUs) before
// each frame, the next stamp no earlier and within a day; or a raw stream: frames back to back.
// Either way each frame's length must lead to the next frame's start (or exactly to the end of
// a shorter stream), which a chance pattern of bytes seldom does: a message whose CRC could be
// checked may not come first (a log of a flight starts with HEARTBEATs, whose CRC extra this
// reader does not know).
bool LooksLikeMavlink(std::span<const std::uint8_t> head) {
  std::uint64_t first = 0, second = 0;
  if (PlausibleStamp(head, 0, first)) {
    const std::size_t length = FrameLength(head, 8);
    if (length == 0) return false;
    const std::size_t next = 8 + length;
    if (next == head.size()) return true;
    return PlausibleStamp(head, next, second) && second >= first && second - first <= 86400000000ULL &&
           FrameLength(head, next + 8) > 0;
  }
  // A raw stream: three frames, each where the one before it ends (or the stream ends there;
  // or, after two, the bytes looked at do).
  std::size_t at = 0;
  for (int frame = 0; frame < 3; ++frame) {
    if (frame > 0 && at >= head.size()) return at == head.size();
    if (frame == 2 && at + 3 > head.size()) return true;
    const std::size_t length = FrameLength(head, at);
    if (length == 0) return false;
    at += length;
  }
  return true;
}

}  // namespace

namespace mavlink {

AdsbVehicle FromRecord(const TrafficRecord& r) {
  AdsbVehicle v;
  v.icao_address = r.address;
  v.lat_e7 = Scaled(r.latitude_deg, 1e7, "latitude_deg");
  v.lon_e7 = Scaled(r.longitude_deg, 1e7, "longitude_deg");
  v.flags = kValidCoords;
  if (r.altitude_m) {
    v.altitude_mm = Scaled(*r.altitude_m, 1e3, "altitude_m");
    v.flags |= kValidAltitude;
  }
  if (r.track_deg) {
    if (!(*r.track_deg >= 0.0 && *r.track_deg <= 360.0)) throw std::invalid_argument("track_deg is not in [0, 360]");
    v.heading_cdeg = static_cast<std::uint16_t>(static_cast<int>(std::round(*r.track_deg * 100.0)) % 36000);
    v.flags |= kValidHeading;
  }
  if (r.ground_speed_mps) {
    const double cms = std::round(*r.ground_speed_mps * 100.0);
    if (!(cms >= 0.0 && cms <= 65535.0)) throw std::invalid_argument("ground_speed_mps does not fit");
    v.hor_velocity_cms = static_cast<std::uint16_t>(cms);
    v.flags |= kValidVelocity;
  }
  if (r.vertical_rate_mps) {
    const double cms = std::round(*r.vertical_rate_mps * 100.0);
    if (!(cms >= -32768.0 && cms <= 32767.0)) throw std::invalid_argument("vertical_rate_mps does not fit");
    v.ver_velocity_cms = static_cast<std::int16_t>(cms);
    v.flags |= kVerticalVelocityValid;
  }
  if (!r.callsign.empty()) {
    v.callsign = r.callsign;
    v.flags |= kValidCallsign;
  }
  v.altitude_type = r.pressure_altitude ? 0 : 1;  // pressure (QNH) or geometric
  v.emitter_type = r.emitter_category;
  return v;
}

}  // namespace mavlink

WireFormat MavlinkFormat() {
  return {"mavlink", {".tlog", ".mavlink"},
          [] { return std::make_unique<RecordDecoder<mavlink::Decoder, &mavlink::Decoder::TakeVehicles>>(); },
          [] { return std::make_unique<MavlinkEncoder>(); }, LooksLikeMavlink};
}

}  // namespace heliguard::traffic
