// MAVLink 2 ADSB_VEHICLE: the checksum's check value, golden frames from an independent
// implementation, round trips (truncated payloads, signed frames, telemetry-log times), and
// malformed input counted and skipped.
#include <heliguard/traffic/mavlink.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

namespace heliguard::traffic::mavlink {
namespace {

AdsbVehicle Sample() {
  AdsbVehicle v;
  v.icao_address = 0xA1B2C3;
  v.lat_e7 = 473977420;    // 47.397742 N
  v.lon_e7 = 85455940;     // 8.545594 E
  v.altitude_mm = 488000;  // 488 m
  v.heading_cdeg = 27050;  // 270.50 deg
  v.hor_velocity_cms = 3550;
  v.ver_velocity_cms = -250;
  v.flags = kValidCoords | kValidAltitude | kValidHeading | kValidVelocity | kValidCallsign | kVerticalVelocityValid;
  v.squawk = 7000;
  v.altitude_type = 1;
  v.callsign = "HELI7";
  v.emitter_type = 7;  // rotorcraft
  v.tslc = 1;
  v.sequence = 42;
  v.system_id = 3;
  v.component_id = 156;
  return v;
}

void ExpectSame(const AdsbVehicle& a, const AdsbVehicle& b) {
  EXPECT_EQ(a.icao_address, b.icao_address);
  EXPECT_EQ(a.lat_e7, b.lat_e7);
  EXPECT_EQ(a.lon_e7, b.lon_e7);
  EXPECT_EQ(a.altitude_mm, b.altitude_mm);
  EXPECT_EQ(a.heading_cdeg, b.heading_cdeg);
  EXPECT_EQ(a.hor_velocity_cms, b.hor_velocity_cms);
  EXPECT_EQ(a.ver_velocity_cms, b.ver_velocity_cms);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.squawk, b.squawk);
  EXPECT_EQ(a.altitude_type, b.altitude_type);
  EXPECT_EQ(a.callsign, b.callsign);
  EXPECT_EQ(a.emitter_type, b.emitter_type);
  EXPECT_EQ(a.tslc, b.tslc);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.system_id, b.system_id);
  EXPECT_EQ(a.component_id, b.component_id);
}

std::vector<AdsbVehicle> DecodeAll(const std::vector<std::uint8_t>& bytes, Decoder& d) {
  d.Feed(bytes);
  d.Finish();
  return d.TakeVehicles();
}

// CRC-16/MCRF4XX's catalogued check value: the CRC of the ASCII digits "123456789".
TEST(MavlinkTest, ChecksumCheckValue) {
  const std::string digits = "123456789";
  EXPECT_EQ(Crc(std::span(reinterpret_cast<const std::uint8_t*>(digits.data()), digits.size())), 0x6F91);
}

TEST(MavlinkTest, EncodeThenDecodeRoundTrips) {
  const AdsbVehicle v = Sample();
  const std::vector<std::uint8_t> frame = EncodeAdsbVehicle(v);
  ASSERT_GE(frame.size(), 12u);
  EXPECT_EQ(frame[0], kStx);
  EXPECT_EQ(frame[1], kAdsbVehicleLength);  // tslc = 1: nothing to truncate
  EXPECT_EQ(frame[7] | frame[8] << 8 | frame[9] << 16, 246);
  Decoder d;
  const auto got = DecodeAll(frame, d);
  ASSERT_EQ(got.size(), 1u);
  ExpectSame(got[0], v);
  EXPECT_FALSE(got[0].time_s);  // a raw stream has no clock
  EXPECT_EQ(d.decoded(), 1);
  EXPECT_EQ(d.skipped().total(), 0);

  const TrafficRecord r = ToRecord(got[0]);
  EXPECT_DOUBLE_EQ(r.latitude_deg, 47.397742);
  EXPECT_DOUBLE_EQ(r.longitude_deg, 8.545594);
  EXPECT_DOUBLE_EQ(*r.altitude_m, 488.0);
  EXPECT_DOUBLE_EQ(*r.track_deg, 270.5);
  EXPECT_DOUBLE_EQ(*r.ground_speed_mps, 35.5);
  EXPECT_DOUBLE_EQ(*r.vertical_rate_mps, -2.5);
  EXPECT_EQ(r.callsign, "HELI7");
}

// Golden frames from an independent implementation: the npm package node-mavlink 2.3.0 (message
// definitions from mavlink-mappings 1.0.21-20250824-1, generated from common.xml), run under
// node 20 by tests/data/mavlink_golden.js, which says how. It serialized one ADSB_VEHICLE with
// sequence 201, system 17, component 156 (MAV_COMP_ID_ADSB) and these fields:
//   ICAO_address 0x3C6DD4, lat -338688123 degE7, lon 1512093456 degE7, altitude 456789 mm,
//   heading 31415 cdeg, hor_velocity 4321 cm/s, ver_velocity -432 cm/s, callsign "RESCUE42",
//   emitter_type 7 (ROTOCRAFT), tslc 3 s, flags 447 (VALID_COORDS | VALID_ALTITUDE |
//   VALID_HEADING | VALID_VELOCITY | VALID_CALLSIGN | VALID_SQUAWK | VERTICAL_VELOCITY_VALID |
//   BARO_VALID), squawk 7700, altitude_type 1 (GEOMETRIC)
// as a MAVLink 2 frame, as a MAVLink 1 frame, and with tslc and emitter_type 0 as a MAVLink 2
// frame whose payload is truncated of its three trailing zeros. Each line: the header, the
// payload in field order, the checksum. The payload holds 0xFE (ver_velocity's high byte), a
// MAVLink 1 start marker that the decoder must not take for a frame.
const std::vector<std::uint8_t> kGoldenV2 = {
    0xFD, 0x26, 0x00, 0x00, 0xC9, 0x11, 0x9C, 0xF6, 0x00, 0x00,
    0xD4, 0x6D, 0x3C, 0x00, 0x85, 0x07, 0xD0, 0xEB, 0x10, 0xB7, 0x20, 0x5A, 0x55,
    0xF8, 0x06, 0x00, 0xB7, 0x7A, 0xE1, 0x10, 0x50, 0xFE, 0xBF, 0x01, 0x14, 0x1E,
    0x01, 0x52, 0x45, 0x53, 0x43, 0x55, 0x45, 0x34, 0x32, 0x00, 0x07, 0x03,
    0xC7, 0x18};
const std::vector<std::uint8_t> kGoldenV1 = {
    0xFE, 0x26, 0xC9, 0x11, 0x9C, 0xF6,
    0xD4, 0x6D, 0x3C, 0x00, 0x85, 0x07, 0xD0, 0xEB, 0x10, 0xB7, 0x20, 0x5A, 0x55,
    0xF8, 0x06, 0x00, 0xB7, 0x7A, 0xE1, 0x10, 0x50, 0xFE, 0xBF, 0x01, 0x14, 0x1E,
    0x01, 0x52, 0x45, 0x53, 0x43, 0x55, 0x45, 0x34, 0x32, 0x00, 0x07, 0x03,
    0x75, 0x35};
const std::vector<std::uint8_t> kGoldenV2Truncated = {
    0xFD, 0x23, 0x00, 0x00, 0xC9, 0x11, 0x9C, 0xF6, 0x00, 0x00,
    0xD4, 0x6D, 0x3C, 0x00, 0x85, 0x07, 0xD0, 0xEB, 0x10, 0xB7, 0x20, 0x5A, 0x55,
    0xF8, 0x06, 0x00, 0xB7, 0x7A, 0xE1, 0x10, 0x50, 0xFE, 0xBF, 0x01, 0x14, 0x1E,
    0x01, 0x52, 0x45, 0x53, 0x43, 0x55, 0x45, 0x34, 0x32,
    0x03, 0x33};

// The message given to node-mavlink, in our struct (its units are the wire's).
AdsbVehicle Golden() {
  AdsbVehicle v;
  v.icao_address = 0x3C6DD4;
  v.lat_e7 = -338688123;
  v.lon_e7 = 1512093456;
  v.altitude_mm = 456789;
  v.heading_cdeg = 31415;
  v.hor_velocity_cms = 4321;
  v.ver_velocity_cms = -432;
  v.flags = 447;
  v.squawk = 7700;
  v.altitude_type = 1;
  v.callsign = "RESCUE42";
  v.emitter_type = 7;
  v.tslc = 3;
  v.sequence = 201;
  v.system_id = 17;
  v.component_id = 156;
  return v;
}

TEST(MavlinkTest, GoldenFramesFromAnIndependentImplementation) {
  // The flag names agree with node-mavlink's bit values.
  EXPECT_EQ(kValidCoords | kValidAltitude | kValidHeading | kValidVelocity | kValidCallsign | kValidSquawk |
                kVerticalVelocityValid | kBaroValid,
            447);
  for (const auto* frame : {&kGoldenV2, &kGoldenV1}) {
    SCOPED_TRACE(frame == &kGoldenV2 ? "MAVLink 2" : "MAVLink 1");
    Decoder d;
    const auto got = DecodeAll(*frame, d);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(d.skipped().total(), 0);  // the 0xFE inside the payload is not a candidate
    const AdsbVehicle& v = got[0];
    EXPECT_EQ(v.icao_address, 0x3C6DD4u);
    EXPECT_EQ(v.lat_e7, -338688123);
    EXPECT_EQ(v.lon_e7, 1512093456);
    EXPECT_EQ(v.altitude_mm, 456789);
    EXPECT_EQ(v.heading_cdeg, 31415);
    EXPECT_EQ(v.hor_velocity_cms, 4321);
    EXPECT_EQ(v.ver_velocity_cms, -432);
    EXPECT_EQ(v.flags, 447);
    EXPECT_EQ(v.squawk, 7700);
    EXPECT_EQ(v.altitude_type, 1);
    EXPECT_EQ(v.callsign, "RESCUE42");
    EXPECT_EQ(v.emitter_type, 7);
    EXPECT_EQ(v.tslc, 3);
    EXPECT_EQ(v.sequence, 201);
    EXPECT_EQ(v.system_id, 17);
    EXPECT_EQ(v.component_id, 156);
    // In common units: degE7, mm, cdeg and cm/s scaled by 1e-7, 1e-3, 1e-2, 1e-2 (each a product
    // of an integer and a power of ten, within an ulp or two of the decimal).
    const TrafficRecord r = ToRecord(v);
    EXPECT_EQ(r.address, 0x3C6DD4u);
    EXPECT_DOUBLE_EQ(r.latitude_deg, -33.8688123);
    EXPECT_DOUBLE_EQ(r.longitude_deg, 151.2093456);
    ASSERT_TRUE(r.altitude_m && r.track_deg && r.ground_speed_mps && r.vertical_rate_mps);
    EXPECT_DOUBLE_EQ(*r.altitude_m, 456.789);
    EXPECT_DOUBLE_EQ(*r.track_deg, 314.15);
    EXPECT_DOUBLE_EQ(*r.ground_speed_mps, 43.21);
    EXPECT_DOUBLE_EQ(*r.vertical_rate_mps, -4.32);
    EXPECT_EQ(r.callsign, "RESCUE42");
  }
  // Our encoder writes MAVLink 2 only: byte for byte the same frames, truncation included.
  EXPECT_EQ(EncodeAdsbVehicle(Golden()), kGoldenV2);
  AdsbVehicle quiet = Golden();
  quiet.tslc = 0;
  quiet.emitter_type = 0;
  EXPECT_EQ(EncodeAdsbVehicle(quiet), kGoldenV2Truncated);
  Decoder d;
  const auto got = DecodeAll(kGoldenV2Truncated, d);
  ASSERT_EQ(got.size(), 1u);
  ExpectSame(got[0], quiet);
}

// MAVLink 2 drops trailing zero bytes of a payload; the receiver zero-extends.
TEST(MavlinkTest, TruncatedPayloadIsZeroExtended) {
  AdsbVehicle v = Sample();
  v.tslc = 0;
  v.emitter_type = 0;
  v.callsign = "AB";  // bytes 29..35 of the payload are zero too
  const auto frame = EncodeAdsbVehicle(v);
  EXPECT_EQ(frame[1], 29u);  // up to and including the callsign's 'B' at offset 28
  Decoder d;
  const auto got = DecodeAll(frame, d);
  ASSERT_EQ(got.size(), 1u);
  ExpectSame(got[0], v);
}

// Found by the fuzzer: a sender that fills all nine callsign bytes. The ninth is the
// terminator; the callsign keeps eight characters (and re-encodes).
TEST(MavlinkTest, NineCallsignBytesGiveEightCharacters) {
  const std::vector<std::uint8_t> frame = EncodeAdsbVehicle(Sample());
  std::vector<std::uint8_t> payload(frame.begin() + 10, frame.end() - 2);
  for (std::size_t i = 27; i < 36; ++i) payload[i] = 'A';
  Decoder d;
  const auto got = DecodeAll(EncodeFrame(kAdsbVehicleId, kAdsbVehicleCrcExtra, payload), d);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].callsign, "AAAAAAAA");
  EXPECT_NO_THROW(EncodeAdsbVehicle(got[0]));
}

TEST(MavlinkTest, InvalidFieldsAreLeftOutOfTheRecord) {
  AdsbVehicle v = Sample();
  v.flags = kValidCoords;
  const TrafficRecord r = ToRecord(v);
  EXPECT_FALSE(r.altitude_m || r.track_deg || r.ground_speed_mps || r.vertical_rate_mps);
  EXPECT_TRUE(r.callsign.empty());
  v.flags = 0;
  EXPECT_FALSE(HasPosition(v));
}

// The 13-byte signature (incompatibility flag 0x01) is accepted unverified; any other
// incompatibility flag makes the frame unsupported. The flag byte is under the checksum.
std::vector<std::uint8_t> WithIncompatFlags(std::vector<std::uint8_t> frame, std::uint8_t flags) {
  const std::size_t len = frame[1];
  frame[2] = flags;
  std::uint16_t crc = Crc(std::span(frame).subspan(1, 9 + len));
  const std::uint8_t extra = kAdsbVehicleCrcExtra;
  crc = Crc(std::span(&extra, 1), crc);
  frame[10 + len] = static_cast<std::uint8_t>(crc & 0xFF);
  frame[11 + len] = static_cast<std::uint8_t>(crc >> 8);
  if (flags & kIncompatSigned) frame.insert(frame.end(), 13, 0x5A);
  return frame;
}

TEST(MavlinkTest, SignedFramesAreAcceptedAndUnknownFlagsAreNot) {
  Decoder d;
  auto got = DecodeAll(WithIncompatFlags(EncodeAdsbVehicle(Sample()), kIncompatSigned), d);
  ASSERT_EQ(got.size(), 1u);
  ExpectSame(got[0], Sample());
  Decoder e;
  got = DecodeAll(WithIncompatFlags(EncodeAdsbVehicle(Sample()), 0x02), e);
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(e.skipped()[SkipReason::kUnsupported], 1);
}

TEST(MavlinkTest, TelemetryLogTimesAreRead) {
  std::vector<std::uint8_t> log;
  AppendTlog(log, 1700000000123456ull, EncodeAdsbVehicle(Sample()));
  AppendTlog(log, 1700000001000000ull, EncodeAdsbVehicle(Sample()));
  Decoder d;
  const auto got = DecodeAll(log, d);
  ASSERT_EQ(got.size(), 2u);
  ASSERT_TRUE(got[0].time_s && got[1].time_s);
  EXPECT_NEAR(*got[0].time_s, 1700000000.123456, 1e-6);
  EXPECT_NEAR(*got[1].time_s, 1700000001.0, 1e-6);
  // Read as a raw stream, the same bytes give the frames without times.
  Decoder raw(Framing::kRaw);
  const auto untimed = DecodeAll(log, raw);
  ASSERT_EQ(untimed.size(), 2u);
  EXPECT_FALSE(untimed[0].time_s || untimed[1].time_s);
  // A log that does not start with a record is not detected as one, but can be declared.
  std::vector<std::uint8_t> late = {0x55, 0x55};
  late.insert(late.end(), log.begin(), log.end());
  Decoder detect, declared(Framing::kTlog);
  EXPECT_FALSE(DecodeAll(late, detect).at(0).time_s);
  EXPECT_EQ(detect.framing(), Framing::kRaw);
  EXPECT_NEAR(*DecodeAll(late, declared).at(1).time_s, 1700000001.0, 1e-6);
}

// Bytes fed one at a time decode exactly as the whole stream at once.
TEST(MavlinkTest, StreamingByteByByteEqualsWhole) {
  std::vector<std::uint8_t> log;
  for (int i = 0; i < 5; ++i) {
    AdsbVehicle v = Sample();
    v.sequence = static_cast<std::uint8_t>(i);
    v.lat_e7 += i * 1000;
    AppendTlog(log, 1700000000000000ull + static_cast<std::uint64_t>(i) * 500000ull, EncodeAdsbVehicle(v));
  }
  Decoder whole, bytes(Framing::kDetect, 16);  // compacting its buffer every 16 bytes
  const auto a = DecodeAll(log, whole);
  for (std::uint8_t b : log) bytes.Feed(std::span(&b, 1));
  bytes.Finish();
  const auto b = bytes.TakeVehicles();
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), 5u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ExpectSame(a[i], b[i]);
    EXPECT_EQ(a[i].time_s, b[i].time_s);
  }
}

TEST(MavlinkTest, MalformedInputIsCountedAndAValidFrameAfterGarbageIsFound) {
  std::vector<std::uint8_t> stream = {0x00, 0xFD, 0xFD, 0x01};  // garbage with start markers
  auto bad_crc = EncodeAdsbVehicle(Sample());
  bad_crc[bad_crc.size() - 1] ^= 0x40;
  stream.insert(stream.end(), bad_crc.begin(), bad_crc.end());
  // A verifiable, undecoded message; its last 8 bytes happen to read as a 2023 .tlog time, which
  // must not turn this raw stream into a log.
  const std::uint8_t heartbeat[9] = {0, 0, 0, 0, 6, 8, 0x51, 4, 3};
  const auto hb = EncodeFrame(0, 50, heartbeat);
  stream.insert(stream.end(), hb.begin(), hb.end());
  AdsbVehicle far = Sample();
  far.lat_e7 = 910000000;  // 91 deg
  const auto out_of_range = EncodeAdsbVehicle(far);
  stream.insert(stream.end(), out_of_range.begin(), out_of_range.end());
  const auto good = EncodeAdsbVehicle(Sample());
  stream.insert(stream.end(), good.begin(), good.end());
  stream.insert(stream.end(), good.begin(), good.begin() + 20);  // cut off by the end of the stream
  Decoder d;
  const auto got = DecodeAll(stream, d);
  ASSERT_EQ(got.size(), 1u);
  ExpectSame(got[0], Sample());
  EXPECT_EQ(d.skipped()[SkipReason::kBadCrc], 1);
  EXPECT_EQ(d.skipped()[SkipReason::kOutOfRange], 1);
  EXPECT_EQ(d.skipped()[SkipReason::kTruncated], 1);
  // The heartbeat is one unknown_id; the garbage's start markers add what they add, the same
  // with or without the heartbeat.
  std::vector<std::uint8_t> without = stream;
  const auto at = std::search(without.begin(), without.end(), hb.begin(), hb.end());
  ASSERT_NE(at, without.end());
  without.erase(at, at + static_cast<std::ptrdiff_t>(hb.size()));
  Decoder e;
  DecodeAll(without, e);
  EXPECT_EQ(d.skipped()[SkipReason::kUnknownId], e.skipped()[SkipReason::kUnknownId] + 1);
}

// A MAVLink 1 frame, built by hand: 0xFE, len, seq, sysid, compid, id, payload, checksum.
std::vector<std::uint8_t> Frame1(std::uint8_t id, std::uint8_t extra, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> f(6 + payload.size());
  f[0] = kStx1, f[1] = static_cast<std::uint8_t>(payload.size()), f[2] = 7, f[3] = 3, f[4] = 156, f[5] = id;
  std::copy(payload.begin(), payload.end(), f.begin() + 6);
  std::uint16_t crc = Crc(std::span(f).subspan(1));
  crc = Crc(std::span(&extra, 1), crc);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  return f;
}

std::vector<std::uint8_t> Payload(const AdsbVehicle& v) {
  const auto frame = EncodeAdsbVehicle(v);
  std::vector<std::uint8_t> p(frame.begin() + 10, frame.end() - 2);
  p.resize(kAdsbVehicleLength, 0);
  return p;
}

TEST(MavlinkTest, MavlinkOneFramesAreDecodedToo) {
  Decoder d;
  auto stream = Frame1(246, kAdsbVehicleCrcExtra, Payload(Sample()));
  auto short_payload = Payload(Sample());
  short_payload.resize(30);  // MAVLink 1 sends whole payloads
  const auto bad = Frame1(246, kAdsbVehicleCrcExtra, short_payload);
  stream.insert(stream.end(), bad.begin(), bad.end());
  const auto got = DecodeAll(stream, d);
  ASSERT_EQ(got.size(), 1u);
  AdsbVehicle want = Sample();
  want.sequence = 7;
  want.system_id = 3;
  want.component_id = 156;
  ExpectSame(got[0], want);
  EXPECT_EQ(d.skipped()[SkipReason::kBadLength], 1);
}

// A log whose first record is a message this decoder cannot verify (VFR_HUD, id 74) is still
// read as a log, and that record is skipped whole, once.
TEST(MavlinkTest, LogStartingWithAnUnverifiableMessage) {
  std::vector<std::uint8_t> log;
  const std::vector<std::uint8_t> vfr_hud(20, 0xFD);  // start markers inside, to be skipped with it
  AppendTlog(log, 1700000000000000ull, EncodeFrame(74, 20, vfr_hud));
  AppendTlog(log, 1700000000500000ull, EncodeAdsbVehicle(Sample()));
  AppendTlog(log, 1700000001000000ull, Frame1(30, 39, std::vector<std::uint8_t>(28, 1)));  // MAVLink 1 ATTITUDE
  AppendTlog(log, 1700000001500000ull, EncodeAdsbVehicle(Sample()));
  Decoder d;
  const auto got = DecodeAll(log, d);
  EXPECT_EQ(d.framing(), Framing::kTlog);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_NEAR(*got[0].time_s, 1700000000.5, 1e-6);
  EXPECT_NEAR(*got[1].time_s, 1700000001.5, 1e-6);
  EXPECT_EQ(d.skipped()[SkipReason::kUnknownId], 2);  // VFR_HUD and ATTITUDE, once each
  EXPECT_EQ(d.skipped().total(), 2);
}

// A frame cut off by the end of the stream is one truncated frame, whatever start markers its
// bytes contain.
TEST(MavlinkTest, ATruncatedFrameIsCountedOnce) {
  AdsbVehicle v = Sample();
  v.icao_address = 0xFDFDFD;
  v.lat_e7 = static_cast<std::int32_t>(0x00FDFDFD);
  const auto frame = EncodeAdsbVehicle(v);
  const std::vector<std::uint8_t> cut(frame.begin(), frame.end() - 3);
  Decoder d;
  EXPECT_TRUE(DecodeAll(cut, d).empty());
  EXPECT_EQ(d.skipped()[SkipReason::kTruncated], 1);
}

TEST(MavlinkTest, UnverifiableIdsAreCountedAndSkipped) {
  const std::uint8_t payload[4] = {1, 2, 3, 4};
  auto stream = EncodeFrame(12345, 0x77, payload);  // not a message whose CRC extra is known here
  const auto good = EncodeAdsbVehicle(Sample());
  stream.insert(stream.end(), good.begin(), good.end());
  Decoder d;
  EXPECT_EQ(DecodeAll(stream, d).size(), 1u);
  EXPECT_EQ(d.skipped()[SkipReason::kUnknownId], 1);
}

TEST(MavlinkTest, HeadingAndAltitudeTypeOutOfRangeAreSkipped) {
  for (int which = 0; which < 3; ++which) {
    AdsbVehicle v = Sample();
    if (which == 0) v.heading_cdeg = 36000;
    if (which == 1) v.altitude_type = 2;
    if (which == 2) v.altitude_mm = 200000000;  // 200 km
    Decoder d;
    EXPECT_TRUE(DecodeAll(EncodeAdsbVehicle(v), d).empty()) << which;
    EXPECT_EQ(d.skipped()[SkipReason::kOutOfRange], 1) << which;
  }
}

// 300 kB of seeded noise, then a valid frame: nothing crashes, the frame is found past the
// decoder's internal compaction (every 64 KiB), and the noise decodes nothing. Each start
// marker (0xFD or 0xFE, 2 in 256 bytes: 2354 here) is a candidate, counted once: a MAVLink 2
// candidate carries a known id with probability 12 / 2^24 and a MAVLink 1 one with 12 / 256 (58
// here); only those have a checksum to verify, which a random frame passes with probability
// 2^-16, so the chance that any candidate passes is about 58 / 65536 = 0.09%. With the seed
// fixed the outcome is fixed: the 58 fail their checksum, the rest are unknown_id, and the last
// candidate runs past the end of the stream (truncated).
TEST(MavlinkTest, RandomBytesAreSafe) {
  std::mt19937_64 rng(11);
  std::vector<std::uint8_t> noise(300000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  const long markers = std::count_if(noise.begin(), noise.end(), [](std::uint8_t b) { return b == kStx || b == kStx1; });
  ASSERT_EQ(markers, 2354);
  Decoder alone;
  EXPECT_TRUE(DecodeAll(noise, alone).empty());
  EXPECT_EQ(alone.decoded(), 0);
  EXPECT_EQ(alone.skipped()[SkipReason::kBadCrc], 58);
  EXPECT_EQ(alone.skipped()[SkipReason::kUnknownId], 2295);
  EXPECT_EQ(alone.skipped()[SkipReason::kTruncated], 1);
  EXPECT_EQ(alone.skipped().total(), markers);

  const auto good = EncodeAdsbVehicle(Sample());
  noise.insert(noise.end(), good.begin(), good.end());
  Decoder d;
  const auto got = DecodeAll(noise, d);
  ASSERT_EQ(got.size(), 1u);
  ExpectSame(got[0], Sample());
  EXPECT_EQ(d.decoded(), 1);
  // The same candidates, counted the same: the last one still claims more bytes than follow.
  EXPECT_EQ(d.skipped()[SkipReason::kBadCrc], 58);
  EXPECT_EQ(d.skipped()[SkipReason::kUnknownId], 2295);
  EXPECT_EQ(d.skipped()[SkipReason::kTruncated], 1);
  EXPECT_EQ(d.skipped().total(), markers);
}

TEST(MavlinkTest, AnEmptyPayloadDecodesAsZeros) {
  SkipReason reason{};
  const auto v = DecodeAdsbVehicle({}, reason);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->flags, 0);
  EXPECT_FALSE(HasPosition(*v));
}

TEST(MavlinkTest, EncoderRejectsWhatDoesNotFit) {
  AdsbVehicle v = Sample();
  v.callsign = "NINECHARS";
  EXPECT_THROW(EncodeAdsbVehicle(v), std::invalid_argument);
  const std::vector<std::uint8_t> big(256, 1);
  EXPECT_THROW(EncodeFrame(1, 0, big), std::invalid_argument);
  EXPECT_THROW(EncodeFrame(1 << 24, 0, std::vector<std::uint8_t>{1}), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::traffic::mavlink
