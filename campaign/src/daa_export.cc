// A campaign encounter's undisturbed traffic as records (see daa_export.h).
#include <heliguard/campaign/daa_export.h>

#include <heliguard/traffic/traffic_log.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>

namespace heliguard::campaign {
namespace {

traffic::TrafficRecord Record(double t, const std::string& name, std::uint32_t address, const Eigen::Vector3d& p,
                              const Eigen::Vector3d& v, const traffic::LocalNed& frame) {
  const traffic::Geodetic g = frame.ToGeodetic(p);
  traffic::TrafficRecord r;
  r.time_s = t;
  r.address = address;
  r.callsign = name;
  r.latitude_deg = g.latitude_deg;
  r.longitude_deg = g.longitude_deg;
  r.altitude_m = g.height_m;
  r.ground_speed_mps = v.head<2>().norm();
  r.track_deg = std::fmod(std::atan2(v.y(), v.x()) * 180.0 / std::numbers::pi + 360.0, 360.0);
  r.vertical_rate_mps = -v.z();
  return r;
}

}  // namespace

std::vector<traffic::TrafficRecord> EncounterRecords(const Encounter& encounter, const traffic::LocalNed& frame,
                                                     double period) {
  if (!(std::isfinite(period) && period > 0.0)) {
    throw std::invalid_argument("EncounterRecords: period = " + std::to_string(period) + " s must be > 0");
  }
  const sim::Scenario& sc = encounter.scenario;
  const std::vector<sim::IntruderTruth> truth = sc.Intruders();
  std::vector<traffic::TrafficRecord> records;
  const long steps = static_cast<long>(std::floor(sc.duration / period + 1e-9));
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * period;
    traffic::TrafficRecord own =
        Record(t, "OWNSHIP", 0, sc.start_ned + t * sc.start_velocity_ned, sc.start_velocity_ned, frame);
    own.ownship = true;
    records.push_back(own);
    for (const sim::IntruderTruth& h : truth) {
      if (!h.motion->Covers(t)) continue;
      const dynamics::IntruderState s = h.motion->StateAt(t);
      records.push_back(Record(t, h.callsign, h.address, s.position_ned, s.velocity_ned, frame));
    }
  }
  return records;
}

void WriteEncounterDaa(const Encounter& encounter, const traffic::LocalNed& frame, const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes =
      traffic::EncodeTraffic(EncounterRecords(encounter, frame), traffic::Format::kDaa);
  const std::filesystem::path partial = path.string() + ".partial";
  {
    std::ofstream f(partial, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw std::runtime_error("cannot write " + partial.string());
  }
  std::filesystem::rename(partial, path);
}

}  // namespace heliguard::campaign
