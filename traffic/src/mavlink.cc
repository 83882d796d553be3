// MAVLink 2 framing, checksum and the ADSB_VEHICLE codec.
#include <heliguard/traffic/mavlink.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "callsign.h"
#include "little_endian.h"
#include "mavlink_frame.h"

namespace heliguard::traffic::mavlink {
namespace {

using frame::kChecksum;
using frame::kHeader;
using frame::kHeader1;
using frame::kSignature;
constexpr std::size_t kTlogTime = 8;
// A .tlog time is accepted when it reads as 2000-01-01 .. 2099-12-31 (UNIX microseconds).

}  // namespace

std::uint16_t Crc(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (std::uint8_t b : bytes) {
    std::uint8_t t = static_cast<std::uint8_t>(b ^ (crc & 0xFF));
    t = static_cast<std::uint8_t>(t ^ (t << 4));
    crc = static_cast<std::uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
  }
  return crc;
}

std::optional<std::uint8_t> CrcExtra(std::uint32_t id) {
  switch (id) {
    case 0: return 50;     // HEARTBEAT
    case 1: return 124;    // SYS_STATUS
    case 2: return 137;    // SYSTEM_TIME
    case 24: return 24;    // GPS_RAW_INT
    case 30: return 39;    // ATTITUDE
    case 31: return 246;   // ATTITUDE_QUATERNION
    case 32: return 185;   // LOCAL_POSITION_NED
    case 33: return 104;   // GLOBAL_POSITION_INT
    case 84: return 143;   // SET_POSITION_TARGET_LOCAL_NED
    case 231: return 105;  // WIND_COV
    case 247: return 81;   // COLLISION
    case kAdsbVehicleId: return kAdsbVehicleCrcExtra;
    default: return std::nullopt;
  }
}

bool HasPosition(const AdsbVehicle& v) { return (v.flags & kValidCoords) != 0; }

TrafficRecord ToRecord(const AdsbVehicle& v) {
  TrafficRecord r;
  r.time_s = v.time_s;
  r.address = v.icao_address;
  if (v.flags & kValidCallsign) r.callsign = v.callsign;
  r.latitude_deg = v.lat_e7 * 1e-7;
  r.longitude_deg = v.lon_e7 * 1e-7;
  if (v.flags & kValidAltitude) r.altitude_m = v.altitude_mm * 1e-3;
  r.pressure_altitude = v.altitude_type == 0;
  if (v.flags & kValidHeading) r.track_deg = v.heading_cdeg * 1e-2;
  if (v.flags & kValidVelocity) r.ground_speed_mps = v.hor_velocity_cms * 1e-2;
  if (v.flags & kVerticalVelocityValid) r.vertical_rate_mps = v.ver_velocity_cms * 1e-2;
  r.emitter_category = v.emitter_type;  // ADSB_EMITTER_TYPE numbers them as GDL90 does
  return r;
}

std::optional<AdsbVehicle> DecodeAdsbVehicle(std::span<const std::uint8_t> payload, SkipReason& reason) {
  std::uint8_t m[kAdsbVehicleLength] = {};
  if (!payload.empty()) std::memcpy(m, payload.data(), std::min(payload.size(), kAdsbVehicleLength));
  AdsbVehicle v;
  v.icao_address = ReadLittleEndian<std::uint32_t>(m + 0);
  v.lat_e7 = ReadLittleEndian<std::int32_t>(m + 4);
  v.lon_e7 = ReadLittleEndian<std::int32_t>(m + 8);
  v.altitude_mm = ReadLittleEndian<std::int32_t>(m + 12);
  v.heading_cdeg = ReadLittleEndian<std::uint16_t>(m + 16);
  v.hor_velocity_cms = ReadLittleEndian<std::uint16_t>(m + 18);
  v.ver_velocity_cms = ReadLittleEndian<std::int16_t>(m + 20);
  v.flags = ReadLittleEndian<std::uint16_t>(m + 22);
  v.squawk = ReadLittleEndian<std::uint16_t>(m + 24);
  v.altitude_type = m[26];
  // char[9] is "8+null": the ninth byte is the terminator, whatever a sender put there.
  v.callsign = internal::CleanCallsign(std::string_view(reinterpret_cast<const char*>(m + 27), 8));
  v.emitter_type = m[36];
  v.tslc = m[37];
  const bool coords_ok = !(v.flags & kValidCoords) || (v.lat_e7 >= -900000000 && v.lat_e7 <= 900000000 &&
                                                       v.lon_e7 >= -1800000000 && v.lon_e7 <= 1800000000);
  const bool heading_ok = !(v.flags & kValidHeading) || v.heading_cdeg < 36000;
  const bool altitude_ok = !(v.flags & kValidAltitude) || (v.altitude_mm >= -100000000 && v.altitude_mm <= 100000000);
  if (!coords_ok || !heading_ok || !altitude_ok || v.altitude_type > 1 || v.icao_address > 0xFFFFFF) {
    reason = SkipReason::kOutOfRange;
    return std::nullopt;
  }
  return v;
}

std::vector<std::uint8_t> EncodeFrame(std::uint32_t id, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                                      std::uint8_t sequence, std::uint8_t system_id, std::uint8_t component_id) {
  FrameBytes f;
  const std::size_t n = EncodeFrameInto(id, crc_extra, payload, {sequence, system_id, component_id}, f);
  return {f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n)};
}

std::size_t EncodeFrameInto(std::uint32_t id, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                            const FrameHeader& header, FrameBytes& f) {
  if (payload.size() > 255) throw std::invalid_argument("mavlink::EncodeFrame: payload longer than 255 bytes");
  if (id > 0xFFFFFF) throw std::invalid_argument("mavlink::EncodeFrame: message id beyond 24 bits");
  std::size_t len = payload.size();
  while (len > 1 && payload[len - 1] == 0) --len;  // MAVLink 2 truncation; keep one byte
  const std::uint8_t sequence = header.sequence, system_id = header.system_id, component_id = header.component_id;
  f[0] = kStx;
  f[1] = static_cast<std::uint8_t>(len);
  f[2] = 0;  // incompatibility flags
  f[3] = 0;  // compatibility flags
  f[4] = sequence;
  f[5] = system_id;
  f[6] = component_id;
  f[7] = static_cast<std::uint8_t>(id), f[8] = static_cast<std::uint8_t>(id >> 8), f[9] = static_cast<std::uint8_t>(id >> 16);
  std::copy_n(payload.begin(), len, f.begin() + kHeader);
  std::uint16_t crc = Crc(std::span(f).subspan(1, kHeader - 1 + len));
  crc = Crc(std::span(&crc_extra, 1), crc);
  WriteLittleEndian(f.data() + kHeader + len, crc);
  return kHeader + len + kChecksum;
}

std::size_t Encode(const AdsbVehicle& v, FrameBytes& out) {
  if (v.callsign.size() > 8) throw std::invalid_argument("mavlink::EncodeAdsbVehicle: callsign longer than 8 characters");
  std::uint8_t m[kAdsbVehicleLength] = {};
  WriteLittleEndian(m + 0, v.icao_address);
  WriteLittleEndian(m + 4, v.lat_e7);
  WriteLittleEndian(m + 8, v.lon_e7);
  WriteLittleEndian(m + 12, v.altitude_mm);
  WriteLittleEndian(m + 16, v.heading_cdeg);
  WriteLittleEndian(m + 18, v.hor_velocity_cms);
  WriteLittleEndian(m + 20, v.ver_velocity_cms);
  WriteLittleEndian(m + 22, v.flags);
  WriteLittleEndian(m + 24, v.squawk);
  m[26] = v.altitude_type;
  std::memcpy(m + 27, v.callsign.data(), v.callsign.size());
  m[36] = v.emitter_type;
  m[37] = v.tslc;
  return EncodeFrameInto(kAdsbVehicleId, kAdsbVehicleCrcExtra, m, {v.sequence, v.system_id, v.component_id}, out);
}

std::vector<std::uint8_t> EncodeAdsbVehicle(const AdsbVehicle& v) {
  FrameBytes f;
  const std::size_t n = Encode(v, f);
  return {f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n)};
}

void AppendTlog(std::vector<std::uint8_t>& log, std::uint64_t time_us, std::span<const std::uint8_t> frame) {
  for (int i = 7; i >= 0; --i) log.push_back(static_cast<std::uint8_t>(time_us >> (8 * i)));
  log.insert(log.end(), frame.begin(), frame.end());
}

Decoder::Decoder(Framing framing, std::size_t compact_after)
    : framing_(framing), compact_after_(std::max(compact_after, kTlogTime + 1)) {
  buffer_.reserve(compact_after_ + 4096);
}

void Decoder::Feed(std::span<const std::uint8_t> bytes) {
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  Parse();
}

void Decoder::Finish() {
  finishing_ = true;
  Parse();
  // Candidates still waiting for bytes that will not come: the first is counted as truncated,
  // and the search goes on one byte after each (markers inside it are not counted again).
  std::size_t counted_until = 0;
  while (next_ < buffer_.size()) {
    if (next_ >= counted_until) {
      skipped_.Add(SkipReason::kTruncated);
      counted_until = next_ + ClaimedLength(next_);
    }
    ++next_;
    Parse();
  }
  finishing_ = false;
  dropped_ += buffer_.size();
  buffer_.clear();
  next_ = 0;
}

std::size_t ClaimedFrameLength(std::span<const std::uint8_t> head) {
  if (head[0] == kStx1) return kHeader1 + head[1] + kChecksum;
  return kHeader + head[1] + kChecksum + ((head[2] & kIncompatSigned) ? kSignature : 0);
}

std::optional<std::uint64_t> TlogStamp(std::span<const std::uint8_t> stamp) {
  std::uint64_t us = 0;
  for (std::size_t i = 0; i < kTlogTime; ++i) us = us << 8 | stamp[i];
  if (us >= kTlogEarliestUs && us < kTlogLatestUs) return us;
  return std::nullopt;
}

std::size_t Decoder::ClaimedLength(std::size_t p) const {
  const std::size_t n = buffer_.size();
  if (n - p < 3) return n - p;
  return ClaimedFrameLength(std::span<const std::uint8_t>(buffer_).subspan(p));
}

std::optional<double> Decoder::TimeBefore(std::size_t p) const {
  if (p < kTlogTime) return std::nullopt;
  const std::optional<std::uint64_t> us = TlogStamp(std::span<const std::uint8_t>(buffer_).subspan(p - kTlogTime, kTlogTime));
  if (!us) return std::nullopt;
  return static_cast<double>(*us) * 1e-6;
}

void Decoder::Parse() {
  const std::uint8_t* const b = buffer_.data();
  const std::size_t n = buffer_.size();
  if (framing_ == Framing::kDetect) {
    // A log starts with a record: a time, then a start marker.
    if (n < kTlogTime + 1 && !finishing_) return;
    framing_ = (n > kTlogTime && dropped_ == 0 && TimeBefore(kTlogTime) && (b[kTlogTime] == kStx || b[kTlogTime] == kStx1))
                   ? Framing::kTlog
                   : Framing::kRaw;
  }
  const bool log = framing_ == Framing::kTlog;
  while (next_ < n) {
    std::size_t p = next_;
    while (p < n && b[p] != kStx && b[p] != kStx1) ++p;
    next_ = p;
    if (p == n) break;
    if (n - p < frame::HeaderLength(b[p])) break;  // wait for the header
    const frame::Layout f = frame::LayoutAt(b + p);
    const std::size_t total = f.total;
    if (n - p < total) break;  // wait for the rest
    const std::optional<double> time_s = log ? TimeBefore(p) : std::nullopt;
    const std::optional<std::uint8_t> extra = CrcExtra(f.id);
    if (!extra) {
      // Not verifiable here. In a log, a record whose time is valid and is followed by another
      // record's valid time is a real message of another type: skipped whole.
      if (log && time_s) {
        if (n - p < total + kTlogTime && !finishing_) break;  // wait to see the next record's time
        if (n - p < total + kTlogTime || TimeBefore(p + total + kTlogTime)) {
          skipped_.Add(SkipReason::kUnknownId);
          next_ = p + total + kTlogTime;
          continue;
        }
      }
      skipped_.Add(SkipReason::kUnknownId);
      next_ = p + 1;
      continue;
    }
    if (!frame::ChecksumVerifies(b + p, f, *extra)) {
      skipped_.Add(SkipReason::kBadCrc);
      next_ = p + 1;
      continue;
    }
    // A verified frame is consumed whole; in a log, so is the next record's time, whose bytes
    // would otherwise be searched for start markers.
    next_ = p + total + (log ? kTlogTime : 0);
    SkipReason reason = SkipReason::kUnknownId;
    if (f.incompat & ~kIncompatSigned) {
      reason = SkipReason::kUnsupported;
    } else if (f.id == kAdsbVehicleId) {
      if (f.v1 && f.length != kAdsbVehicleLength) {
        reason = SkipReason::kBadLength;  // MAVLink 1 does not truncate payloads
      } else if (std::optional<AdsbVehicle> v = DecodeAdsbVehicle(std::span(b + p + f.header, f.length), reason)) {
        const FrameHeader sender = frame::SenderAt(b + p, f);
        v->sequence = sender.sequence;
        v->system_id = sender.system_id;
        v->component_id = sender.component_id;
        v->time_s = time_s;
        vehicles_.push_back(std::move(*v));
        ++decoded_;
        continue;
      }
    }
    skipped_.Add(reason);
  }
  // Drop what has been searched, keeping the bytes a .tlog time could occupy.
  if (next_ > compact_after_ && next_ <= n) {
    const std::size_t drop = next_ - kTlogTime;
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(drop));
    next_ -= drop;
    dropped_ += drop;
  }
}

std::vector<AdsbVehicle> Decoder::TakeVehicles() { return std::exchange(vehicles_, {}); }

}  // namespace heliguard::traffic::mavlink
