// The wire-format interface: a stream decoder and encoder per format, found by name in one
// registry. A new format is one file (its WireFormat) and one line in src/wire_formats.cc, or
// a RegisterWireFormat() call from a program.
#pragma once

#include <heliguard/traffic/record.h>
#include <heliguard/traffic/skip.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace heliguard::traffic {

/// Decodes one stream of a format: bytes in (in pieces of any size), position reports out.
/// Never throws for the stream's content: what cannot be used is counted in skipped().
class StreamDecoder {
 public:
  virtual ~StreamDecoder() = default;
  virtual void Feed(std::span<const std::uint8_t> bytes) = 0;
  /// The stream has ended: a message cut short is counted as skipped.
  virtual void Finish() = 0;
  /// Appends the reports decoded since the last call; reports without a valid position are
  /// left out and counted as SkipReason::kNoPosition.
  virtual void TakeRecords(std::vector<TrafficRecord>& out) = 0;
  virtual long decoded() const = 0;         ///< messages or rows decoded (of any kind)
  virtual SkipCounts skipped() const = 0;   ///< everything left out so far, and why
  /// Why the stream's header cannot be used (a CSV without a required column); empty if it can.
  virtual std::string header_error() const { return {}; }
};

/// Writes records as one stream of a format, record by record (each with a time).
class StreamEncoder {
 public:
  virtual ~StreamEncoder() = default;
  /// What the stream starts with (a CSV header); called once, before the first record.
  virtual void Begin(std::vector<std::uint8_t>& /*out*/) {}
  /// Throws std::invalid_argument naming the field that does not fit the format.
  virtual void Append(const TrafficRecord& record, std::vector<std::uint8_t>& out) = 0;
};

/// A wire format.
struct WireFormat {
  std::string name;                   ///< "gdl90": what --format and scenario files say
  std::vector<std::string> suffixes;  ///< file name endings that suggest it, lower case (".gdl90")
  std::function<std::unique_ptr<StreamDecoder>()> make_decoder;
  std::function<std::unique_ptr<StreamEncoder>()> make_encoder;  ///< empty: a read-only format
  /// Whether a stream that starts with these bytes (up to kSniffBytes of them) is in this
  /// format, from its content alone: a valid message or header, not a guess from one byte.
  /// Empty: never recognized from content.
  std::function<bool(std::span<const std::uint8_t> head)> sniff{};
};

/// How many of a stream's first bytes FormatFromContent() looks at.
inline constexpr std::size_t kSniffBytes = 512;

/// Adds a format to the registry (thread-safe). Throws std::invalid_argument for an empty or
/// taken name, or no decoder.
void RegisterWireFormat(WireFormat format);
/// The format registered as `format`; std::invalid_argument naming it and the known ones if none.
const WireFormat& FindWireFormat(Format format);
/// Every registered format's name: the shipped ones, then the registered ones in order.
std::vector<std::string> WireFormatNames();

}  // namespace heliguard::traffic
