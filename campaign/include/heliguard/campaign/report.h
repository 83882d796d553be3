// A campaign's report: encounters.csv (the rows by index), summary.json and the figures
// (min_separation.png, violations.png, navigation_delay.png, made by gnuplot from that CSV).
#pragma once

#include <heliguard/campaign/campaign.h>

#include <filesystem>
#include <string>
#include <vector>

namespace heliguard::campaign {

/// What the report says the campaign was.
struct ReportHeader {
  std::string identity;      ///< CampaignIdentity
  ModelKind model = ModelKind::kAssumption;
  std::uint64_t seed = 1;
  std::string wcert_source;  ///< where the reaction times came from, in words
  double r_min = 20.0;       ///< m, drawn on the separation histogram
};

/// Writes the report of `rows` (sorted by index) into `dir`, every file all or nothing, and
/// returns their summary. Throws std::invalid_argument for no rows, std::runtime_error if a file
/// or gnuplot fails.
Summary WriteReport(const std::filesystem::path& dir, const ReportHeader& header, const std::vector<EncounterRow>& rows);

/// The summary's figures as text, a line each, every line indented by two spaces and ending in
/// '\n' (the campaign program prints it): rates with their intervals, separations, the safety
/// mode's use and delay, ASTM F3442's events and, when flown unmitigated, the risk ratios.
std::string SummaryText(const Summary& s);

}  // namespace heliguard::campaign
