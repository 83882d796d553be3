// Recorded traffic into a scenario, for the programs that replay it (the encounter program).
#pragma once

#include <heliguard/dynamics/intruder.h>
#include <heliguard/sim/scenario.h>
#include <heliguard/traffic/geodesy.h>
#include <heliguard/traffic/traffic_log.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "traffic_format.h"

namespace heliguard::examples {

// Reads the scenario's recorded traffic (after the command line's overrides) into its
// recorded intruders, which replace the constant-velocity ones. Returns what it found, for
// the console.
inline std::string LoadTraffic(sim::Scenario& sc) {
  const sim::TrafficSource& src = sc.traffic;
  const traffic::Format format = ChooseFormat(src.format, src.file);
  const traffic::TrafficLog log = traffic::ReadTrafficFile(src.file, format);
  std::optional<traffic::Geodetic> reference;
  std::string reference_source = "given";
  if (src.reference) {
    reference = traffic::Geodetic{src.reference->x(), src.reference->y(), src.reference->z()};
  } else {
    reference = traffic::FirstPosition(log.records, true);
    reference_source = "the ownship's first report";
    if (!reference) {
      reference = traffic::FirstPosition(log.records);
      reference_source = "the first report";
    }
  }
  if (!reference) {
    throw std::invalid_argument(src.file + ": no report with a time and an altitude to take the reference point from");
  }
  const traffic::LocalNed frame(*reference);
  const traffic::TrackSet set = traffic::BuildTracks(log.records, frame, {src.max_gap, src.start_time});
  if (set.aircraft.empty()) {
    throw std::invalid_argument(src.file + ": no aircraft with at least two usable reports (" +
                                std::to_string(log.records.size()) + " position reports decoded)");
  }
  sc.name += ", traffic from " + std::filesystem::path(src.file).filename().string();
  sc.intruders.clear();
  sc.recorded_intruders.clear();
  long clashes = 0;
  for (const traffic::AircraftTrack& a : set.aircraft) {
    // The safety controller keys tracks by the 24 bits: a self-assigned address that equals
    // an ICAO one (sorted first) cannot be told apart and is left out.
    const bool taken = std::any_of(sc.recorded_intruders.begin(), sc.recorded_intruders.end(),
                                   [&a](const sim::RecordedIntruderSpec& r) { return r.address == a.address; });
    if (taken) {
      ++clashes;
      continue;
    }
    sc.recorded_intruders.push_back({a.callsign.substr(0, 8), a.address,
                                     std::make_shared<const dynamics::RecordedTrack>(a.track), a.pressure_altitude,
                                     a.outliers, a.emitter_category});
  }
  char line[512];
  std::string text;
  std::snprintf(line, sizeof line, "  traffic %s (%s): %ld bytes, %ld messages decoded, %ld skipped", src.file.c_str(),
                traffic::FormatName(format), log.bytes, log.decoded, log.skipped.total());
  text += line;
  for (int r = 0; r < static_cast<int>(traffic::SkipReason::kCount); ++r) {
    const auto reason = static_cast<traffic::SkipReason>(r);
    if (log.skipped[reason] == 0) continue;
    std::snprintf(line, sizeof line, " %s %ld", traffic::SkipReasonName(reason), log.skipped[reason]);
    text += line;
  }
  std::snprintf(line, sizeof line,
                "\n  reference %.6f, %.6f, %.1f m (%s); file time %.3f s is t = 0; %ld reports in %zu track(s)"
                " (left out: ownship %ld, no time %ld, no altitude %ld, duplicates %ld, short tracks %ld;"
                " reordered %ld; outliers %ld, heard but not flown)\n",
                reference->latitude_deg, reference->longitude_deg, reference->height_m, reference_source.c_str(),
                set.start_time, set.used, set.aircraft.size(), set.ownship, set.no_time, set.no_altitude,
                set.duplicates, set.short_tracks, set.reordered, set.outliers);
  text += line;
  for (const traffic::AircraftTrack& a : set.aircraft) {
    std::snprintf(line, sizeof line, "    %06X%s %-8s t = %.1f .. %.1f s, %zu reports\n", a.address,
                  a.self_assigned ? " (self-assigned)" : "", a.callsign.c_str(), a.track.start_time(), a.track.end_time(),
                  a.track.samples().size());
    text += line;
  }
  if (clashes > 0) {
    std::snprintf(line, sizeof line, "    %ld self-assigned address(es) equal to an ICAO one left out\n", clashes);
    text += line;
  }
  return text;
}

}  // namespace heliguard::examples
