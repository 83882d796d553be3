// Names of skip reasons and formats, and the skip counters.
#include <heliguard/traffic/record.h>
#include <heliguard/traffic/skip.h>

#include <stdexcept>

namespace heliguard::traffic {

const char* SkipReasonName(SkipReason r) {
  switch (r) {
    case SkipReason::kBadCrc: return "bad_crc";
    case SkipReason::kTruncated: return "truncated";
    case SkipReason::kUnknownId: return "unknown_id";
    case SkipReason::kBadLength: return "bad_length";
    case SkipReason::kUnsupported: return "unsupported";
    case SkipReason::kOutOfRange: return "out_of_range";
    case SkipReason::kNonFinite: return "non_finite";
    case SkipReason::kNoPosition: return "no_position";
    case SkipReason::kBadSyntax: return "bad_syntax";
    case SkipReason::kCount: break;
  }
  return "?";
}

long SkipCounts::total() const {
  long sum = 0;
  for (long c : counts_) sum += c;
  return sum;
}

SkipCounts& SkipCounts::operator+=(const SkipCounts& other) {
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
  return *this;
}

}  // namespace heliguard::traffic
