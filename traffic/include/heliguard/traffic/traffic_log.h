// Whole traffic files: decode any of the three formats, then build one recorded track per
// aircraft in a local NED frame for replay as intruders.
#pragma once

#include <heliguard/dynamics/intruder.h>
#include <heliguard/traffic/geodesy.h>
#include <heliguard/traffic/record.h>
#include <heliguard/traffic/skip.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace heliguard::traffic {

/// What a decoder made of a byte stream.
struct TrafficLog {
  Format format = Format::kGdl90;
  std::vector<TrafficRecord> records;  ///< position reports in stream order (ownship included)
  long decoded = 0;   ///< messages or rows decoded (GDL90 Heartbeats included)
  long bytes = 0;     ///< input size
  SkipCounts skipped;
  /// OpenSky: why the header cannot be used (opensky::Reader::header_error), else empty.
  std::string header_error;
};

/// Decodes a whole stream. Never throws for its content: what cannot be used is in `skipped`
/// (reports decoded without a valid position are counted there as no_position).
TrafficLog DecodeTraffic(std::span<const std::uint8_t> bytes, Format format);

/// Encodes records (each with a time) as a stream of `format`, the inverse of DecodeTraffic up
/// to each format's resolution: GDL90 gets a Heartbeat (UTC OK) whenever the whole second of
/// the time changes, its time being the UTC second of the day, and NIC 8 / NACp 8 on every
/// report; MAVLink is written as a telemetry log (the times must be UNIX times, >= 2000);
/// OpenSky as CSV with lastposupdate = time. Throws std::invalid_argument naming the record
/// and field that does not fit.
std::vector<std::uint8_t> EncodeTraffic(const std::vector<TrafficRecord>& records, Format format);

/// The format a file name suggests: .gdl90 / .gdl -> GDL90, .tlog / .mavlink -> MAVLink,
/// .csv -> OpenSky; empty for anything else.
std::optional<Format> FormatFromPath(const std::string& path);
/// The format of a stream that starts with `head` (its first kSniffBytes, or all of a shorter
/// stream), recognized from its content: the one registered format whose WireFormat::sniff
/// accepts it; empty when none does, or more than one.
std::optional<Format> FormatFromContent(std::span<const std::uint8_t> head);
/// FormatFromContent() on the first bytes of the file at `path`; std::runtime_error naming it
/// if it cannot be read.
std::optional<Format> FormatFromFileContent(const std::string& path);

/// Reads and decodes a file. Throws std::runtime_error naming the path if it cannot be read,
/// and std::invalid_argument naming the path and the problem for an OpenSky header that
/// cannot be used (a required column missing).
TrafficLog ReadTrafficFile(const std::string& path, Format format);

/// The first traffic report in time (not ownship) with a time and an altitude, or with `ownship`
/// the ownship's first (a GDL90 Ownship Report, a .daa file's first aircraft): a replay's
/// reference point is where the file's ownship was, else the first traffic report. Empty if
/// there is none.
std::optional<Geodetic> FirstPosition(const std::vector<TrafficRecord>& records, bool ownship = false);

/// How reports become tracks.
struct TrackOptions {
  /// s: a silence longer than this breaks the track (RecordedTrack::max_gap), > 0.
  double max_gap = 30.0;
  /// The file time (TrafficRecord::time_s) that becomes t = 0; empty: the earliest report.
  std::optional<double> start_time;
  /// m/s, > 0: a report whose position is farther from the aircraft's last kept one than this
  /// speed covers, while the next report is not, is an outlier (a glitch: a corrupted or
  /// misdecoded position), not the aircraft's motion. 250 m/s is above any low-altitude
  /// traffic (helicopters to 85 m/s, light aircraft to 80) and far below what a 1 km jump in a
  /// second implies. A lasting jump (the next report agreeing with the new place) is kept.
  double max_speed = 250.0;
};

/// One aircraft of a file.
struct AircraftTrack {
  std::uint32_t address = 0;
  bool self_assigned = false;  ///< see TrafficRecord::self_assigned
  std::string callsign;  ///< the last non-empty one reported
  dynamics::RecordedTrack track;  ///< the aircraft's motion, without the outliers
  bool pressure_altitude = false;  ///< some of its altitudes were barometric (TrafficRecord::pressure_altitude)
  /// The reports found to be outliers (TrackOptions::max_speed), in time order: heard, but
  /// not where the aircraft was. A replay delivers them as they were recorded.
  std::vector<dynamics::TrackSample> outliers;
  std::uint8_t emitter_category = 0;  ///< the last non-zero one reported (TrafficRecord::emitter_category)
};

/// The aircraft of a file, with what was left out and why.
struct TrackSet {
  std::vector<AircraftTrack> aircraft;  ///< ICAO addresses ascending, then self-assigned ones
  double start_time = 0.0;  ///< file time of t = 0, s
  long used = 0;            ///< reports that became track samples
  long ownship = 0;         ///< GDL90 Ownship Reports (the receiver's aircraft): not traffic
  long no_time = 0;         ///< reports before the stream had a clock
  long no_altitude = 0;     ///< reports without an altitude
  long duplicates = 0;      ///< a second report of an aircraft at the same time: the first is kept
  long reordered = 0;       ///< reports older than one already seen for the aircraft (sorted in, kept)
  long short_tracks = 0;    ///< aircraft with fewer than two usable reports (left out)
  long outliers = 0;        ///< reports out of their aircraft's motion (AircraftTrack::outliers)
};

/// Groups `records` by address (an ICAO address apart from the same bits self-assigned), sorts
/// each aircraft's reports by time (so out-of-order reports are used in their place), drops
/// duplicates, converts positions to `frame` and sets the outliers apart. Throws
/// std::invalid_argument for options out of range.
TrackSet BuildTracks(const std::vector<TrafficRecord>& records, const LocalNed& frame,
                     const TrackOptions& options = {});

}  // namespace heliguard::traffic
