// GDL90: the specification's example traffic report, round trips, byte stuffing at every
// position, and malformed input counted and skipped.
#include <heliguard/traffic/gdl90.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <span>
#include <vector>

namespace heliguard::traffic::gdl90 {
namespace {

// GDL90 Rev A, §3.5.4: the example Traffic Report (message ID 0x14 and its 27 bytes).
const std::vector<std::uint8_t> kSpecExample = {0x14, 0x00, 0xAB, 0x45, 0x49, 0x1F, 0xEF, 0x15, 0xA8, 0x89,
                                                0x78, 0x0F, 0x09, 0xA9, 0x07, 0xB0, 0x01, 0x20, 0x01, 0x4E,
                                                0x38, 0x32, 0x35, 0x56, 0x20, 0x20, 0x20, 0x00};

TEST(Gdl90Test, SpecificationExampleTrafficReport) {
  Decoder d;
  d.Feed(Frame(kSpecExample));
  const std::vector<TrafficReport> got = d.TakeTraffic();
  ASSERT_EQ(got.size(), 1u);
  const TrafficReport& r = got[0];
  EXPECT_FALSE(r.ownship);
  EXPECT_EQ(r.address, 0xAB4549u);
  // The specification prints the coordinates the example was encoded from; a 24-bit semicircle
  // is 180 / 2^23 = 2.15e-5 deg, so the decoded values agree within one unit.
  EXPECT_NEAR(r.latitude_deg, 44.90708, 2.15e-5);
  EXPECT_NEAR(r.longitude_deg, -122.99488, 2.15e-5);
  ASSERT_TRUE(r.pressure_altitude_ft);
  EXPECT_EQ(*r.pressure_altitude_ft, 5000.0);
  EXPECT_EQ(r.nic, 10);
  EXPECT_EQ(r.nacp, 9);
  ASSERT_TRUE(r.horizontal_velocity_kt && r.vertical_velocity_fpm);
  EXPECT_EQ(*r.horizontal_velocity_kt, 123.0);
  EXPECT_EQ(*r.vertical_velocity_fpm, 64.0);
  EXPECT_EQ(r.track_deg, 45.0);
  EXPECT_EQ(r.emitter_category, 1);  // light
  EXPECT_EQ(r.callsign, "N825V");
  EXPECT_EQ(d.decoded(), 1);
}

// GDL90 Rev A, §2.2.4: the example Heartbeat frame, flags, CRC and all.
TEST(Gdl90Test, SpecificationExampleHeartbeatFrame) {
  const std::vector<std::uint8_t> frame = {0x7E, 0x00, 0x81, 0x41, 0xDB, 0xD0, 0x08, 0x02, 0xB3, 0x8B, 0x7E};
  Decoder d;
  d.Feed(frame);
  const auto beats = d.TakeHeartbeats();
  ASSERT_EQ(beats.size(), 1u);
  EXPECT_EQ(beats[0].status1, 0x81);
  EXPECT_TRUE(beats[0].utc_ok());
  EXPECT_EQ(beats[0].timestamp_s, 0xD0DBu);  // 14:51:07 UTC
  EXPECT_EQ(beats[0].message_counts, 0x0802);
  EXPECT_EQ(Frame(EncodeHeartbeat(beats[0])), frame);
  EXPECT_EQ(d.clock(), 53467.0);
}

TEST(Gdl90Test, EncodeThenDecodeRoundTrips) {
  SkipReason reason;
  const TrafficReport spec = *DecodeTraffic(kSpecExample, reason);
  EXPECT_EQ(EncodeTraffic(spec), kSpecExample);
  TrafficReport r;
  r.ownship = true;
  r.address = 0x7E7D7E;  // needs stuffing
  r.latitude_deg = -33.5;
  r.longitude_deg = 151.25;
  r.pressure_altitude_ft = -1000.0;
  r.vertical_velocity_fpm = -640.0;
  r.track_deg = 270.0;
  r.callsign = "HELI1";
  Decoder d;
  d.Feed(Frame(EncodeTraffic(r)));
  const auto got = d.TakeTraffic();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0].ownship);
  EXPECT_EQ(got[0].address, r.address);
  EXPECT_NEAR(got[0].latitude_deg, r.latitude_deg, 2.2e-5);
  EXPECT_NEAR(got[0].longitude_deg, r.longitude_deg, 2.2e-5);
  EXPECT_EQ(got[0].pressure_altitude_ft, r.pressure_altitude_ft);
  EXPECT_FALSE(got[0].horizontal_velocity_kt);  // "no data" survives
  EXPECT_EQ(got[0].vertical_velocity_fpm, r.vertical_velocity_fpm);
  EXPECT_EQ(got[0].track_deg, 270.0);
  EXPECT_EQ(got[0].callsign, "HELI1");
}

// Every byte of the message in turn set to 0x7E and to 0x7D (with the CRC recomputed): the
// stuffing round-trips wherever the special byte falls in the message (the CRC bytes: below).
TEST(Gdl90Test, ByteStuffingAtEveryPosition) {
  for (std::size_t pos = 1; pos < kSpecExample.size(); ++pos) {
    for (std::uint8_t special : {std::uint8_t{0x7E}, std::uint8_t{0x7D}}) {
      std::vector<std::uint8_t> m = kSpecExample;
      m[pos] = special;
      SkipReason reason;
      const auto expected = DecodeTraffic(m, reason);
      Decoder d;
      d.Feed(Frame(m));
      const auto got = d.TakeTraffic();
      if (!expected) {  // e.g. a latitude byte that makes |lat| > 90: skipped as out of range
        EXPECT_TRUE(got.empty());
        continue;
      }
      ASSERT_EQ(got.size(), 1u) << "position " << pos;
      EXPECT_EQ(EncodeTraffic(got[0]), EncodeTraffic(*expected)) << "position " << pos;
    }
  }
}

// The CRC bytes need stuffing too: a callsign found by search makes each CRC byte in turn a
// flag or an escape byte.
TEST(Gdl90Test, ByteStuffingOfTheCrc) {
  int found = 0;
  for (int crc_byte = 0; crc_byte < 2; ++crc_byte) {
    for (std::uint8_t special : {std::uint8_t{0x7E}, std::uint8_t{0x7D}}) {
      std::vector<std::uint8_t> m = kSpecExample;
      bool hit = false;
      for (int a = 0x20; a < 0x7F && !hit; ++a) {
        for (int b = 0x20; b < 0x7F && !hit; ++b) {
          m[25] = static_cast<std::uint8_t>(a);
          m[26] = static_cast<std::uint8_t>(b);
          const std::uint16_t crc = Crc(m);
          hit = (crc_byte == 0 ? (crc & 0xFF) : (crc >> 8)) == special;
        }
      }
      ASSERT_TRUE(hit) << "no callsign puts " << int{special} << " in CRC byte " << crc_byte;
      ++found;
      const std::vector<std::uint8_t> f = Frame(m);
      EXPECT_EQ(f.size(), 1 + 28 + 2 + 1 + 1u);  // one byte stuffed, none in the message (printable callsign)
      Decoder d;
      d.Feed(f);
      const auto got = d.TakeTraffic();
      ASSERT_EQ(got.size(), 1u);
      EXPECT_EQ(EncodeTraffic(got[0]), m);
    }
  }
  EXPECT_EQ(found, 4);
}

TEST(Gdl90Test, MalformedInputIsCountedAndAValidFrameAfterGarbageIsFound) {
  std::vector<std::uint8_t> stream = {0x01, 0x02, 0x7D, 0x7E};  // garbage, then a flag
  std::vector<std::uint8_t> bad_crc = Frame(kSpecExample);
  bad_crc[bad_crc.size() - 2] ^= 0x01;
  stream.insert(stream.end(), bad_crc.begin(), bad_crc.end());
  stream.insert(stream.end(), {0x7E, 0x14, 0x00, 0x7E});  // truncated
  const std::vector<std::uint8_t> unknown = {0x65, 0x01, 0x02};
  const auto f_unknown = Frame(unknown);
  stream.insert(stream.end(), f_unknown.begin(), f_unknown.end());
  const std::vector<std::uint8_t> short_traffic(kSpecExample.begin(), kSpecExample.begin() + 20);
  const auto f_short = Frame(short_traffic);
  stream.insert(stream.end(), f_short.begin(), f_short.end());
  const auto good = Frame(kSpecExample);
  stream.insert(stream.end(), good.begin(), good.end());
  Decoder d;
  d.Feed(stream);
  EXPECT_EQ(d.TakeTraffic().size(), 1u);
  EXPECT_EQ(d.skipped()[SkipReason::kBadCrc], 1);
  EXPECT_EQ(d.skipped()[SkipReason::kTruncated], 1);
  EXPECT_EQ(d.skipped()[SkipReason::kUnknownId], 1);
  EXPECT_EQ(d.skipped()[SkipReason::kBadLength], 1);
}

// 200 kB of seeded noise decodes nothing, and every frame in it is counted once. In noise a
// flag (0x7E) comes once in 256 bytes, so it holds ~780 frames; each of 3 bytes or more has its
// 16-bit CRC checked, which a random frame passes with probability 2^-16, so the chance that any
// of them passes is about 740 / 65536 = 1.1%, and one that did would still need a known ID with
// that message's exact length to decode. With the seed fixed the outcome is fixed: none passes,
// and the counts below are exact. Independently of the decoder, the test counts the frames:
// the non-empty runs of bytes between two flags (and the open one after the last flag, which
// Finish counts as truncated). Frames of more than 1024 bytes, which noise has when flags are
// far apart, are bad_length; frames under 3 bytes or ending in an escape are truncated.
TEST(Gdl90Test, RandomBytesAreSafe) {
  std::mt19937_64 rng(3);
  std::vector<std::uint8_t> noise(200000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  long frames = 0, run = -1;  // run: bytes since the last flag, -1 before the first
  for (std::uint8_t b : noise) {
    if (b == 0x7E) {
      if (run > 0) ++frames;
      run = 0;
    } else if (run >= 0) {
      ++run;
    }
  }
  ASSERT_EQ(frames, 760);
  ASSERT_GT(run, 0);  // the noise ends inside a frame
  Decoder d;
  d.Feed(noise);
  EXPECT_EQ(d.decoded(), 0);
  EXPECT_TRUE(d.TakeTraffic().empty());
  EXPECT_TRUE(d.TakeHeartbeats().empty());
  EXPECT_FALSE(d.clock());
  EXPECT_EQ(d.skipped()[SkipReason::kBadCrc], 740);
  EXPECT_EQ(d.skipped()[SkipReason::kBadLength], 14);
  EXPECT_EQ(d.skipped()[SkipReason::kTruncated], 6);
  EXPECT_EQ(d.skipped().total(), frames);  // nothing else: no unknown_id, no out_of_range
  d.Finish();
  EXPECT_EQ(d.skipped()[SkipReason::kTruncated], 7);
  EXPECT_EQ(d.skipped().total(), frames + 1);
  // The decoder is not left stuck: a valid frame after the noise is decoded.
  d.Feed(Frame(kSpecExample));
  EXPECT_EQ(d.TakeTraffic().size(), 1u);
  EXPECT_EQ(d.decoded(), 1);
  EXPECT_EQ(d.skipped().total(), frames + 1);
}

// Reports take the clock of the last Heartbeat with "UTC OK"; before one they have no time;
// a timestamp that jumps back by more than 12 h is the next day.
TEST(Gdl90Test, HeartbeatsGiveTheClockAcrossMidnight) {
  std::vector<std::uint8_t> stream;
  auto add = [&stream](const std::vector<std::uint8_t>& message) {
    const auto f = Frame(message);
    stream.insert(stream.end(), f.begin(), f.end());
  };
  add(kSpecExample);
  Heartbeat h;
  h.status2 = 0x01;  // UTC OK
  h.timestamp_s = 86399;  // 23:59:59, bit 16 set
  add(EncodeHeartbeat(h));
  add(kSpecExample);
  h.timestamp_s = 2;
  add(EncodeHeartbeat(h));
  add(kSpecExample);
  h.status2 = 0x00;  // UTC not OK: the clock is kept, not updated
  h.timestamp_s = 500;
  add(EncodeHeartbeat(h));
  add(kSpecExample);
  Decoder d;
  d.Feed(stream);
  const auto got = d.TakeTraffic();
  ASSERT_EQ(got.size(), 4u);
  EXPECT_FALSE(got[0].time_s);
  EXPECT_EQ(got[1].time_s, 86399.0);
  EXPECT_EQ(got[2].time_s, 86402.0);
  EXPECT_EQ(got[3].time_s, 86402.0);
  const auto beats = d.TakeHeartbeats();
  ASSERT_EQ(beats.size(), 3u);
  EXPECT_EQ(beats[0].timestamp_s, 86399u);
  EXPECT_EQ(d.decoded(), 7);
}

TEST(Gdl90Test, RecordInCommonUnits) {
  SkipReason reason;
  const TrafficReport spec = *DecodeTraffic(kSpecExample, reason);
  EXPECT_TRUE(HasPosition(spec));
  const TrafficRecord r = ToRecord(spec);
  EXPECT_EQ(r.address, 0xAB4549u);
  EXPECT_DOUBLE_EQ(*r.altitude_m, 5000.0 * 0.3048);
  EXPECT_DOUBLE_EQ(*r.ground_speed_mps, 123.0 * 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(*r.vertical_rate_mps, 64.0 * 0.3048 / 60.0);
  EXPECT_EQ(r.track_deg, 45.0);
  EXPECT_FALSE(r.on_ground);
  TrafficReport none = spec;
  none.latitude_deg = none.longitude_deg = 0.0;
  none.nic = 0;
  EXPECT_FALSE(HasPosition(none));
}

TEST(Gdl90Test, HeadingIsNotACourse) {
  SkipReason reason;
  TrafficReport r = *DecodeTraffic(kSpecExample, reason);
  for (std::uint8_t tt : {0, 2, 3}) {
    r.misc = static_cast<std::uint8_t>((r.misc & 0x0C) | tt);
    EXPECT_FALSE(ToRecord(r).track_deg) << int{tt};
  }
  r.address_type = 1;
  EXPECT_TRUE(ToRecord(r).self_assigned);
}

TEST(Gdl90Test, EncoderRejectsFieldsThatDoNotFit) {
  {
    TrafficReport edge;
    edge.longitude_deg = 180.0;  // the same as -180
    SkipReason reason;
    EXPECT_EQ(DecodeTraffic(EncodeTraffic(edge), reason)->longitude_deg, -180.0);
    edge.track_deg = NAN;
    EXPECT_THROW(EncodeTraffic(edge), std::invalid_argument);
    edge.track_deg = 0.0;
    edge.horizontal_velocity_kt = 4094.6;  // rounds to 0xFFF, which means "no data"
    EXPECT_THROW(EncodeTraffic(edge), std::invalid_argument);
  }
  TrafficReport r;
  r.address = 0x1000000;
  EXPECT_THROW(EncodeTraffic(r), std::invalid_argument);
  r.address = 1;
  r.callsign = "NINECHARS";
  EXPECT_THROW(EncodeTraffic(r), std::invalid_argument);
}

// What a datagram's messages decode to, by the DatagramReader and the message decoders, in the
// stream Decoder's terms: reports, heartbeats and skip counts (an unknown ID and a message whose
// fields do not decode are counted as the stream Decoder counts them).
struct Decoded {
  long traffic = 0, heartbeats = 0;
  SkipCounts skipped;
};

Decoded ViaDatagram(std::span<const std::uint8_t> datagram) {
  Decoded out;
  DatagramReader reader(datagram);
  while (const std::optional<std::span<const std::uint8_t>> m = reader.Next(out.skipped)) {
    SkipReason reason = SkipReason::kUnknownId;
    if ((*m)[0] == kTrafficReport || (*m)[0] == kOwnshipReport) {
      if (DecodeTraffic(*m, reason)) {
        ++out.traffic;
        continue;
      }
    } else if ((*m)[0] == kHeartbeat) {
      if (DecodeHeartbeat(*m, reason)) {
        ++out.heartbeats;
        continue;
      }
    }
    out.skipped.Add(reason);
  }
  return out;
}

void ExpectAsTheStreamDecoder(std::span<const std::uint8_t> bytes) {
  Decoder d;
  d.Feed(bytes);
  d.Finish();
  const Decoded got = ViaDatagram(bytes);
  EXPECT_EQ(got.traffic, static_cast<long>(d.TakeTraffic().size()));
  EXPECT_EQ(got.heartbeats, static_cast<long>(d.TakeHeartbeats().size()));
  for (std::size_t r = 0; r < static_cast<std::size_t>(SkipReason::kCount); ++r) {
    EXPECT_EQ(got.skipped[static_cast<SkipReason>(r)], d.skipped()[static_cast<SkipReason>(r)])
        << SkipReasonName(static_cast<SkipReason>(r));
  }
}

TEST(Gdl90DatagramTest, ADatagramDecodesAsTheStreamDecoderDecodesIt) {
  // The malformed frames of the stream test, a Heartbeat and an Ownship Report, in one datagram.
  std::vector<std::uint8_t> d = {0x01, 0x02, 0x7D, 0x7E};
  std::vector<std::uint8_t> bad_crc = Frame(kSpecExample);
  bad_crc[bad_crc.size() - 2] ^= 0x01;
  d.insert(d.end(), bad_crc.begin(), bad_crc.end());
  d.insert(d.end(), {0x7E, 0x14, 0x00, 0x7E});
  const auto f_unknown = Frame(std::vector<std::uint8_t>{0x65, 0x01, 0x02});
  d.insert(d.end(), f_unknown.begin(), f_unknown.end());
  const auto f_short = Frame(std::vector<std::uint8_t>(kSpecExample.begin(), kSpecExample.begin() + 20));
  d.insert(d.end(), f_short.begin(), f_short.end());
  Heartbeat h;
  h.status2 = 0x01;
  h.timestamp_s = 43200;
  const auto f_heartbeat = Frame(EncodeHeartbeat(h));
  d.insert(d.end(), f_heartbeat.begin(), f_heartbeat.end());
  std::vector<std::uint8_t> ownship = kSpecExample;
  ownship[0] = kOwnshipReport;
  const auto f_ownship = Frame(ownship);
  d.insert(d.end(), f_ownship.begin(), f_ownship.end());
  const auto good = Frame(kSpecExample);
  d.insert(d.end(), good.begin(), good.end());
  const Decoded got = ViaDatagram(d);
  EXPECT_EQ(got.traffic, 2);
  EXPECT_EQ(got.heartbeats, 1);
  EXPECT_EQ(got.skipped[SkipReason::kBadCrc], 1);
  EXPECT_EQ(got.skipped[SkipReason::kTruncated], 1);
  EXPECT_EQ(got.skipped[SkipReason::kUnknownId], 1);
  EXPECT_EQ(got.skipped[SkipReason::kBadLength], 1);
  ExpectAsTheStreamDecoder(d);
  // Cut anywhere, the first part as a datagram of its own counts what the stream would.
  for (std::size_t cut = 0; cut <= d.size(); cut += 7) ExpectAsTheStreamDecoder(std::span(d).first(cut));
}

TEST(Gdl90DatagramTest, NoiseAndOverlongFramesAreCountedAsTheStreamCountsThem) {
  // The stream test's 200 kB of noise (bad_crc, bad_length past 1024 bytes, truncated) as one
  // datagram, then 3,000 short random datagrams, each a valid frame in a third of them.
  std::mt19937_64 rng(3);
  std::vector<std::uint8_t> noise(200000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  ExpectAsTheStreamDecoder(noise);
  const Decoded big = ViaDatagram(noise);
  EXPECT_EQ(big.skipped[SkipReason::kBadLength], 14);
  EXPECT_EQ(big.skipped[SkipReason::kBadCrc], 740);
  const auto good = Frame(kSpecExample);
  for (int i = 0; i < 3000; ++i) {
    std::vector<std::uint8_t> d(rng() % 200);
    for (auto& b : d) b = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0x7E + rng() % 2 : rng());
    if (i % 3 == 0) d.insert(d.begin() + static_cast<std::ptrdiff_t>(rng() % (d.size() + 1)), good.begin(), good.end());
    ExpectAsTheStreamDecoder(d);
    if (HasFailure()) break;
  }
}

}  // namespace
}  // namespace heliguard::traffic::gdl90
