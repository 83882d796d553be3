// GDL90 framing, CRC and report codecs.
#include <heliguard/traffic/gdl90.h>

#include <cmath>
#include <stdexcept>
#include <utility>

#include "callsign.h"

namespace heliguard::traffic::gdl90 {
namespace {

constexpr std::uint8_t kFlag = 0x7E;
constexpr std::uint8_t kEscape = 0x7D;
constexpr std::size_t kMaxFrame = kMaxFrameLength;
constexpr double kSemicircle = 180.0 / 8388608.0;  // degrees per unit of a 24-bit semicircle

constexpr std::array<std::uint16_t, 256> MakeTable() {
  std::array<std::uint16_t, 256> t{};
  for (int i = 0; i < 256; ++i) {
    std::uint16_t crc = static_cast<std::uint16_t>(i << 8);
    for (int b = 0; b < 8; ++b) crc = static_cast<std::uint16_t>((crc << 1) ^ ((crc & 0x8000) ? 0x1021 : 0));
    t[static_cast<std::size_t>(i)] = crc;
  }
  return t;
}
constexpr std::array<std::uint16_t, 256> kTable = MakeTable();

std::int32_t Signed24(std::uint32_t v) { return (v & 0x800000) ? static_cast<std::int32_t>(v) - 0x1000000 : static_cast<std::int32_t>(v); }

std::uint32_t Unsigned24(double degrees, const char* field) {
  double units = std::round(degrees / kSemicircle);
  if (units == 8388608.0) units = -8388608.0;  // +180 deg is -180 deg (the 24-bit range is [-180, 180))
  if (!(std::isfinite(units) && units >= -8388608.0 && units <= 8388607.0)) {
    throw std::invalid_argument(std::string("gdl90::EncodeTraffic: ") + field + " out of range");
  }
  return static_cast<std::uint32_t>(static_cast<std::int32_t>(units)) & 0xFFFFFF;
}

void Require(bool ok, const char* field) {
  if (!ok) throw std::invalid_argument(std::string("gdl90::EncodeTraffic: ") + field + " does not fit its bits");
}

// The message of an unstuffed frame (ID and data, its CRC checked and removed); empty, counted in
// `skipped`, for a frame shorter than an ID and its CRC or ending in an escape (kTruncated), or
// whose CRC does not match (kBadCrc).
std::optional<std::span<const std::uint8_t>> CheckedMessage(std::span<const std::uint8_t> frame, bool escape,
                                                            SkipCounts& skipped) {
  if (frame.size() < 3 || escape) {
    skipped.Add(SkipReason::kTruncated);
    return std::nullopt;
  }
  const std::span<const std::uint8_t> message = frame.first(frame.size() - 2);
  if (Crc(message) != static_cast<std::uint16_t>(frame[frame.size() - 2] | (frame[frame.size() - 1] << 8))) {
    skipped.Add(SkipReason::kBadCrc);
    return std::nullopt;
  }
  return message;
}

}  // namespace

std::uint16_t Crc(std::span<const std::uint8_t> bytes) {
  std::uint16_t crc = 0;
  for (std::uint8_t b : bytes) crc = static_cast<std::uint16_t>(kTable[crc >> 8] ^ (crc << 8) ^ b);
  return crc;
}

std::optional<TrafficReport> DecodeTraffic(std::span<const std::uint8_t> m, SkipReason& reason) {
  if (m.size() != 28) {
    reason = SkipReason::kBadLength;
    return std::nullopt;
  }
  TrafficReport r;
  r.ownship = m[0] == kOwnshipReport;
  r.alert_status = m[1] >> 4;
  r.address_type = m[1] & 0x0F;
  r.address = (std::uint32_t{m[2]} << 16) | (std::uint32_t{m[3]} << 8) | m[4];
  r.latitude_deg = Signed24((std::uint32_t{m[5]} << 16) | (std::uint32_t{m[6]} << 8) | m[7]) * kSemicircle;
  r.longitude_deg = Signed24((std::uint32_t{m[8]} << 16) | (std::uint32_t{m[9]} << 8) | m[10]) * kSemicircle;
  if (r.latitude_deg < -90.0 || r.latitude_deg > 90.0) {
    reason = SkipReason::kOutOfRange;
    return std::nullopt;
  }
  const std::uint32_t alt = (std::uint32_t{m[11]} << 4) | (m[12] >> 4);
  if (alt != 0xFFF) r.pressure_altitude_ft = alt * 25.0 - 1000.0;
  r.misc = m[12] & 0x0F;
  r.nic = m[13] >> 4;
  r.nacp = m[13] & 0x0F;
  const std::uint32_t hv = (std::uint32_t{m[14]} << 4) | (m[15] >> 4);
  if (hv != 0xFFF) r.horizontal_velocity_kt = hv;
  const std::uint32_t vv = ((std::uint32_t{m[15]} & 0x0F) << 8) | m[16];
  if (vv != 0x800) r.vertical_velocity_fpm = ((vv & 0x800) ? static_cast<int>(vv) - 0x1000 : static_cast<int>(vv)) * 64.0;
  r.track_deg = m[17] * (360.0 / 256.0);
  r.emitter_category = m[18];
  r.callsign = internal::CleanCallsign(std::string_view(reinterpret_cast<const char*>(m.data() + 19), 8));
  r.emergency = m[27] >> 4;
  return r;
}

std::vector<std::uint8_t> EncodeTraffic(const TrafficReport& r) {
  Require(r.alert_status < 16, "alert_status");
  Require(r.address_type < 16, "address_type");
  Require(r.address <= 0xFFFFFF, "address");
  Require(r.misc < 16 && r.nic < 16 && r.nacp < 16 && r.emergency < 16, "misc/nic/nacp/emergency");
  Require(r.callsign.size() <= 8, "callsign");
  std::vector<std::uint8_t> m(28, 0);
  m[0] = r.ownship ? kOwnshipReport : kTrafficReport;
  m[1] = static_cast<std::uint8_t>((r.alert_status << 4) | r.address_type);
  m[2] = static_cast<std::uint8_t>(r.address >> 16), m[3] = static_cast<std::uint8_t>(r.address >> 8),
  m[4] = static_cast<std::uint8_t>(r.address);
  const std::uint32_t lat = Unsigned24(r.latitude_deg, "latitude_deg");
  const std::uint32_t lon = Unsigned24(r.longitude_deg, "longitude_deg");
  m[5] = static_cast<std::uint8_t>(lat >> 16), m[6] = static_cast<std::uint8_t>(lat >> 8), m[7] = static_cast<std::uint8_t>(lat);
  m[8] = static_cast<std::uint8_t>(lon >> 16), m[9] = static_cast<std::uint8_t>(lon >> 8), m[10] = static_cast<std::uint8_t>(lon);
  std::uint32_t alt = 0xFFF;
  if (r.pressure_altitude_ft) {
    const double units = std::round((*r.pressure_altitude_ft + 1000.0) / 25.0);
    Require(units >= 0.0 && units < 0xFFF, "pressure_altitude_ft");
    alt = static_cast<std::uint32_t>(units);
  }
  m[11] = static_cast<std::uint8_t>(alt >> 4);
  m[12] = static_cast<std::uint8_t>(((alt & 0x0F) << 4) | r.misc);
  m[13] = static_cast<std::uint8_t>((r.nic << 4) | r.nacp);
  std::uint32_t hv = 0xFFF;
  if (r.horizontal_velocity_kt) {
    const double kt = std::round(*r.horizontal_velocity_kt);
    Require(kt >= 0.0 && kt < 0xFFF, "horizontal_velocity_kt");  // 0xFFF means "no data"
    hv = static_cast<std::uint32_t>(kt);
  }
  std::uint32_t vv = 0x800;
  if (r.vertical_velocity_fpm) {
    const double units = std::round(*r.vertical_velocity_fpm / 64.0);
    Require(units >= -2047.0 && units <= 2047.0, "vertical_velocity_fpm");
    vv = static_cast<std::uint32_t>(static_cast<int>(units)) & 0xFFF;
  }
  m[14] = static_cast<std::uint8_t>(hv >> 4);
  m[15] = static_cast<std::uint8_t>(((hv & 0x0F) << 4) | (vv >> 8));
  m[16] = static_cast<std::uint8_t>(vv);
  Require(std::isfinite(r.track_deg) && std::abs(r.track_deg) <= 720.0, "track_deg");
  m[17] = static_cast<std::uint8_t>(static_cast<int>(std::round(r.track_deg / (360.0 / 256.0))) & 0xFF);
  m[18] = r.emitter_category;
  for (int i = 0; i < 8; ++i) {
    m[static_cast<std::size_t>(19 + i)] =
        static_cast<std::uint8_t>(i < static_cast<int>(r.callsign.size()) ? r.callsign[static_cast<std::size_t>(i)] : ' ');
  }
  m[27] = static_cast<std::uint8_t>(r.emergency << 4);
  return m;
}

bool HasPosition(const TrafficReport& r) { return !(r.latitude_deg == 0.0 && r.longitude_deg == 0.0 && r.nic == 0); }

TrafficRecord ToRecord(const TrafficReport& r) {
  constexpr double kFoot = 0.3048, kKnot = 1852.0 / 3600.0;
  TrafficRecord out;
  out.time_s = r.time_s;
  out.address = r.address;
  out.callsign = r.callsign;
  out.latitude_deg = r.latitude_deg;
  out.longitude_deg = r.longitude_deg;
  if (r.pressure_altitude_ft) out.altitude_m = *r.pressure_altitude_ft * kFoot;
  out.pressure_altitude = true;
  if (r.horizontal_velocity_kt) out.ground_speed_mps = *r.horizontal_velocity_kt * kKnot;
  // "tt": 1 is the true track angle, a course over ground; 2 and 3 are headings (magnetic,
  // true), which are not, and 0 is no data.
  if ((r.misc & 0x03) == 1) out.track_deg = r.track_deg;
  if (r.vertical_velocity_fpm) out.vertical_rate_mps = *r.vertical_velocity_fpm * kFoot / 60.0;
  out.on_ground = (r.misc & 0x08) == 0;  // "a" bit: 1 airborne, 0 on ground
  out.ownship = r.ownship;
  out.self_assigned = r.address_type == 1 || r.address_type == 3;  // self-assigned, TIS-B track file
  out.emitter_category = r.emitter_category;
  return out;
}

std::vector<std::uint8_t> EncodeHeartbeat(const Heartbeat& h) {
  if (h.timestamp_s >= 86400) throw std::invalid_argument("gdl90::EncodeHeartbeat: timestamp_s >= 86400");
  std::vector<std::uint8_t> m(7);
  m[0] = kHeartbeat;
  m[1] = h.status1;
  m[2] = static_cast<std::uint8_t>((h.status2 & 0x7F) | ((h.timestamp_s >> 16) << 7));
  m[3] = static_cast<std::uint8_t>(h.timestamp_s & 0xFF);
  m[4] = static_cast<std::uint8_t>((h.timestamp_s >> 8) & 0xFF);
  m[5] = static_cast<std::uint8_t>(h.message_counts >> 8);
  m[6] = static_cast<std::uint8_t>(h.message_counts & 0xFF);
  return m;
}

std::vector<std::uint8_t> Frame(std::span<const std::uint8_t> message) {
  std::vector<std::uint8_t> out{kFlag};
  auto put = [&out](std::uint8_t b) {
    if (b == kFlag || b == kEscape) {
      out.push_back(kEscape);
      out.push_back(static_cast<std::uint8_t>(b ^ 0x20));
    } else {
      out.push_back(b);
    }
  };
  for (std::uint8_t b : message) put(b);
  const std::uint16_t crc = Crc(message);
  put(static_cast<std::uint8_t>(crc & 0xFF));
  put(static_cast<std::uint8_t>(crc >> 8));
  out.push_back(kFlag);
  return out;
}

Decoder::Decoder() { frame_.reserve(kMaxFrame + 1); }

void Decoder::Finish() {
  if (in_frame_ && !frame_.empty()) skipped_.Add(SkipReason::kTruncated);
  in_frame_ = false;
  frame_.clear();
  escape_ = false;
}

void Decoder::Tick(const Heartbeat& h) {
  if (!h.utc_ok()) return;
  // A timestamp more than 12 h before the previous one: midnight has passed.
  if (clock_ && h.timestamp_s + 43200 < last_timestamp_) ++days_;
  last_timestamp_ = h.timestamp_s;
  clock_ = static_cast<double>(days_) * 86400.0 + h.timestamp_s;
}

void Decoder::Feed(std::span<const std::uint8_t> bytes) {
  for (std::uint8_t b : bytes) {
    if (b == kFlag) {
      if (in_frame_ && !frame_.empty()) EndFrame();
      in_frame_ = true;  // a flag both ends a frame and may start the next
      frame_.clear();
      escape_ = false;
      continue;
    }
    if (!in_frame_) continue;  // garbage before the first flag
    if (escape_) {
      frame_.push_back(static_cast<std::uint8_t>(b ^ 0x20));
      escape_ = false;
    } else if (b == kEscape) {
      escape_ = true;
    } else {
      frame_.push_back(b);
    }
    if (frame_.size() > kMaxFrame) {  // no GDL90 message is this long: resynchronise
      skipped_.Add(SkipReason::kBadLength);
      in_frame_ = false;
      frame_.clear();
    }
  }
}

std::optional<Heartbeat> DecodeHeartbeat(std::span<const std::uint8_t> message, SkipReason& reason) {
  if (message.size() != 7) {
    reason = SkipReason::kBadLength;
    return std::nullopt;
  }
  Heartbeat h;
  h.status1 = message[1];
  h.status2 = message[2];
  h.timestamp_s = (std::uint32_t{message[4]} << 8 | message[3]) | (static_cast<std::uint32_t>(message[2] >> 7) << 16);
  h.message_counts = static_cast<std::uint16_t>(message[5] << 8 | message[6]);
  if (h.timestamp_s >= 86400) {
    reason = SkipReason::kOutOfRange;
    return std::nullopt;
  }
  return h;
}

std::optional<std::span<const std::uint8_t>> DatagramReader::Next(SkipCounts& skipped) {
  const std::uint8_t* const b = bytes_.data();
  const std::size_t n = bytes_.size();
  while (at_ < n) {
    if (!in_frame_) {
      // Garbage before the first flag, or after a frame too long to be one, up to a flag.
      while (at_ < n && b[at_] != kFlag) ++at_;
      if (at_ == n) break;
      in_frame_ = true;
      ++at_;
      continue;
    }
    // A frame: from here to the next flag, unstuffed.
    std::size_t len = 0;
    bool escape = false;
    while (at_ < n && b[at_] != kFlag) {
      const std::uint8_t c = b[at_++];
      if (!escape && c == kEscape) {
        escape = true;
        continue;
      }
      if (len == kMaxFrame) {  // no GDL90 message is this long: resynchronise
        skipped.Add(SkipReason::kBadLength);
        in_frame_ = false;
        break;
      }
      frame_[len++] = escape ? static_cast<std::uint8_t>(c ^ 0x20) : c;
      escape = false;
    }
    if (!in_frame_) continue;
    if (at_ == n) {  // the datagram ends inside the frame
      if (len > 0) skipped.Add(SkipReason::kTruncated);
      break;
    }
    ++at_;  // the flag ends this frame and starts the next
    if (len == 0) continue;
    if (const std::optional<std::span<const std::uint8_t>> message =
            CheckedMessage(std::span(frame_).first(len), escape, skipped)) {
      return message;
    }
  }
  in_frame_ = false;
  return std::nullopt;
}

void Decoder::EndFrame() {
  const std::optional<std::span<const std::uint8_t>> checked = CheckedMessage(frame_, escape_, skipped_);
  if (!checked) return;
  const std::span<const std::uint8_t> message = *checked;
  SkipReason reason = SkipReason::kUnknownId;
  switch (message[0]) {
    case kTrafficReport:
    case kOwnshipReport:
      if (auto r = DecodeTraffic(message, reason)) {
        r->time_s = clock_;
        traffic_.push_back(std::move(*r));
        ++decoded_;
        return;
      }
      break;
    case kHeartbeat:
      if (const std::optional<Heartbeat> h = DecodeHeartbeat(message, reason)) {
        Tick(*h);
        heartbeats_.push_back(*h);
        ++decoded_;
        return;
      }
      break;
    default:
      break;
  }
  skipped_.Add(reason);
}

std::vector<TrafficReport> Decoder::TakeTraffic() { return std::exchange(traffic_, {}); }
std::vector<Heartbeat> Decoder::TakeHeartbeats() { return std::exchange(heartbeats_, {}); }

}  // namespace heliguard::traffic::gdl90
