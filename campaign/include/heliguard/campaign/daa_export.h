// A campaign's encounter as traffic records, for a DAIDALUS .daa file (traffic::Format::kDaa):
// the encounter without avoidance, the ownship on its undisturbed leg and every intruder on its
// true path, so that DAIDALUS can be run on the same encounter beside heliguard.
#pragma once

#include <heliguard/campaign/campaign.h>
#include <heliguard/traffic/geodesy.h>
#include <heliguard/traffic/record.h>

#include <filesystem>
#include <vector>

namespace heliguard::campaign {

/// Records at t = 0, period, ... up to the scenario's duration (file time t s): at each, first
/// the ownship ("OWNSHIP", TrafficRecord::ownship) at its start plus its start velocity times
/// t, then each intruder known then, named by its callsign, at its true state; positions through
/// `frame` (the scenario's NED origin at the frame's reference), with ground speed, track and
/// vertical rate from the velocities. Throws std::invalid_argument for a period that is not > 0.
std::vector<traffic::TrafficRecord> EncounterRecords(const Encounter& encounter, const traffic::LocalNed& frame,
                                                     double period = 1.0);

/// Writes EncounterRecords(encounter, frame) to `path` as a DAIDALUS .daa file, whole or not at
/// all (written beside it as `path`.partial, then renamed). Throws std::runtime_error naming the
/// file when it cannot be written.
void WriteEncounterDaa(const Encounter& encounter, const traffic::LocalNed& frame, const std::filesystem::path& path);

}  // namespace heliguard::campaign
