// Why a decoder skipped something, and counts by reason: shared by every wire format.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace heliguard::traffic {

/// Why a frame, message or row was skipped. Every decoder takes arbitrary bytes; whatever it
/// cannot use is counted under one of these and skipped, never thrown.
enum class SkipReason : std::uint8_t {
  kBadCrc,       ///< checksum mismatch
  kTruncated,    ///< the input ended, or a flag came, before the frame was complete
  kUnknownId,    ///< a well-formed message of a type not decoded here
  kBadLength,    ///< a known message whose length is wrong for its type
  kUnsupported,  ///< a frame feature not handled (for example MAVLink incompatibility flags)
  kOutOfRange,   ///< a field outside its defined range (latitude beyond 90 deg, ...)
  kNonFinite,    ///< a number that is NaN or infinite
  kNoPosition,   ///< a report whose position is flagged invalid or left empty
  kBadSyntax,    ///< text that does not parse (a CSV row with a bad number or too few columns)
  kCount
};

/// Stable lower-case name ("bad_crc", ...), as printed by adsb_dump.
const char* SkipReasonName(SkipReason r);

/// Counts of skipped items by reason.
class SkipCounts {
 public:
  void Add(SkipReason r) { ++counts_[static_cast<std::size_t>(r)]; }
  long operator[](SkipReason r) const { return counts_[static_cast<std::size_t>(r)]; }
  long total() const;
  SkipCounts& operator+=(const SkipCounts& other);

 private:
  std::array<long, static_cast<std::size_t>(SkipReason::kCount)> counts_{};
};

}  // namespace heliguard::traffic
