// A campaign's results file: one field list gives the rows' header, writer, reader and
// gnuplot columns; reading a file a kill may have cut; the identity a resumed campaign must match.
#pragma once

#include <heliguard/campaign/campaign.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace heliguard::campaign {

/// One column of the results file: its name, how its value is written ("%.6f" for reals, whole
/// numbers as they are) and where it lives in an EncounterRow.
struct RowField {
  enum class Kind { kIndex, kSeed, kReal, kCount, kFlag };
  std::string_view name;
  Kind kind;
  void* (*at)(EncounterRow& row);
};
/// The columns, in file order: RowHeader, FormatRow, ParseRow and RowColumn are made from it.
const std::vector<RowField>& RowFields();
/// The 1-based column of `name` (gnuplot's `$N`); throws std::invalid_argument if unknown.
int RowColumn(std::string_view name);

/// Reads the rows of `file` (none if it does not exist), by encounter index. A last line cut by
/// a kill (no newline, or not a whole row) is left out and, with `repair`, cut from the file, so
/// that its encounter is flown again; a bad line elsewhere, a header that is not RowHeader(), or
/// an encounter that appears twice is a std::invalid_argument naming the line. `cut`, if given,
/// is set to whether a last line was left out.
std::map<long, EncounterRow> ReadResults(const std::filesystem::path& file, bool repair, bool* cut = nullptr);

/// What a campaign's rows depend on, as text: every CampaignParams field that changes what is
/// flown, the contents (not names) of the model and WCERT files, and the row header (a new
/// column is a new campaign). `model_file` and `wcert_file` may be empty (not used). The code is
/// not hashed: the leading "heliguard campaign vN" names the flying code's behaviour, and a change
/// that moves any row (however little) raises N, so that no campaign is resumed by code that
/// would have flown its first rows differently.
std::string CampaignIdentity(const CampaignParams& params, const std::string& model_file,
                             const std::string& wcert_file);
/// The identity in `dir`/campaign.json: written if absent (atomically); otherwise it must
/// equal `identity`, else std::invalid_argument says which campaign the directory holds.
void CheckIdentity(const std::filesystem::path& dir, const std::string& identity);

/// FNV-1a (64 bits) of a file's bytes, in hexadecimal; std::invalid_argument if unreadable.
std::string ContentHash(const std::filesystem::path& file);

}  // namespace heliguard::campaign
