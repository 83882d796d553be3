// Writes a scripted flight of traffic as a recorded-traffic file, for trying the replay
// without a recording: a helicopter that turns across the Fig. 6 delivery route, and an
// aeroplane that passes 2 km north of it (and, in a .daa file, which names its ownship first,
// the quadrotor waiting at the origin).
//
//   traffic_synth --out FILE [--format gdl90|mavlink|opensky|daa] [--reference LAT,LON,H]
//                 [--start-time S] [--rate HZ]
//
// Positions are exact (no GPS error: the encounter's ADS-B link model adds it at replay), in
// the local NED frame about the reference point (the mission's origin), converted to WGS-84
// with heliguard::traffic::LocalNed. The file is written whole or not at all.
#include <heliguard/traffic/traffic_log.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "support/cli.h"
#include "support/traffic_format.h"

namespace {

namespace ex = heliguard::examples;
namespace ht = heliguard::traffic;
constexpr double kDeg = std::numbers::pi / 180.0;

// One leg of a scripted flight: fly `duration` s turning at `turn_rate` (deg/s, + to the right)
// and climbing at `climb` (m/s).
struct Leg {
  double duration, turn_rate, climb;
};

struct Aircraft {
  std::uint32_t address;
  const char* callsign;
  Eigen::Vector3d start_ned;  // m
  double heading_deg, speed;  // deg from north, m/s
  std::vector<Leg> legs;
};

// Flies `a`'s legs, reporting every 1/rate s; appends its reports to `out`.
void Fly(const Aircraft& a, const ht::LocalNed& frame, double start_time, double rate,
         std::vector<ht::TrafficRecord>& out) {
  Eigen::Vector3d p = a.start_ned;
  double heading = a.heading_deg;
  double t = 0.0;
  const double dt = 0.01;  // integration step, s
  long next_report = 0;
  for (const Leg& leg : a.legs) {
    for (double flown = 0.0; flown < leg.duration - 1e-9; flown += dt) {
      if (t >= next_report / rate - 1e-9) {
        const ht::Geodetic g = frame.ToGeodetic(p);
        ht::TrafficRecord r;
        r.time_s = start_time + next_report / rate;
        r.address = a.address;
        r.callsign = a.callsign;
        r.latitude_deg = g.latitude_deg;
        r.longitude_deg = g.longitude_deg;
        r.altitude_m = g.height_m;
        r.ground_speed_mps = a.speed;
        r.track_deg = std::fmod(std::fmod(heading, 360.0) + 360.0, 360.0);
        r.vertical_rate_mps = leg.climb;
        out.push_back(r);
        ++next_report;
      }
      p += dt * Eigen::Vector3d(a.speed * std::cos(heading * kDeg), a.speed * std::sin(heading * kDeg), -leg.climb);
      heading += dt * leg.turn_rate;
      t += dt;
    }
  }
}

int Run(const ex::CommandLine& cli) {
  const std::string path = cli.String("out");
  if (path.empty()) throw ex::UsageError("--out FILE is required");
  const ht::Format format = ex::ChooseFormat(cli.String("format"), path);
  const std::vector<double> ref = cli.Numbers("reference", 3);
  const ht::LocalNed frame({ref[0], ref[1], ref[2]});
  const double start = cli.Number("start-time", 946684800.0, 4102444800.0);
  const double rate = cli.Number("rate", 0.0, 20.0, true);
  if (format == ht::Format::kGdl90 && rate > 1.0) {
    // GDL90 reports carry no time of their own: the 1 Hz Heartbeat is the clock.
    throw ex::UsageError("--rate above 1 Hz cannot be written as GDL90 (its clock is the 1 Hz Heartbeat)");
  }

  // The helicopter comes from the north-east at 55 m/s, 100 m above the origin, turns left
  // and crosses the delivery route (origin to (500, 500) m) near (300, 300) m at t = 16 s, when
  // the quadrotor of Fig. 6's mission gets there, then leaves to the south-west.
  const Aircraft heli{0xA4C2E1, "LIFE3", {680.0, 1070.0, -100.0}, 256.0, 55.0,
                      {{6.0, 0.0, 0.0}, {14.0, -4.0, 0.0}, {40.0, 0.0, 0.0}}};
  // An aeroplane 2 km north, flying east and climbing: far away all the time.
  const Aircraft plane{0x3C4B26, "DEABC", {2000.0, -1500.0, -600.0}, 90.0, 70.0, {{60.0, 0.0, 2.5}}};
  std::vector<ht::TrafficRecord> records;
  if (format == ht::Format::kDaa) {
    // A .daa file names its ownship first: the quadrotor waiting at the origin.
    const Aircraft own{0, "OWNSHIP", Eigen::Vector3d::Zero(), 0.0, 0.0, {{60.0, 0.0, 0.0}}};
    Fly(own, frame, start, rate, records);
    for (ht::TrafficRecord& r : records) r.ownship = true;
  }
  Fly(heli, frame, start, rate, records);
  Fly(plane, frame, start, rate, records);
  std::stable_sort(records.begin(), records.end(),
                   [](const ht::TrafficRecord& a, const ht::TrafficRecord& b) { return *a.time_s < *b.time_s; });
  const std::vector<std::uint8_t> bytes = ht::EncodeTraffic(records, format);

  const std::string partial = path + ".partial";
  {
    std::ofstream f(partial, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw std::runtime_error("cannot write " + partial);
  }
  std::filesystem::rename(partial, path);
  std::printf("traffic_synth: %zu reports of %s, %zu bytes of %s in %s\n", records.size(),
              format == ht::Format::kDaa ? "2 aircraft and the ownship" : "2 aircraft", bytes.size(),
              ht::FormatName(format), path.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("traffic_synth");
  cli.AddValue("out", "", "file to write");
  cli.AddValue("format", "", "gdl90, mavlink, opensky or daa; empty: from --out's name (.gdl90, .tlog, .csv, .daa)");
  cli.AddValue("reference", "48.3537,11.7861,450", "NED origin LAT,LON,H (deg, deg, m above the ellipsoid)");
  cli.AddValue("start-time", "1700000000", "UNIX time of the first report, s");
  cli.AddValue("rate", "1", "reports per second per aircraft, Hz");
  return ex::RunProgram("traffic_synth", cli, argc, argv, Run);
}
