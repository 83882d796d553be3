// Whole traffic files: the three formats give the same tracks, tracks are built as documented
// (sorted, duplicates dropped, gaps broken), geodesy, and a recorded track replayed through the
// ADS-B link model at zero latency and noise is the track itself.
#include <heliguard/dynamics/adsb_link.h>
#include <heliguard/traffic/mavlink.h>
#include <heliguard/traffic/daa.h>
#include <heliguard/traffic/traffic_log.h>
#include <heliguard/traffic/wire_format.h>

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

namespace heliguard::traffic {
namespace {

const Geodetic kReference{48.3537, 11.7861, 450.0};

// A helicopter flying a 60 s, 90-degree left turn at 60 m/s, 1 Hz reports on whole UNIX seconds
// that cross midnight UTC (GDL90 then counts its clock into the next day).
struct Flight {
  std::vector<TrafficRecord> records;
  std::vector<Eigen::Vector3d> truth_ned;
};

Flight TurningHelicopter() {
  const LocalNed frame(kReference);
  Flight f;
  const double start = 1700006370.0;  // 23:59:30 UTC
  const double radius = 60.0 * 60.0 / (std::numbers::pi / 2.0);  // a quarter circle in 60 s
  for (int k = 0; k <= 60; ++k) {
    const double a = (std::numbers::pi / 2.0) * k / 60.0;
    const Eigen::Vector3d ned(800.0 - radius * std::sin(a), -400.0 + radius * (1.0 - std::cos(a)), -120.0 - 0.5 * k);
    f.truth_ned.push_back(ned);
    const Geodetic g = frame.ToGeodetic(ned);
    TrafficRecord r;
    r.time_s = start + k;
    r.address = 0xC0FFEE;
    r.callsign = "HELI9";
    r.latitude_deg = g.latitude_deg;
    r.longitude_deg = g.longitude_deg;
    r.altitude_m = g.height_m;
    r.ground_speed_mps = 60.0;
    r.track_deg = std::fmod(180.0 - a * 180.0 / std::numbers::pi + 360.0, 360.0);
    r.vertical_rate_mps = 0.5;
    f.records.push_back(r);
  }
  return f;
}

// The local frame against the ellipsoid's geometry, written out here independently of
// GeographicLib. On WGS-84 (a = 6378137 m, f = 1/298.257223563, e^2 = f (2 - f)) a point at
// latitude phi and height h lies at distance p = (N + h) cos(phi) from the polar axis and
// z = (N (1 - e^2) + h) sin(phi) above the equator, N = a / sqrt(1 - e^2 sin^2(phi)) being the
// prime vertical radius of curvature. The frame's north and up axes at the reference latitude
// phi0 are (-sin(phi0), cos(phi0)) and (cos(phi0), sin(phi0)) in that (p, z) meridian plane, east
// is normal to it.
//  - Moved by dlat along the meridian: east 0, and north and up from the change in (p, z).
//  - Moved by dlon along the parallel (same phi0, h0): the point stays on the circle of radius
//    R = (N + h0) cos(phi0) about the axis, so east = R sin(dlon), and the chord's remaining
//    R (1 - cos(dlon)) points at the axis, which is north by sin(phi0) and down by cos(phi0).
//  - Moved up along the reference normal by dh: down is -dh exactly.
// Both sides are doubles computed from ECEF-sized numbers (~6.4e6 m, rounding unit 9.3e-10 m)
// through a few operations, so they agree to ~1e-8 m; 1 micrometre leaves a factor 100.
TEST(GeodesyTest, LocalNedAxesAndRoundTrip) {
  constexpr double kA = 6378137.0, kF = 1.0 / 298.257223563, kE2 = kF * (2.0 - kF);
  constexpr double kDeg = std::numbers::pi / 180.0, kTolerance = 1e-6;  // m
  const auto meridian_plane = [&](double latitude_deg, double height_m) {  // (p, z), m
    const double phi = latitude_deg * kDeg;
    const double n = kA / std::sqrt(1.0 - kE2 * std::sin(phi) * std::sin(phi));
    return Eigen::Vector2d((n + height_m) * std::cos(phi), (n * (1.0 - kE2) + height_m) * std::sin(phi));
  };
  const double phi0 = kReference.latitude_deg * kDeg, h0 = kReference.height_m;
  const LocalNed frame(kReference);
  EXPECT_LT(frame.ToNed(kReference).norm(), kTolerance);

  const double dlat = 0.01;  // deg, about 1.1 km
  const Eigen::Vector3d north = frame.ToNed({kReference.latitude_deg + dlat, kReference.longitude_deg, h0});
  const Eigen::Vector2d moved = meridian_plane(kReference.latitude_deg + dlat, h0) - meridian_plane(kReference.latitude_deg, h0);
  EXPECT_NEAR(north.x(), -std::sin(phi0) * moved.x() + std::cos(phi0) * moved.y(), kTolerance);
  EXPECT_NEAR(north.y(), 0.0, kTolerance);
  EXPECT_NEAR(north.z(), -(std::cos(phi0) * moved.x() + std::sin(phi0) * moved.y()), kTolerance);
  // A second route to the same number: the meridian arc, (M + h0) dlat with the meridian radius
  // of curvature M = a (1 - e^2) / (1 - e^2 sin^2(phi))^(3/2) = 6.3711e6 m at the mid latitude,
  // is 1112.0515 m; its chord's north component is shorter by the arc times dlat^2 / 6 (5.6e-6
  // m), which leaves a few nanometres between the two.
  const double phi_mid = phi0 + 0.5 * dlat * kDeg;
  const double m = kA * (1.0 - kE2) / std::pow(1.0 - kE2 * std::sin(phi_mid) * std::sin(phi_mid), 1.5);
  const double arc = (m + h0) * dlat * kDeg;
  EXPECT_NEAR(north.x(), arc * (1.0 - (dlat * kDeg) * (dlat * kDeg) / 6.0), kTolerance);

  const double dlon = 0.01;  // deg, about 740 m
  const Eigen::Vector3d east = frame.ToNed({kReference.latitude_deg, kReference.longitude_deg + dlon, h0});
  const double radius = meridian_plane(kReference.latitude_deg, h0).x();  // R = (N + h0) cos(phi0)
  const double sag = radius * (1.0 - std::cos(dlon * kDeg));
  EXPECT_NEAR(east.x(), sag * std::sin(phi0), kTolerance);
  EXPECT_NEAR(east.y(), radius * std::sin(dlon * kDeg), kTolerance);
  EXPECT_NEAR(east.z(), sag * std::cos(phi0), kTolerance);

  const Eigen::Vector3d up = frame.ToNed({kReference.latitude_deg, kReference.longitude_deg, h0 + 50.0});
  EXPECT_NEAR(up.x(), 0.0, kTolerance);
  EXPECT_NEAR(up.y(), 0.0, kTolerance);
  EXPECT_NEAR(up.z(), -50.0, kTolerance);

  const Eigen::Vector3d p(1234.5, -678.9, -150.0);
  EXPECT_LT((frame.ToNed(frame.ToGeodetic(p)) - p).norm(), kTolerance);
  EXPECT_THROW(LocalNed({91.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(LocalNed({0.0, NAN, 0.0}), std::invalid_argument);
  EXPECT_THROW(frame.ToNed({0.0, 181.0, 0.0}), std::invalid_argument);
}

// Encoded in each format, decoded and built into tracks in the same frame, the flight comes
// back within each format's resolution: GDL90 positions are 24-bit semicircles (180/2^23 deg:
// at most half of 2.4 m north and 1.6 m east) and altitudes 25 ft steps (half is 3.81 m);
// MAVLink 1e-7 deg (1.1 cm) and 1 mm; OpenSky's text is exact.
TEST(TrafficLogTest, AllThreeFormatsGiveTheSameTrack) {
  const Flight f = TurningHelicopter();
  const LocalNed frame(kReference);
  struct Case {
    Format format;
    double horizontal, vertical;
  };
  for (const Case c : {Case{Format::kGdl90, 1.5, 3.82}, Case{Format::kMavlink, 0.01, 0.001}, Case{Format::kOpenSky, 1e-6, 1e-6}}) {
    SCOPED_TRACE(FormatName(c.format));
    const TrafficLog log = DecodeTraffic(EncodeTraffic(f.records, c.format), c.format);
    EXPECT_EQ(log.skipped.total(), 0);
    ASSERT_EQ(log.records.size(), f.records.size());
    const TrackSet set = BuildTracks(log.records, frame);
    ASSERT_EQ(set.aircraft.size(), 1u);
    const AircraftTrack& a = set.aircraft[0];
    EXPECT_EQ(a.address, 0xC0FFEEu);
    EXPECT_EQ(a.callsign, "HELI9");
    ASSERT_EQ(a.track.samples().size(), f.truth_ned.size());
    for (std::size_t k = 0; k < f.truth_ned.size(); ++k) {
      EXPECT_EQ(a.track.samples()[k].t, static_cast<double>(k));  // GDL90 across midnight too
      const Eigen::Vector3d d = a.track.samples()[k].position_ned - f.truth_ned[k];
      EXPECT_LE(d.head<2>().norm(), c.horizontal) << "sample " << k;
      EXPECT_LE(std::abs(d.z()), c.vertical) << "sample " << k;
    }
    EXPECT_EQ(set.used, 61);
  }
}

// A DAIDALUS file as its own scenarios are written: comments, column names and units separated
// by commas or blanks, units with or without brackets, columns it does not need, times in
// milliseconds; the first row's aircraft is the ownship. Read into SI units; every aircraft
// gets a self-assigned address in order of appearance and its name as callsign.
TEST(TrafficLogTest, DaidalusFilesAreReadInTheirUnits) {
  const std::string file =
      "## written by hand, in DAIDALUS's layout\n"
      "NAME, lat, lon, alt, trk, gs, vs, heading, airspeed, time\n"
      "unitless, [deg], [deg], [ft], [deg], [kn], [fpm], [deg], [kn], [ms]\n"
      "Own, 48.3537, 11.7861, 1000.0, 90.0, 50.0, 0.0, 90.0, 50.0, 2000.0\n"
      "# a comment between rows\n"
      "Heli, 48.3637, 11.7861, 1500.0, 180.0, 120.0, -500.0, 180.0, 120.0, 2000.0\n"
      "\r\n"
      "Own, 48.3537, 11.7868, 1000.0, 90.0, 50.0, 0.0, 90.0, 50.0, 3000.0\r\n"
      "Heli, 48.3627, 11.7861, 1491.7, 180.0, 120.0, -500.0, 180.0, 120.0, 3000.0\n";
  const TrafficLog log = DecodeTraffic(std::vector<std::uint8_t>(file.begin(), file.end()), Format::kDaa);
  EXPECT_TRUE(log.header_error.empty()) << log.header_error;
  EXPECT_EQ(log.skipped.total(), 0);
  EXPECT_EQ(log.decoded, 4);
  ASSERT_EQ(log.records.size(), 4u);
  const TrafficRecord& own = log.records[0];
  const TrafficRecord& heli = log.records[1];
  EXPECT_TRUE(own.ownship);
  EXPECT_FALSE(heli.ownship);
  EXPECT_TRUE(log.records[2].ownship);
  EXPECT_EQ(own.address, 1u);
  EXPECT_EQ(heli.address, 2u);
  EXPECT_EQ(log.records[3].address, 2u);
  EXPECT_TRUE(heli.self_assigned);
  EXPECT_EQ(heli.callsign, "Heli");
  EXPECT_DOUBLE_EQ(*heli.time_s, 2.0);
  EXPECT_DOUBLE_EQ(heli.latitude_deg, 48.3637);
  EXPECT_DOUBLE_EQ(*heli.altitude_m, 1500.0 * 0.3048);
  EXPECT_DOUBLE_EQ(*heli.ground_speed_mps, 120.0 * 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(*heli.vertical_rate_mps, -500.0 * 0.3048 / 60.0);
  EXPECT_DOUBLE_EQ(*heli.track_deg, 180.0);
  EXPECT_FALSE(heli.pressure_altitude);
  const TrackSet set = BuildTracks(log.records, LocalNed(kReference));
  EXPECT_EQ(set.ownship, 2);
  ASSERT_EQ(set.aircraft.size(), 1u);
  EXPECT_EQ(set.aircraft[0].callsign, "Heli");
  EXPECT_EQ(set.aircraft[0].track.samples().size(), 2u);
}

// What a .daa reader must refuse, with the reason named: a header without a required column,
// a unit of the wrong kind or unknown, units that do not match the columns, the Euclidean form;
// and rows with the wrong number of fields, a bad number, NaN, or a latitude out of range.
TEST(TrafficLogTest, DaidalusFilesAreReadStrictly) {
  auto header_error = [](const std::string& text) {
    daa::Reader r;
    r.Feed(text);
    r.Finish();
    return r.header_error();
  };
  auto contains = [](const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; };
  EXPECT_TRUE(contains(header_error("NAME lat lon alt trk gs time\n[none] [deg] [deg] [ft] [deg] [knot] [s]\n"), "'vs'"));
  EXPECT_TRUE(contains(header_error("NAME lat lon alt trk gs vs time\n[none] [deg] [deg] [knot] [deg] [knot] [fpm] [s]\n"),
                       "'alt' has unit '[knot]', not a length"));
  EXPECT_TRUE(contains(header_error("NAME lat lon alt trk gs vs time\n[none] [deg] [deg] [ft] [deg] [furlong] [fpm] [s]\n"),
                       "'gs' has unit '[furlong]'"));
  EXPECT_TRUE(contains(header_error("NAME lat lon alt trk gs vs time\n[none] [deg] [deg] [ft] [deg] [knot] [s]\n"),
                       "8 columns and its units line gives 7"));
  EXPECT_TRUE(contains(header_error("NAME sx sy sz trk gs vs time\n[none] [nmi] [nmi] [ft] [deg] [knot] [fpm] [s]\n"),
                       "Euclidean"));
  EXPECT_TRUE(contains(header_error("NAME lat lat lon alt trk gs vs time\n[none] [deg] [deg] [deg] [ft] [deg] [knot] [fpm] [s]\n"),
                       "named twice"));
  EXPECT_TRUE(header_error(daa::HeaderLines()).empty());

  daa::Reader r;
  r.Feed(daa::HeaderLines());
  r.Feed("A, 48.0, 11.0, 100.0, 0.0, 10.0, 0.0, 0.0\n");       // good
  r.Feed("A, 48.0, 11.0, 100.0, 0.0, 10.0, 0.0\n");            // a field short
  r.Feed("A, 48.0, 11.0, 100.0, 0.0, 10.0, 0.0, 1.0, 9\n");    // a field more
  r.Feed("A, 48.0, 11.0, 1e2x, 0.0, 10.0, 0.0, 2.0\n");        // not a number
  r.Feed("A, 48.0, 11.0, nan, 0.0, 10.0, 0.0, 3.0\n");         // NaN
  r.Feed("A, 95.0, 11.0, 100.0, 0.0, 10.0, 0.0, 4.0\n");       // latitude beyond 90
  r.Feed("A, 48.0, 11.0, 100.0, 0.0, -1.0, 0.0, 5.0\n");       // negative ground speed
  r.Feed("A, 48.0, 11.0, 100.0, 0.0, 10.0, 0.0, 6.0");          // no newline: read at Finish
  r.Finish();
  EXPECT_EQ(r.TakeStates().size(), 2u);
  EXPECT_EQ(r.decoded(), 8);
  EXPECT_EQ(r.skipped()[SkipReason::kBadSyntax], 3);
  EXPECT_EQ(r.skipped()[SkipReason::kNonFinite], 1);
  EXPECT_EQ(r.skipped()[SkipReason::kOutOfRange], 2);
  EXPECT_THROW(daa::FormatRow({"two words"}), std::invalid_argument);

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "heliguard_daa_header";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.daa") << "NAME lat lon alt trk gs time\n[none] [deg] [deg] [ft] [deg] [knot] [s]\n";
  try {
    ReadTrafficFile((dir / "bad.daa").string(), Format::kDaa);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "bad.daa")) << e.what();
    EXPECT_TRUE(contains(e.what(), "'vs'")) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// Written as .daa and read back, a flight keeps its positions to the writer's resolution
// (1e-9 deg, 0.1 mm; 1e-4 ft), its speeds and its times.
TEST(TrafficLogTest, DaidalusFilesRoundTrip) {
  const Flight f = TurningHelicopter();
  const TrafficLog log = DecodeTraffic(EncodeTraffic(f.records, Format::kDaa), Format::kDaa);
  EXPECT_EQ(log.skipped.total(), 0);
  ASSERT_EQ(log.records.size(), f.records.size());
  for (std::size_t k = 0; k < f.records.size(); ++k) {
    const TrafficRecord &a = log.records[k], &b = f.records[k];
    EXPECT_NEAR(*a.time_s, *b.time_s, 1e-6);
    EXPECT_NEAR(a.latitude_deg, b.latitude_deg, 1e-9);
    EXPECT_NEAR(a.longitude_deg, b.longitude_deg, 1e-9);
    EXPECT_NEAR(*a.altitude_m, *b.altitude_m, 1e-4 * 0.3048);
    EXPECT_NEAR(*a.ground_speed_mps, *b.ground_speed_mps, 1e-6);
    EXPECT_NEAR(*a.track_deg, *b.track_deg, 1e-6);
    EXPECT_NEAR(*a.vertical_rate_mps, *b.vertical_rate_mps, 1e-6);
    EXPECT_EQ(a.callsign, "HELI9");
    EXPECT_EQ(a.ownship, true);  // the only aircraft: the first row's
  }
}

TEST(TrafficLogTest, TracksAreSortedDeduplicatedAndCounted) {
  auto at = [](std::uint32_t address, std::optional<double> t, double north_m, bool altitude = true) {
    const Geodetic g = LocalNed(kReference).ToGeodetic({north_m, 0.0, -100.0});
    TrafficRecord r;
    r.time_s = t;
    r.address = address;
    r.latitude_deg = g.latitude_deg;
    r.longitude_deg = g.longitude_deg;
    if (altitude) r.altitude_m = g.height_m;
    return r;
  };
  std::vector<TrafficRecord> records = {at(1, 100.0, 0.0), at(1, 102.0, 20.0), at(1, 101.0, 10.0),
                                        at(1, 102.0, 99.0),  // duplicate time: the first is kept
                                        at(2, 101.0, 5.0),   // one report: too short
                                        at(3, std::nullopt, 0.0), at(4, 103.0, 0.0, false)};
  TrafficRecord own = at(5, 101.0, 0.0);
  own.ownship = true;
  records.push_back(own);
  const TrackSet set = BuildTracks(records, LocalNed(kReference));
  ASSERT_EQ(set.aircraft.size(), 1u);
  EXPECT_EQ(set.start_time, 100.0);  // the earliest usable report
  const auto& s = set.aircraft[0].track.samples();
  ASSERT_EQ(s.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(s[static_cast<std::size_t>(k)].t, k);
    EXPECT_NEAR(s[static_cast<std::size_t>(k)].position_ned.x(), 10.0 * k, 1e-6);
  }
  EXPECT_EQ(set.reordered, 1);
  EXPECT_EQ(set.duplicates, 1);
  EXPECT_EQ(set.short_tracks, 1);
  EXPECT_EQ(set.no_time, 1);
  EXPECT_EQ(set.no_altitude, 1);
  EXPECT_EQ(set.ownship, 1);
  EXPECT_EQ(set.used, 3);

  const TrackSet shifted = BuildTracks(records, LocalNed(kReference), {30.0, 90.0});
  EXPECT_EQ(shifted.aircraft[0].track.start_time(), 10.0);
  EXPECT_THROW(BuildTracks(records, LocalNed(kReference), {0.0, std::nullopt}), std::invalid_argument);
}

// Glitches (a report 1 km off, the first one included) are set apart from the aircraft's
// motion and kept as its outliers; a jump that lasts (the next report agrees with it) is motion.
TEST(TrafficLogTest, OutliersAreSetApartFromTheMotion) {
  const LocalNed frame(kReference);
  std::vector<TrafficRecord> records;
  for (int k = 0; k <= 10; ++k) {
    double north = 10.0 * k + (k >= 7 ? 1500.0 : 0.0);  // 10 m/s, and a lasting 1.5 km jump at t = 7 s
    if (k == 0 || k == 4) north += 1000.0;              // glitches
    const Geodetic g = frame.ToGeodetic({north, 0.0, -100.0});
    TrafficRecord r;
    r.time_s = k;
    r.address = 9;
    r.latitude_deg = g.latitude_deg;
    r.longitude_deg = g.longitude_deg;
    r.altitude_m = g.height_m;
    records.push_back(r);
  }
  const TrackSet set = BuildTracks(records, frame);
  ASSERT_EQ(set.aircraft.size(), 1u);
  const AircraftTrack& a = set.aircraft[0];
  ASSERT_EQ(a.outliers.size(), 2u);
  EXPECT_EQ(a.outliers[0].t, 0.0);
  EXPECT_EQ(a.outliers[1].t, 4.0);
  EXPECT_NEAR(a.outliers[1].position_ned.x(), 1040.0, 1e-6);
  EXPECT_EQ(set.outliers, 2);
  EXPECT_EQ(set.used, 9);
  ASSERT_EQ(a.track.samples().size(), 9u);
  EXPECT_EQ(a.track.start_time(), 1.0);
  EXPECT_NEAR(a.track.StateAt(4.0).position_ned.x(), 40.0, 1e-6);  // interpolated across the glitch
  EXPECT_NEAR(a.track.StateAt(7.0).position_ned.x(), 1570.0, 1e-6);  // the lasting jump stays
  TrackOptions bad;
  bad.max_speed = 0.0;
  EXPECT_THROW(BuildTracks(records, frame, bad), std::invalid_argument);
}

TEST(TrafficLogTest, ASilenceLongerThanMaxGapBreaksTheTrack) {
  const LocalNed frame(kReference);
  std::vector<TrafficRecord> records;
  for (double t : {0.0, 1.0, 2.0, 40.0, 41.0}) {
    const double north = t <= 2.0 ? 10.0 * t : 100.0 + 10.0 * (t - 40.0);  // 10 m/s, but 80 m in the 38 s gap
    const Geodetic g = frame.ToGeodetic({north, 0.0, -100.0});
    TrafficRecord r;
    r.time_s = t;
    r.address = 7;
    r.latitude_deg = g.latitude_deg;
    r.longitude_deg = g.longitude_deg;
    r.altitude_m = g.height_m;
    records.push_back(r);
  }
  const TrackSet set = BuildTracks(records, frame, {30.0, std::nullopt});
  const dynamics::RecordedTrack& track = set.aircraft.at(0).track;
  // 10 m/s north on both sides, and 80 m across the 38 s gap: that chord (2.1 m/s) is no velocity.
  EXPECT_NEAR(track.StateAt(2.0).velocity_ned.x(), 10.0, 1e-6);   // the segment before the gap
  EXPECT_NEAR(track.StateAt(40.0).velocity_ned.x(), 10.0, 1e-6);  // the segment after it
  EXPECT_NEAR(track.StateAt(2.0).position_ned.x(), 20.0, 1e-6);
  EXPECT_TRUE(track.Covers(1.5));
  EXPECT_TRUE(track.Covers(2.0));
  EXPECT_FALSE(track.Covers(20.0));
  EXPECT_THROW(track.StateAt(20.0), std::out_of_range);
  EXPECT_TRUE(track.Covers(40.0));
  EXPECT_TRUE(track.Covers(40.5));
}

// The link model over a recorded track, with zero latency and zero GPS error, delivers at each
// report time exactly the track's position there; at the recorded sample times, the samples.
TEST(TrafficLogTest, ReplayThroughTheLinkAtZeroLatencyAndNoiseIsTheTrack) {
  const Flight f = TurningHelicopter();
  const TrackSet set = BuildTracks(DecodeTraffic(EncodeTraffic(f.records, Format::kOpenSky), Format::kOpenSky).records,
                                   LocalNed(kReference));
  const dynamics::RecordedTrack& track = set.aircraft.at(0).track;
  dynamics::AdsbLinkParams p;
  p.report_rate = 2.0;
  p.latency = 0.0;
  p.position_sigma = 0.0;
  dynamics::AdsbLink link(p, {set.aircraft[0].address, set.aircraft[0].callsign});
  std::vector<dynamics::AdsbReport> reports;
  link.Poll(100.0, track, reports);
  ASSERT_EQ(reports.size(), 121u);  // t = 0, 0.5, ..., 60 s
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const dynamics::AdsbReport& r = reports[i];
    EXPECT_EQ(r.time_of_applicability, 0.5 * static_cast<double>(i));
    EXPECT_EQ(r.time_of_receipt, r.time_of_applicability);
    EXPECT_EQ(r.position_ned, track.StateAt(r.time_of_applicability).position_ned);
    if (i % 2 == 0) {
      EXPECT_EQ(r.position_ned, track.samples()[i / 2].position_ned);
    }
    EXPECT_EQ(r.address, 0xC0FFEEu);
  }
}

// A format of a program's own, plugged in with one registration: "tsv" lines of
// "time<TAB>address<TAB>latitude<TAB>longitude<TAB>altitude", read and written through the
// same DecodeTraffic, EncodeTraffic, FormatFromPath and ParseFormat as the shipped ones.
class TsvDecoder final : public StreamDecoder {
 public:
  void Feed(std::span<const std::uint8_t> bytes) override { text_.append(bytes.begin(), bytes.end()); }
  void Finish() override {}
  void TakeRecords(std::vector<TrafficRecord>& out) override {
    std::istringstream in(text_);
    for (std::string line; std::getline(in, line);) {
      TrafficRecord r;
      double t = 0.0, alt = 0.0;
      if (std::sscanf(line.c_str(), "%lf\t%x\t%lf\t%lf\t%lf", &t, &r.address, &r.latitude_deg, &r.longitude_deg,
                      &alt) != 5) {
        skipped_.Add(SkipReason::kBadSyntax);
        continue;
      }
      r.time_s = t;
      r.altitude_m = alt;
      out.push_back(r);
      ++decoded_;
    }
    text_.clear();
  }
  long decoded() const override { return decoded_; }
  SkipCounts skipped() const override { return skipped_; }

 private:
  std::string text_;
  long decoded_ = 0;
  SkipCounts skipped_;
};

class TsvEncoder final : public StreamEncoder {
 public:
  void Append(const TrafficRecord& r, std::vector<std::uint8_t>& out) override {
    char line[160];
    const int n = std::snprintf(line, sizeof line, "%.3f\t%06X\t%.7f\t%.7f\t%.2f\n", *r.time_s, r.address,
                                r.latitude_deg, r.longitude_deg, r.altitude_m.value_or(0.0));
    out.insert(out.end(), line, line + n);
  }
};

TEST(TrafficLogTest, AProgramsOwnFormatPlugsIn) {
  RegisterWireFormat({"tsv", {".tsv"}, [] { return std::make_unique<TsvDecoder>(); },
                      [] { return std::make_unique<TsvEncoder>(); }});
  const Format tsv = ParseFormat("tsv");
  EXPECT_EQ(FormatFromPath("recording.TSV"), tsv);
  TrafficRecord r;
  r.time_s = 100.5;
  r.address = 0xABC123;
  r.latitude_deg = 48.1234567;
  r.longitude_deg = 11.7654321;
  r.altitude_m = 450.25;
  std::vector<std::uint8_t> bytes = EncodeTraffic({r, r}, tsv);
  const std::string garbage = "not a row\n";
  bytes.insert(bytes.end(), garbage.begin(), garbage.end());
  const TrafficLog log = DecodeTraffic(bytes, tsv);
  EXPECT_EQ(log.format, tsv);
  ASSERT_EQ(log.records.size(), 2u);
  EXPECT_EQ(log.records[1].address, 0xABC123u);
  EXPECT_EQ(log.records[1].latitude_deg, 48.1234567);
  EXPECT_EQ(log.skipped[SkipReason::kBadSyntax], 1);
  EXPECT_STREQ(FormatName(tsv), "tsv");
  // Registered once; the error for an unknown one lists every format, this one included.
  EXPECT_THROW(RegisterWireFormat({"tsv", {}, [] { return std::make_unique<TsvDecoder>(); }, {}}),
               std::invalid_argument);
  try {
    ParseFormat("asterix");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gdl90, mavlink, opensky, daa or tsv"), std::string::npos) << e.what();
  }
}

// Each shipped format is recognized from its first bytes alone, whatever the file is called: a
// GDL90 capture, a MAVLink telemetry log and a raw MAVLink stream, OpenSky state vectors, from
// their first kSniffBytes or all of a shorter stream. Text of another kind, a CSV without the
// state vectors' columns or with its header cut off, noise and nothing are not recognized.
TEST(TrafficLogTest, FormatsAreRecognizedFromTheirFirstBytes) {
  const Flight f = TurningHelicopter();
  for (const Format format : {Format::kGdl90, Format::kMavlink, Format::kOpenSky, Format::kDaa}) {
    SCOPED_TRACE(FormatName(format));
    const std::vector<std::uint8_t> all = EncodeTraffic(f.records, format);
    ASSERT_GT(all.size(), kSniffBytes);
    EXPECT_EQ(FormatFromContent(all), format);
    const std::vector<std::uint8_t> one = EncodeTraffic({f.records.front()}, format);
    EXPECT_EQ(FormatFromContent(one), format);
  }
  std::vector<std::uint8_t> raw;
  for (int i = 0; i < 3; ++i) {
    mavlink::AdsbVehicle v;
    v.icao_address = 0xABC000u + static_cast<std::uint32_t>(i);
    const std::vector<std::uint8_t> frame = mavlink::EncodeAdsbVehicle(v);
    raw.insert(raw.end(), frame.begin(), frame.end());
  }
  EXPECT_EQ(FormatFromContent(raw), Format::kMavlink);

  auto text = [](const std::string& t) { return std::vector<std::uint8_t>(t.begin(), t.end()); };
  EXPECT_FALSE(FormatFromContent(text("name = \"fig6\"\n[mission]\nwaypoint_ned_m = [500, 500, -100]\n")));
  EXPECT_FALSE(FormatFromContent(text("time,speed,altitude\n1,2,3\n")));  // no icao24, lat, lon
  EXPECT_FALSE(FormatFromContent(text("time,icao24,lat,lon")));             // the header cut off
  EXPECT_FALSE(FormatFromContent(text("NAME lat lon alt trk gs vs time\n")));  // .daa without its units line
  EXPECT_FALSE(FormatFromContent(text("NAME lat lon alt trk gs time\n[none] [deg] [deg] [ft] [deg] [knot] [s]\n")));
  EXPECT_FALSE(FormatFromContent({}));
  std::mt19937 noise(7);
  int recognized = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> bytes(kSniffBytes);
    for (std::uint8_t& b : bytes) b = static_cast<std::uint8_t>(noise());
    if (trial % 2 == 0) bytes[0] = mavlink::kStx;  // the likeliest confusion: a start marker first
    recognized += FormatFromContent(bytes).has_value();
  }
  EXPECT_EQ(recognized, 0);

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "heliguard_traffic_sniff";
  std::filesystem::create_directories(dir);
  const std::vector<std::uint8_t> log = EncodeTraffic(f.records, Format::kMavlink);
  std::ofstream(dir / "capture.bin", std::ios::binary).write(reinterpret_cast<const char*>(log.data()),
                                                             static_cast<std::streamsize>(log.size()));
  EXPECT_EQ(FormatFromFileContent((dir / "capture.bin").string()), Format::kMavlink);
  EXPECT_THROW(FormatFromFileContent((dir / "missing.bin").string()), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(TrafficLogTest, FilesAndFormats) {
  EXPECT_EQ(FormatFromPath("a/b.GDL90"), Format::kGdl90);
  EXPECT_EQ(FormatFromPath("x.tlog"), Format::kMavlink);
  EXPECT_EQ(FormatFromPath("states.csv"), Format::kOpenSky);
  EXPECT_FALSE(FormatFromPath("traffic.bin"));
  EXPECT_EQ(ParseFormat("mavlink"), Format::kMavlink);
  EXPECT_THROW(ParseFormat("asterix"), std::invalid_argument);

  try {
    ReadTrafficFile("no/such/file.csv", Format::kOpenSky);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/file.csv"), std::string::npos);
  }
  const std::filesystem::path bad = std::filesystem::temp_directory_path() / "heliguard_bad_header.csv";
  std::ofstream(bad) << "time,icao24,lon\n1,abc,2\n";
  try {
    ReadTrafficFile(bad.string(), Format::kOpenSky);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'lat'"), std::string::npos) << e.what();
  }
  std::filesystem::remove(bad);

  const Flight f = TurningHelicopter();
  const std::optional<Geodetic> first = FirstPosition(f.records);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->latitude_deg, f.records[0].latitude_deg);
  EXPECT_FALSE(FirstPosition({}));
  TrafficRecord no_time = f.records[0];
  no_time.time_s.reset();
  EXPECT_THROW(EncodeTraffic({no_time}, Format::kGdl90), std::invalid_argument);
  TrafficRecord early = f.records[0];
  early.time_s = 1000.0;
  EXPECT_THROW(EncodeTraffic({early}, Format::kMavlink), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::traffic
