// OpenSky state-vector CSV: columns by header name, round trips, and malformed rows counted.
#include <heliguard/traffic/opensky.h>

#include <gtest/gtest.h>

#include <random>

namespace heliguard::traffic::opensky {
namespace {

StateVector Sample() {
  StateVector s;
  s.time = 1654074000.0;
  s.icao24 = 0x3c6586;
  s.lat = 48.3537;
  s.lon = 11.7861;
  s.velocity = 61.73;
  s.heading = 262.5;
  s.vertrate = -3.25;
  s.callsign = "CHX11";
  s.baroaltitude = 457.2;
  s.geoaltitude = 502.92;
  s.lastposupdate = 1654073999.75;
  return s;
}

std::vector<StateVector> ReadAll(const std::string& text, Reader& r) {
  r.Feed(text);
  r.Finish();
  return r.TakeStates();
}

TEST(OpenSkyTest, WriteThenReadRoundTrips) {
  StateVector quiet = Sample();
  quiet.velocity.reset();
  quiet.geoaltitude.reset();
  quiet.lastposupdate.reset();
  quiet.onground = true;
  const std::string text = HeaderLine() + "\n" + FormatRow(Sample()) + "\r\n" + FormatRow(quiet);  // no final newline
  Reader r;
  const auto got = ReadAll(text, r);
  ASSERT_EQ(got.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const StateVector& want = i == 0 ? Sample() : quiet;
    EXPECT_EQ(got[i].time, want.time);
    EXPECT_EQ(got[i].icao24, want.icao24);
    EXPECT_EQ(got[i].lat, want.lat);  // the shortest round-trip text reads back exactly
    EXPECT_EQ(got[i].lon, want.lon);
    EXPECT_EQ(got[i].velocity, want.velocity);
    EXPECT_EQ(got[i].heading, want.heading);
    EXPECT_EQ(got[i].vertrate, want.vertrate);
    EXPECT_EQ(got[i].callsign, want.callsign);
    EXPECT_EQ(got[i].onground, want.onground);
    EXPECT_EQ(got[i].baroaltitude, want.baroaltitude);
    EXPECT_EQ(got[i].geoaltitude, want.geoaltitude);
    EXPECT_EQ(got[i].lastposupdate, want.lastposupdate);
  }
  EXPECT_EQ(r.decoded(), 2);
  EXPECT_EQ(r.skipped().total(), 0);

  const TrafficRecord a = ToRecord(got[0]), b = ToRecord(got[1]);
  EXPECT_EQ(a.time_s, 1654073999.75);  // the position's own time
  EXPECT_EQ(a.altitude_m, 502.92);     // geometric first
  EXPECT_EQ(b.time_s, 1654074000.0);
  EXPECT_EQ(b.altitude_m, 457.2);      // else barometric
  EXPECT_TRUE(b.on_ground);
}

// The columns are found by name, in any order, quoted or not; unknown ones are ignored.
TEST(OpenSkyTest, ColumnsByNameInAnyOrder) {
  const std::string text =
      "hour,\"lon\",lat,callsign,icao24,time,extra\n"
      "1654074000,11.5,48.25,\"CHX \"\"1\"\"\",3C6586,1654074001,whatever\n";
  Reader r;
  const auto got = ReadAll(text, r);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].icao24, 0x3c6586u);
  EXPECT_EQ(got[0].lat, 48.25);
  EXPECT_EQ(got[0].lon, 11.5);
  EXPECT_EQ(got[0].time, 1654074001.0);
  EXPECT_EQ(got[0].callsign, "CHX \"1\"");
  EXPECT_FALSE(got[0].velocity);
}

TEST(OpenSkyTest, MalformedRowsAreCountedAndSkipped) {
  std::string text = HeaderLine() + "\n";
  auto row = [](auto edit) {
    StateVector s = Sample();
    edit(s);
    return FormatRow(s) + "\n";
  };
  std::string no_lat = FormatRow(Sample());
  no_lat.replace(no_lat.find(",48.353"), std::string(",48.3537").size(), ",");  // empty latitude
  text += no_lat + "\n";
  text += row([](StateVector& s) { s.lat = 91.0; });
  text += row([](StateVector& s) { s.heading = 361.0; });
  std::string nan_row = FormatRow(Sample());
  nan_row.replace(nan_row.find("61.73"), 5, "nan");
  text += nan_row + "\n";
  std::string bad_number = FormatRow(Sample());
  bad_number.replace(bad_number.find("61.73"), 5, "6l.73");
  text += bad_number + "\n";
  text += "1654074000,3c6586,48.1\n";  // too few fields
  std::string bad_icao = FormatRow(Sample());
  bad_icao.replace(bad_icao.find("3c6586"), 6, "3c65zz");
  text += bad_icao + "\n";
  std::string long_icao = FormatRow(Sample());
  long_icao.replace(long_icao.find("3c6586"), 6, "13c6586");
  text += long_icao + "\n";
  std::string bad_ground = FormatRow(Sample());
  bad_ground.replace(bad_ground.find("False"), 5, "maybe");
  text += bad_ground + "\n";
  text += std::string(5000, 'x') + "\n";  // longer than any state vector
  text += "\n\n" + FormatRow(Sample()) + "\n";  // blank lines, then a good row
  Reader r;
  const auto got = ReadAll(text, r);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(r.skipped()[SkipReason::kNoPosition], 1);
  EXPECT_EQ(r.skipped()[SkipReason::kOutOfRange], 3);  // latitude, heading, 7-digit address
  EXPECT_EQ(r.skipped()[SkipReason::kNonFinite], 1);
  EXPECT_EQ(r.skipped()[SkipReason::kBadSyntax], 5);  // number, field count, hex, onground, long line
  EXPECT_TRUE(r.header_error().empty());
}

TEST(OpenSkyTest, AHeaderWithoutARequiredColumnIsReported) {
  Reader r;
  EXPECT_TRUE(ReadAll("time,icao24,lat,velocity\n1,abc,2,3\n", r).empty());
  EXPECT_NE(r.header_error().find("'lon'"), std::string::npos) << r.header_error();
  EXPECT_EQ(r.skipped()[SkipReason::kBadSyntax], 1);
  Reader twice;
  ReadAll("time,icao24,lat,lon,lat\n", twice);
  EXPECT_NE(twice.header_error().find("twice"), std::string::npos);
}

// Text fed in arbitrary chunks reads as the whole.
TEST(OpenSkyTest, ChunkedInputEqualsWhole) {
  std::string text = HeaderLine() + "\n";
  for (int i = 0; i < 20; ++i) {
    StateVector s = Sample();
    s.time += i;
    text += FormatRow(s) + "\n";
  }
  Reader whole, chunked;
  const auto a = ReadAll(text, whole);
  std::mt19937 rng(5);
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 17, text.size() - at);
    chunked.Feed(std::string_view(text).substr(at, n));
    at += n;
  }
  chunked.Finish();
  const auto b = chunked.TakeStates();
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), 20u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].time, b[i].time);
}

TEST(OpenSkyTest, RandomBytesAreSafe) {
  std::mt19937_64 rng(17);
  std::string noise(100000, ' ');
  for (auto& c : noise) c = static_cast<char>(rng());
  Reader r;
  r.Feed(HeaderLine() + "\n");
  ReadAll(noise, r);
  EXPECT_GT(r.skipped().total(), 10);
}

TEST(OpenSkyTest, WriterRejectsACallsignThatWouldBreakTheRow) {
  StateVector s = Sample();
  s.callsign = "A,B";
  EXPECT_THROW(FormatRow(s), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::traffic::opensky
