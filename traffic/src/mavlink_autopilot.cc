// The autopilot-side MAVLink messages (common.xml field order: by size, then as declared) and the
// in-place walk over a datagram's frames.
#include <heliguard/traffic/mavlink_autopilot.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <initializer_list>

#include "little_endian.h"
#include "mavlink_frame.h"

namespace heliguard::traffic::mavlink {
namespace {

constexpr std::size_t kHeartbeatLength = 9;
constexpr std::size_t kAttitudeLength = 28;
constexpr std::size_t kLocalPositionNedLength = 28;
constexpr std::size_t kGlobalPositionIntLength = 28;
constexpr std::size_t kSetPositionTargetLength = 53;
constexpr std::size_t kCollisionLength = 19;
constexpr std::size_t kWindCovLength = 40;

void PutFloat(std::uint8_t* p, float v) { WriteLittleEndian(p, std::bit_cast<std::uint32_t>(v)); }
float GetFloat(const std::uint8_t* p) { return std::bit_cast<float>(ReadLittleEndian<std::uint32_t>(p)); }

template <std::size_t N>
std::size_t Frame(std::uint32_t id, const std::array<std::uint8_t, N>& m, const FrameHeader& header, FrameBytes& out) {
  return EncodeFrameInto(id, *CrcExtra(id), m, header, out);
}

// The payload zero-extended to the message's length N (MAVLink 2 truncation).
template <std::size_t N>
std::array<std::uint8_t, N> Extended(std::span<const std::uint8_t> payload) {
  std::array<std::uint8_t, N> m{};
  std::memcpy(m.data(), payload.data(), std::min(payload.size(), N));
  return m;
}

// Reads `count` floats from `p` into `out`; false (kNonFinite) if any is NaN or infinite.
bool Floats(const std::uint8_t* p, std::initializer_list<float*> out, SkipReason& reason) {
  for (float* f : out) {
    *f = GetFloat(p);
    p += 4;
    if (!std::isfinite(*f)) {
      reason = SkipReason::kNonFinite;
      return false;
    }
  }
  return true;
}

// ATTITUDE and LOCAL_POSITION_NED share a layout: time_boot_ms, then six floats.
static_assert(kAttitudeLength == 28 && kLocalPositionNedLength == 28);
std::size_t TimeAndSixFloats(std::uint32_t id, std::uint32_t time_boot_ms, const std::array<float, 6>& fields,
                             const FrameHeader& header, FrameBytes& out) {
  std::array<std::uint8_t, 28> m{};
  WriteLittleEndian(m.data(), time_boot_ms);
  for (std::size_t i = 0; i < 6; ++i) PutFloat(m.data() + 4 + 4 * i, fields[i]);
  return Frame(id, m, header, out);
}

}  // namespace

std::size_t Encode(const Heartbeat& h, const FrameHeader& header, FrameBytes& out) {
  std::array<std::uint8_t, kHeartbeatLength> m{};
  WriteLittleEndian(m.data(), h.custom_mode);
  m[4] = h.type;
  m[5] = h.autopilot;
  m[6] = h.base_mode;
  m[7] = h.system_status;
  m[8] = h.mavlink_version;
  return Frame(kHeartbeatId, m, header, out);
}

std::size_t Encode(const Attitude& a, const FrameHeader& header, FrameBytes& out) {
  return TimeAndSixFloats(kAttitudeId, a.time_boot_ms, {a.roll, a.pitch, a.yaw, a.rollspeed, a.pitchspeed, a.yawspeed},
                          header, out);
}

std::size_t Encode(const LocalPositionNed& l, const FrameHeader& header, FrameBytes& out) {
  return TimeAndSixFloats(kLocalPositionNedId, l.time_boot_ms, {l.x, l.y, l.z, l.vx, l.vy, l.vz}, header, out);
}

std::size_t Encode(const GlobalPositionInt& g, const FrameHeader& header, FrameBytes& out) {
  std::array<std::uint8_t, kGlobalPositionIntLength> m{};
  WriteLittleEndian(m.data() + 0, g.time_boot_ms);
  WriteLittleEndian(m.data() + 4, g.lat_e7);
  WriteLittleEndian(m.data() + 8, g.lon_e7);
  WriteLittleEndian(m.data() + 12, g.alt_mm);
  WriteLittleEndian(m.data() + 16, g.relative_alt_mm);
  WriteLittleEndian(m.data() + 20, g.vx_cms);
  WriteLittleEndian(m.data() + 22, g.vy_cms);
  WriteLittleEndian(m.data() + 24, g.vz_cms);
  WriteLittleEndian(m.data() + 26, g.hdg_cdeg);
  return Frame(kGlobalPositionIntId, m, header, out);
}

std::size_t Encode(const SetPositionTargetLocalNed& s, const FrameHeader& header, FrameBytes& out) {
  std::array<std::uint8_t, kSetPositionTargetLength> m{};
  WriteLittleEndian(m.data(), s.time_boot_ms);
  const float fields[] = {s.x, s.y, s.z, s.vx, s.vy, s.vz, s.afx, s.afy, s.afz, s.yaw, s.yaw_rate};
  for (std::size_t i = 0; i < 11; ++i) PutFloat(m.data() + 4 + 4 * i, fields[i]);
  WriteLittleEndian(m.data() + 48, s.type_mask);
  m[50] = s.target_system;
  m[51] = s.target_component;
  m[52] = s.coordinate_frame;
  return Frame(kSetPositionTargetLocalNedId, m, header, out);
}

std::size_t Encode(const Collision& c, const FrameHeader& header, FrameBytes& out) {
  std::array<std::uint8_t, kCollisionLength> m{};
  WriteLittleEndian(m.data(), c.id);
  PutFloat(m.data() + 4, c.time_to_minimum_delta);
  PutFloat(m.data() + 8, c.altitude_minimum_delta);
  PutFloat(m.data() + 12, c.horizontal_minimum_delta);
  m[16] = static_cast<std::uint8_t>(c.src);
  m[17] = static_cast<std::uint8_t>(c.action);
  m[18] = static_cast<std::uint8_t>(c.threat_level);
  return Frame(kCollisionId, m, header, out);
}

std::optional<Heartbeat> DecodeHeartbeat(std::span<const std::uint8_t> payload, SkipReason& /*reason*/) {
  const auto m = Extended<kHeartbeatLength>(payload);
  Heartbeat h;
  h.custom_mode = ReadLittleEndian<std::uint32_t>(m.data());
  h.type = m[4];
  h.autopilot = m[5];
  h.base_mode = m[6];
  h.system_status = m[7];
  h.mavlink_version = m[8];
  return h;
}

std::optional<Attitude> DecodeAttitude(std::span<const std::uint8_t> payload, SkipReason& reason) {
  const auto m = Extended<kAttitudeLength>(payload);
  Attitude a;
  a.time_boot_ms = ReadLittleEndian<std::uint32_t>(m.data());
  if (!Floats(m.data() + 4, {&a.roll, &a.pitch, &a.yaw, &a.rollspeed, &a.pitchspeed, &a.yawspeed}, reason)) {
    return std::nullopt;
  }
  return a;
}

std::optional<LocalPositionNed> DecodeLocalPositionNed(std::span<const std::uint8_t> payload, SkipReason& reason) {
  const auto m = Extended<kLocalPositionNedLength>(payload);
  LocalPositionNed l;
  l.time_boot_ms = ReadLittleEndian<std::uint32_t>(m.data());
  if (!Floats(m.data() + 4, {&l.x, &l.y, &l.z, &l.vx, &l.vy, &l.vz}, reason)) return std::nullopt;
  return l;
}

std::optional<GlobalPositionInt> DecodeGlobalPositionInt(std::span<const std::uint8_t> payload, SkipReason& reason) {
  const auto m = Extended<kGlobalPositionIntLength>(payload);
  GlobalPositionInt g;
  g.time_boot_ms = ReadLittleEndian<std::uint32_t>(m.data() + 0);
  g.lat_e7 = ReadLittleEndian<std::int32_t>(m.data() + 4);
  g.lon_e7 = ReadLittleEndian<std::int32_t>(m.data() + 8);
  g.alt_mm = ReadLittleEndian<std::int32_t>(m.data() + 12);
  g.relative_alt_mm = ReadLittleEndian<std::int32_t>(m.data() + 16);
  g.vx_cms = ReadLittleEndian<std::int16_t>(m.data() + 20);
  g.vy_cms = ReadLittleEndian<std::int16_t>(m.data() + 22);
  g.vz_cms = ReadLittleEndian<std::int16_t>(m.data() + 24);
  g.hdg_cdeg = ReadLittleEndian<std::uint16_t>(m.data() + 26);
  const bool heading_ok = g.hdg_cdeg < 36000 || g.hdg_cdeg == 0xFFFF;
  if (std::abs(std::int64_t{g.lat_e7}) > 900000000 || std::abs(std::int64_t{g.lon_e7}) > 1800000000 || !heading_ok) {
    reason = SkipReason::kOutOfRange;
    return std::nullopt;
  }
  return g;
}

std::optional<SetPositionTargetLocalNed> DecodeSetPositionTargetLocalNed(std::span<const std::uint8_t> payload,
                                                                         SkipReason& reason) {
  const auto m = Extended<kSetPositionTargetLength>(payload);
  SetPositionTargetLocalNed s;
  s.time_boot_ms = ReadLittleEndian<std::uint32_t>(m.data());
  s.type_mask = ReadLittleEndian<std::uint16_t>(m.data() + 48);
  s.target_system = m[50];
  s.target_component = m[51];
  s.coordinate_frame = m[52];
  // Ignored fields may hold anything (senders often put NaN there); the used ones must be finite.
  float* const fields[] = {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.afx, &s.afy, &s.afz, &s.yaw, &s.yaw_rate};
  constexpr std::uint16_t kIgnoreBit[] = {kIgnoreX,  kIgnoreY,  kIgnoreZ,  kIgnoreVx,  kIgnoreVy,     kIgnoreVz,
                                          kIgnoreAx, kIgnoreAy, kIgnoreAz, kIgnoreYaw, kIgnoreYawRate};
  for (std::size_t i = 0; i < 11; ++i) {
    *fields[i] = GetFloat(m.data() + 4 + 4 * i);
    if ((s.type_mask & kIgnoreBit[i]) == 0 && !std::isfinite(*fields[i])) {
      reason = SkipReason::kNonFinite;
      return std::nullopt;
    }
  }
  // MAV_FRAME values 0 .. 21 are defined (some deprecated); anything beyond is no frame.
  if (s.coordinate_frame > 21) {
    reason = SkipReason::kOutOfRange;
    return std::nullopt;
  }
  return s;
}

std::optional<Collision> DecodeCollision(std::span<const std::uint8_t> payload, SkipReason& reason) {
  const auto m = Extended<kCollisionLength>(payload);
  Collision c;
  c.id = ReadLittleEndian<std::uint32_t>(m.data());
  if (!Floats(m.data() + 4, {&c.time_to_minimum_delta, &c.altitude_minimum_delta, &c.horizontal_minimum_delta},
              reason)) {
    return std::nullopt;
  }
  if (m[16] > 1 || m[17] > 6 || m[18] > 2) {
    reason = SkipReason::kOutOfRange;
    return std::nullopt;
  }
  c.src = static_cast<CollisionSource>(m[16]);
  c.action = static_cast<CollisionAction>(m[17]);
  c.threat_level = static_cast<ThreatLevel>(m[18]);
  return c;
}

std::size_t Encode(const WindCov& w, const FrameHeader& header, FrameBytes& out) {
  std::array<std::uint8_t, kWindCovLength> m{};
  WriteLittleEndian(m.data(), w.time_usec);
  const std::array<float, 8> fields{w.wind_x, w.wind_y, w.wind_z, w.var_horiz,
                                    w.var_vert, w.wind_alt, w.horiz_accuracy, w.vert_accuracy};
  for (std::size_t i = 0; i < fields.size(); ++i) PutFloat(m.data() + 8 + 4 * i, fields[i]);
  return Frame(kWindCovId, m, header, out);
}

std::optional<WindCov> DecodeWindCov(std::span<const std::uint8_t> payload, SkipReason& reason) {
  const auto m = Extended<kWindCovLength>(payload);
  WindCov w;
  w.time_usec = ReadLittleEndian<std::uint64_t>(m.data());
  if (!Floats(m.data() + 8, {&w.wind_x, &w.wind_y, &w.wind_z, &w.var_horiz, &w.var_vert, &w.wind_alt,
                             &w.horiz_accuracy, &w.vert_accuracy},
              reason)) {
    return std::nullopt;
  }
  return w;
}

std::optional<FrameView> DatagramReader::Next(SkipCounts& skipped) {
  const std::uint8_t* const b = bytes_.data();
  const std::size_t n = bytes_.size();
  while (at_ < n) {
    const std::size_t p = at_;
    if (b[p] != kStx && b[p] != kStx1) {
      ++at_;
      continue;
    }
    const bool header_there = n - p >= frame::HeaderLength(b[p]);
    const frame::Layout f = header_there ? frame::LayoutAt(b + p) : frame::Layout{};
    if (!header_there || n - p < f.total) {
      skipped.Add(SkipReason::kTruncated);
      at_ = n;
      break;
    }
    const std::optional<std::uint8_t> extra = CrcExtra(f.id);
    if (!extra) {
      skipped.Add(SkipReason::kUnknownId);
      const bool framed = p + f.total == n || b[p + f.total] == kStx || b[p + f.total] == kStx1;
      at_ = framed ? p + f.total : p + 1;
      continue;
    }
    if (!frame::ChecksumVerifies(b + p, f, *extra)) {
      skipped.Add(SkipReason::kBadCrc);
      at_ = p + 1;
      continue;
    }
    at_ = p + f.total;
    if (f.incompat & ~kIncompatSigned) {
      skipped.Add(SkipReason::kUnsupported);
      continue;
    }
    FrameView view;
    view.id = f.id;
    view.mavlink1 = f.v1;
    view.header = frame::SenderAt(b + p, f);
    view.payload = bytes_.subspan(p + f.header, f.length);
    return view;
  }
  return std::nullopt;
}

}  // namespace heliguard::traffic::mavlink
