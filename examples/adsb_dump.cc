// Decodes a traffic file and prints its position reports as CSV, then the counts.
//
//   adsb_dump FILE [--format gdl90|mavlink|opensky]
//
// Columns: time_s (see heliguard::traffic::TrafficRecord: GDL90 seconds since 0000Z, MAVLink
// .tlog and OpenSky UNIX time; empty where the stream has no clock), address (hex),
// callsign, latitude_deg, longitude_deg, altitude_m, ground_speed_mps, track_deg,
// vertical_rate_mps, on_ground, ownship; empty fields where a report has no value. After the
// reports, lines starting with '#' give the messages decoded and the skips by reason.
#include <heliguard/traffic/traffic_log.h>

#include <cstdio>
#include <optional>
#include <string>

#include "support/cli.h"
#include "support/traffic_format.h"

namespace {

namespace ex = heliguard::examples;
namespace ht = heliguard::traffic;

void Field(const std::optional<double>& v, const char* format) {
  std::putchar(',');
  if (v) std::printf(format, *v);
}

int Run(const ex::CommandLine& cli, const std::string& path) {
  const ht::Format format = ex::ChooseFormat(cli.String("format"), path);
  const ht::TrafficLog log = ht::ReadTrafficFile(path, format);
  std::printf("time_s,address,callsign,latitude_deg,longitude_deg,altitude_m,ground_speed_mps,track_deg,"
              "vertical_rate_mps,on_ground,ownship\n");
  for (const ht::TrafficRecord& r : log.records) {
    if (r.time_s) std::printf("%.6f", *r.time_s);
    std::printf(",%06X,%s,%.7f,%.7f", r.address, r.callsign.c_str(), r.latitude_deg, r.longitude_deg);
    Field(r.altitude_m, "%.3f");
    Field(r.ground_speed_mps, "%.2f");
    Field(r.track_deg, "%.2f");
    Field(r.vertical_rate_mps, "%.3f");
    std::printf(",%d,%d\n", r.on_ground ? 1 : 0, r.ownship ? 1 : 0);
  }
  std::printf("# %s: %ld bytes (%s)\n# decoded %ld (position reports %zu)\n", path.c_str(), log.bytes,
              ht::FormatName(format), log.decoded, log.records.size());
  for (int i = 0; i < static_cast<int>(ht::SkipReason::kCount); ++i) {
    const auto reason = static_cast<ht::SkipReason>(i);
    std::printf("# skipped %s %ld\n", ht::SkipReasonName(reason), log.skipped[reason]);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("adsb_dump");
  cli.AddPositional("FILE", "a GDL90 capture, a MAVLink stream or .tlog, or an OpenSky state-vector CSV");
  cli.AddValue("format", "", "gdl90, mavlink, opensky or daa; empty: from the file name (.gdl90, .tlog, .csv, .daa), else its first bytes");
  return ex::RunProgram("adsb_dump", cli, argc, argv, [](const ex::CommandLine& c) { return Run(c, c.Positional()); });
}
