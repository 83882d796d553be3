// The autopilot-side MAVLink messages: golden frames from an independent implementation, round
// trips, the decoders' range checks, and the in-place walk over a datagram's frames with
// malformed frames counted by reason.
#include <heliguard/traffic/mavlink_autopilot.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace heliguard::traffic::mavlink {
namespace {

std::vector<std::uint8_t> Bytes(const FrameBytes& f, std::size_t n) { return {f.begin(), f.begin() + n}; }

template <typename Message>
std::vector<std::uint8_t> Framed(const Message& m, const FrameHeader& header) {
  FrameBytes f;
  const std::size_t n = Encode(m, header, f);
  return Bytes(f, n);
}

// Sets the checksum of MAVLink 2 `frame` (unsigned) after a change to its header or payload.
void Rechecksum(std::vector<std::uint8_t>& frame) {
  const std::size_t len = frame[1];
  const std::uint32_t id = frame[7] | std::uint32_t{frame[8]} << 8 | std::uint32_t{frame[9]} << 16;
  const std::uint8_t extra = *CrcExtra(id);
  std::uint16_t crc = Crc(std::span(frame).subspan(1, 9 + len));
  crc = Crc(std::span(&extra, 1), crc);
  frame[10 + len] = static_cast<std::uint8_t>(crc);
  frame[11 + len] = static_cast<std::uint8_t>(crc >> 8);
}

// The one frame of `datagram`, which must verify.
FrameView OnlyFrame(const std::vector<std::uint8_t>& datagram) {
  DatagramReader reader(datagram);
  SkipCounts skipped;
  const std::optional<FrameView> f = reader.Next(skipped);
  EXPECT_TRUE(f.has_value());
  EXPECT_FALSE(reader.Next(skipped).has_value());
  EXPECT_EQ(skipped.total(), 0);
  return f.value_or(FrameView{});
}

// Golden frames from node-mavlink 2.3.0 (tests/data/mavlink_autopilot_golden.js, which says how
// to make them and what each field holds), pasted as it printed them.
const std::vector<std::uint8_t> kGoldenHeartbeat = {
    0xFD, 0x09, 0x00, 0x00, 0x07, 0x01, 0xBF, 0x00, 0x00, 0x00, 0x04, 0x03, 0x02, 0x01, 0x12, 0x08,
    0x00, 0x04, 0x03, 0xCC, 0x86};
const std::vector<std::uint8_t> kGoldenAttitude = {
    0xFD, 0x1C, 0x00, 0x00, 0x08, 0x01, 0x01, 0x1E, 0x00, 0x00, 0x40, 0xE2, 0x01, 0x00, 0x00, 0x00,
    0x00, 0x3E, 0x00, 0x00, 0x80, 0xBD, 0x00, 0x00, 0x20, 0x40, 0x00, 0x00, 0x00, 0x3F, 0x00, 0x00,
    0x80, 0xBE, 0x00, 0x00, 0x00, 0x3D, 0x0E, 0x89};
const std::vector<std::uint8_t> kGoldenLocalPosition = {
    0xFD, 0x1C, 0x00, 0x00, 0x09, 0x01, 0x01, 0x20, 0x00, 0x00, 0x6C, 0xE2, 0x01, 0x00, 0x00, 0x10,
    0x00, 0x44, 0x00, 0x00, 0xC1, 0xC2, 0x00, 0x00, 0xC8, 0xC2, 0x00, 0x00, 0xA0, 0x41, 0x00, 0x00,
    0xA0, 0x41, 0x00, 0x00, 0x00, 0xBE, 0x71, 0x15};
const std::vector<std::uint8_t> kGoldenGlobalPosition = {
    0xFD, 0x1C, 0x00, 0x00, 0x0A, 0x01, 0x01, 0x21, 0x00, 0x00, 0xD0, 0xE2, 0x01, 0x00, 0x68, 0x30,
    0xD2, 0x1C, 0x88, 0x6A, 0x06, 0x07, 0x70, 0x64, 0x08, 0x00, 0xA0, 0x86, 0x01, 0x00, 0xD0, 0x07,
    0x30, 0xF8, 0x0C, 0x00, 0x0C, 0x7B, 0xD0, 0xC9};
const std::vector<std::uint8_t> kGoldenSetpoint = {
    0xFD, 0x35, 0x00, 0x00, 0x0B, 0x01, 0xBF, 0x54, 0x00, 0x00, 0x34, 0xE3, 0x01, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0xC0, 0x00, 0x00, 0x50, 0x40, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x3F, 0x0C, 0x01, 0x01, 0x01, 0xB3,
    0x5B};
const std::vector<std::uint8_t> kGoldenCollision = {
    0xFD, 0x13, 0x00, 0x00, 0x0C, 0x01, 0xBF, 0xF7, 0x00, 0x00, 0xD4, 0x6D, 0x3C, 0x00, 0x00, 0x00,
    0x08, 0x41, 0x00, 0x00, 0xF0, 0x41, 0x00, 0x00, 0x4C, 0x41, 0x00, 0x03, 0x02, 0x41, 0x5B};

Heartbeat GoldenHeartbeat() {
  Heartbeat h;
  h.custom_mode = 0x01020304;
  return h;  // the defaults: an onboard controller, no autopilot, base mode 0, active, version 3
}

SetPositionTargetLocalNed GoldenSetpoint() {
  SetPositionTargetLocalNed s;
  s.time_boot_ms = 123700;
  s.afx = -7.5F;
  s.afy = 3.25F;
  return s;  // the defaults: acceleration only, to system 1's autopilot, MAV_FRAME_LOCAL_NED
}

Collision GoldenCollision() {
  Collision c;
  c.id = 0x3C6DD4;
  c.time_to_minimum_delta = 8.5F;
  c.altitude_minimum_delta = 30.0F;
  c.horizontal_minimum_delta = 12.75F;
  c.action = CollisionAction::kMoveHorizontally;
  c.threat_level = ThreatLevel::kHigh;
  return c;
}

TEST(MavlinkAutopilotTest, WhatTheCompanionSendsMatchesAnIndependentImplementation) {
  EXPECT_EQ(Framed(GoldenHeartbeat(), {7, 1, kComponentOnboardComputer}), kGoldenHeartbeat);
  EXPECT_EQ(Framed(GoldenSetpoint(), {11, 1, kComponentOnboardComputer}), kGoldenSetpoint);
  EXPECT_EQ(Framed(GoldenCollision(), {12, 1, kComponentOnboardComputer}), kGoldenCollision);
  EXPECT_EQ(kAccelerationOnly, 3135);  // what the golden setpoint was given, from common.xml's bits
}

TEST(MavlinkAutopilotTest, WhatTheAutopilotSendsDecodesToTheFieldsItWasGiven) {
  SkipReason reason{};
  const FrameView a = OnlyFrame(kGoldenAttitude);
  EXPECT_EQ(a.id, kAttitudeId);
  EXPECT_EQ(a.header.sequence, 8);
  const std::optional<Attitude> att = DecodeAttitude(a.payload, reason);
  ASSERT_TRUE(att);
  EXPECT_EQ(att->time_boot_ms, 123456u);
  EXPECT_EQ(att->roll, 0.125F);
  EXPECT_EQ(att->pitch, -0.0625F);
  EXPECT_EQ(att->yaw, 2.5F);
  EXPECT_EQ(att->rollspeed, 0.5F);
  EXPECT_EQ(att->pitchspeed, -0.25F);
  EXPECT_EQ(att->yawspeed, 0.03125F);

  const std::optional<LocalPositionNed> lp = DecodeLocalPositionNed(OnlyFrame(kGoldenLocalPosition).payload, reason);
  ASSERT_TRUE(lp);
  EXPECT_EQ(lp->time_boot_ms, 123500u);
  EXPECT_EQ(lp->x, 512.25F);
  EXPECT_EQ(lp->y, -96.5F);
  EXPECT_EQ(lp->z, -100.0F);
  EXPECT_EQ(lp->vx, 20.0F);
  EXPECT_EQ(lp->vy, 20.0F);
  EXPECT_EQ(lp->vz, -0.125F);

  const std::optional<GlobalPositionInt> gp = DecodeGlobalPositionInt(OnlyFrame(kGoldenGlobalPosition).payload, reason);
  ASSERT_TRUE(gp);
  EXPECT_EQ(gp->time_boot_ms, 123600u);
  EXPECT_EQ(gp->lat_e7, 483537000);
  EXPECT_EQ(gp->lon_e7, 117861000);
  EXPECT_EQ(gp->alt_mm, 550000);
  EXPECT_EQ(gp->relative_alt_mm, 100000);
  EXPECT_EQ(gp->vx_cms, 2000);
  EXPECT_EQ(gp->vy_cms, -2000);
  EXPECT_EQ(gp->vz_cms, 12);
  EXPECT_EQ(gp->hdg_cdeg, 31500);

  const std::optional<Heartbeat> hb = DecodeHeartbeat(OnlyFrame(kGoldenHeartbeat).payload, reason);
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->custom_mode, 0x01020304u);
  EXPECT_EQ(hb->type, kTypeOnboardController);
  EXPECT_EQ(hb->autopilot, kAutopilotInvalid);
  EXPECT_EQ(hb->system_status, kStateActive);
  EXPECT_EQ(hb->mavlink_version, 3);
}

TEST(MavlinkAutopilotTest, EveryMessageRoundTripsThroughItsFrame) {
  SkipReason reason{};
  // What the simulated autopilot sends, encoded here and decoded back, and the reverse.
  Attitude att{777, -0.3F, 0.2F, -3.0F, 1.0F, -2.0F, 0.1F};
  const std::optional<Attitude> a = DecodeAttitude(OnlyFrame(Framed(att, {})).payload, reason);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->time_boot_ms, att.time_boot_ms);
  EXPECT_EQ(a->yaw, att.yaw);
  EXPECT_EQ(a->yawspeed, att.yawspeed);
  const std::optional<SetPositionTargetLocalNed> s =
      DecodeSetPositionTargetLocalNed(OnlyFrame(kGoldenSetpoint).payload, reason);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->afx, -7.5F);
  EXPECT_EQ(s->afy, 3.25F);
  EXPECT_EQ(s->type_mask, kAccelerationOnly);
  EXPECT_EQ(s->coordinate_frame, kFrameLocalNed);
  const std::optional<Collision> c = DecodeCollision(OnlyFrame(kGoldenCollision).payload, reason);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->id, 0x3C6DD4u);
  EXPECT_EQ(c->horizontal_minimum_delta, 12.75F);
  EXPECT_EQ(c->action, CollisionAction::kMoveHorizontally);
  EXPECT_EQ(c->threat_level, ThreatLevel::kHigh);

  // MAVLink 2 truncates trailing zeros: a report-only, no-threat collision loses its last three
  // bytes on the wire and decodes whole.
  Collision quiet = GoldenCollision();
  quiet.action = CollisionAction::kNone;
  quiet.threat_level = ThreatLevel::kNone;
  const std::vector<std::uint8_t> quiet_frame = Framed(quiet, {});
  const FrameView q = OnlyFrame(quiet_frame);  // a view into quiet_frame
  EXPECT_EQ(q.payload.size(), 16u);
  const std::optional<Collision> back = DecodeCollision(q.payload, reason);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->threat_level, ThreatLevel::kNone);
  EXPECT_EQ(back->altitude_minimum_delta, 30.0F);

  // WIND_COV (id 231, CRC extra 105: the x25 hash of "WIND_COV uint64_t time_usec float wind_x
  // ...", computed by hand): time_usec first, then the eight floats as common.xml declares them.
  WindCov w;
  w.time_usec = 0x0102030405060708ULL;
  w.wind_x = -10.0F;
  w.wind_y = 2.5F;
  w.wind_alt = 550.0F;
  const std::vector<std::uint8_t> wind_frame = Framed(w, {});
  const FrameView wf = OnlyFrame(wind_frame);
  EXPECT_EQ(wf.id, kWindCovId);
  EXPECT_EQ(*CrcExtra(kWindCovId), 105);
  ASSERT_EQ(wf.payload.size(), 32u);  // the trailing zeros (both accuracies) truncated
  EXPECT_EQ(wf.payload[0], 0x08);
  EXPECT_EQ(wf.payload[7], 0x01);
  EXPECT_EQ(wf.payload[11], 0xC1);  // -10.0F is 0xC1200000, little-endian
  const std::optional<WindCov> wb = DecodeWindCov(wf.payload, reason);
  ASSERT_TRUE(wb);
  EXPECT_EQ(wb->time_usec, w.time_usec);
  EXPECT_EQ(wb->wind_x, -10.0F);
  EXPECT_EQ(wb->wind_y, 2.5F);
  EXPECT_EQ(wb->wind_alt, 550.0F);
  EXPECT_EQ(wb->vert_accuracy, 0.0F);

  // ADSB_VEHICLE into a caller's buffer is the frame EncodeAdsbVehicle allocates.
  AdsbVehicle v;
  v.icao_address = 0xABCDEF;
  v.callsign = "N123";
  v.flags = kValidCoords | kValidCallsign;
  FrameBytes f;
  EXPECT_EQ(Bytes(f, Encode(v, f)), EncodeAdsbVehicle(v));
}

TEST(MavlinkAutopilotTest, FieldsNoSenderMaySendAreRejectedWithTheirReason) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  SkipReason reason{};
  EXPECT_FALSE(DecodeAttitude(OnlyFrame(Framed(Attitude{1, 0.0F, nan, 0.0F, 0.0F, 0.0F, 0.0F}, {})).payload, reason));
  EXPECT_EQ(reason, SkipReason::kNonFinite);
  LocalPositionNed lp;
  lp.vz = std::numeric_limits<float>::infinity();
  reason = {};
  EXPECT_FALSE(DecodeLocalPositionNed(OnlyFrame(Framed(lp, {})).payload, reason));
  EXPECT_EQ(reason, SkipReason::kNonFinite);

  GlobalPositionInt gp;
  gp.lat_e7 = 900000001;  // beyond 90 deg
  reason = {};
  EXPECT_FALSE(DecodeGlobalPositionInt(OnlyFrame(Framed(gp, {})).payload, reason));
  EXPECT_EQ(reason, SkipReason::kOutOfRange);
  gp.lat_e7 = -900000000;
  gp.hdg_cdeg = 36000;
  EXPECT_FALSE(DecodeGlobalPositionInt(OnlyFrame(Framed(gp, {})).payload, reason));
  gp.hdg_cdeg = 0xFFFF;  // unknown: allowed
  EXPECT_TRUE(DecodeGlobalPositionInt(OnlyFrame(Framed(gp, {})).payload, reason));

  // A setpoint's ignored fields may be NaN (senders put it there); a used one may not.
  SetPositionTargetLocalNed s = GoldenSetpoint();
  s.x = s.vx = nan;
  EXPECT_TRUE(DecodeSetPositionTargetLocalNed(OnlyFrame(Framed(s, {})).payload, reason));
  s.afy = nan;
  reason = {};
  EXPECT_FALSE(DecodeSetPositionTargetLocalNed(OnlyFrame(Framed(s, {})).payload, reason));
  EXPECT_EQ(reason, SkipReason::kNonFinite);
  s = GoldenSetpoint();
  s.coordinate_frame = 22;
  EXPECT_FALSE(DecodeSetPositionTargetLocalNed(OnlyFrame(Framed(s, {})).payload, reason));
  EXPECT_EQ(reason, SkipReason::kOutOfRange);

  WindCov w;
  w.wind_y = nan;
  reason = {};
  EXPECT_FALSE(DecodeWindCov(OnlyFrame(Framed(w, {})).payload, reason));
  EXPECT_EQ(reason, SkipReason::kNonFinite);

  Collision c = GoldenCollision();
  c.action = static_cast<CollisionAction>(7);
  reason = {};
  EXPECT_FALSE(DecodeCollision(OnlyFrame(Framed(c, {})).payload, reason));
  EXPECT_EQ(reason, SkipReason::kOutOfRange);
}

TEST(MavlinkAutopilotTest, ADatagramsFramesAreFoundAmongMalformedOnesEachCountedByReason) {
  std::vector<std::uint8_t> d = {0x00, 0x11, 0x22};  // leading noise, not counted
  d.insert(d.end(), kGoldenAttitude.begin(), kGoldenAttitude.end());
  std::vector<std::uint8_t> bad = kGoldenLocalPosition;
  bad[20] ^= 0x40;  // one flipped bit: the checksum fails
  d.insert(d.end(), bad.begin(), bad.end());
  // A verified frame of a type without a known CRC extra cannot be verified: BATTERY_STATUS
  // (147) shaped, skipped whole because a marker follows it.
  std::vector<std::uint8_t> unknown = {0xFD, 0x04, 0x00, 0x00, 0x01, 0x01, 0x01, 0x93, 0x00, 0x00,
                                       0xFD, 0xFD, 0xFD, 0xFD, 0x12, 0x34};
  d.insert(d.end(), unknown.begin(), unknown.end());
  // A signed frame (a 13-byte signature after the checksum, not checked) is used; a frame with
  // another incompatibility flag is not (the flags are under the checksum: both are re-summed).
  std::vector<std::uint8_t> signed_frame = kGoldenCollision;
  signed_frame[2] = kIncompatSigned;
  Rechecksum(signed_frame);
  signed_frame.insert(signed_frame.end(), 13, 0xAB);
  d.insert(d.end(), signed_frame.begin(), signed_frame.end());
  std::vector<std::uint8_t> flagged = kGoldenCollision;
  flagged[2] = 0x02;
  Rechecksum(flagged);
  d.insert(d.end(), flagged.begin(), flagged.end());
  d.insert(d.end(), kGoldenHeartbeat.begin(), kGoldenHeartbeat.end());
  d.insert(d.end(), kGoldenSetpoint.begin(), kGoldenSetpoint.begin() + 30);  // cut off

  DatagramReader reader(d);
  SkipCounts skipped;
  std::vector<std::uint32_t> ids;
  while (const std::optional<FrameView> f = reader.Next(skipped)) ids.push_back(f->id);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{kAttitudeId, kCollisionId, kHeartbeatId}));
  EXPECT_EQ(skipped[SkipReason::kBadCrc], 1);
  EXPECT_EQ(skipped[SkipReason::kUnknownId], 1);
  EXPECT_EQ(skipped[SkipReason::kUnsupported], 1);
  EXPECT_EQ(skipped[SkipReason::kTruncated], 1);
  EXPECT_EQ(skipped.total(), 4);
}

TEST(MavlinkAutopilotTest, RandomDatagramsNeverYieldAFrameThatDoesNotVerify) {
  // 20,000 datagrams of up to 300 random bytes, a quarter of them seeded with start markers and a
  // valid frame's header: every frame returned re-encodes to the bytes it came from (its checksum
  // verified), and the walk always ends.
  std::mt19937 rng(20261220);
  std::uniform_int_distribution<int> byte(0, 255);
  long found = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::uint8_t> d(static_cast<std::size_t>(byte(rng)) + static_cast<std::size_t>(byte(rng) % 45));
    for (std::uint8_t& b : d) b = static_cast<std::uint8_t>(byte(rng));
    if (i % 4 == 0 && d.size() > 40) {
      std::copy(kGoldenAttitude.begin(), kGoldenAttitude.end(), d.begin() + static_cast<std::ptrdiff_t>(d.size() - 40));
    }
    DatagramReader reader(d);
    SkipCounts skipped;
    int frames = 0;
    while (const std::optional<FrameView> f = reader.Next(skipped)) {
      ASSERT_LT(++frames, 300);
      const std::uint8_t* start = f->payload.data() - (f->mavlink1 ? 6 : 10);
      ASSERT_GE(start, d.data());
      if (!f->mavlink1) {
        FrameBytes again;
        const std::size_t n = EncodeFrameInto(f->id, *CrcExtra(f->id), f->payload, f->header, again);
        // A payload the sender did not truncate re-encodes shorter; compare what both hold.
        if (n == 10 + f->payload.size() + 2 && start[2] == 0) {
          EXPECT_TRUE(std::equal(again.begin(), again.begin() + static_cast<std::ptrdiff_t>(n), start));
        }
      }
      ++found;
    }
  }
  EXPECT_GE(found, 5000 / 2);  // the seeded frames are found (each quarter datagram over 40 bytes holds one)
}

}  // namespace
}  // namespace heliguard::traffic::mavlink
