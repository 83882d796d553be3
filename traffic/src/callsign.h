// Private: call signs as they leave a decoder.
#pragma once

#include <string>
#include <string_view>

namespace heliguard::traffic::internal {

/// Up to the first NUL, trailing spaces removed, any byte outside printable ASCII replaced by
/// '?', so that a call sign is always safe to print in a CSV or a log line.
inline std::string CleanCallsign(std::string_view raw) {
  std::string out;
  for (char c : raw) {
    if (c == '\0') break;
    out.push_back(c >= 0x20 && c <= 0x7E ? c : '?');
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace heliguard::traffic::internal
