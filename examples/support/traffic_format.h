// The wire format of a traffic file, for the programs that read or write one.
#pragma once

#include <heliguard/traffic/record.h>
#include <heliguard/traffic/traffic_log.h>
#include <heliguard/traffic/wire_format.h>

#include <string>

#include "cli.h"

namespace heliguard::examples {

/// `name` (a --format value or a scenario's) when given, else what `path`'s extension says,
/// else what its first bytes say (traffic::FormatFromFileContent); a UsageError naming the
/// file when none tells.
inline traffic::Format ChooseFormat(const std::string& name, const std::string& path) {
  if (!name.empty()) return traffic::ParseFormat(name);
  if (const auto by_name = traffic::FormatFromPath(path)) return *by_name;
  if (const auto by_content = traffic::FormatFromFileContent(path)) return *by_content;
  std::string names;
  for (const std::string& n : traffic::WireFormatNames()) names += (names.empty() ? "" : "|") + n;
  throw UsageError("cannot tell the format of " + path + " from its name or its first bytes: give --format " + names);
}

}  // namespace heliguard::examples
