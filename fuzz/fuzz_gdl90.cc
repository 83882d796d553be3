// GDL90 under libFuzzer: arbitrary bytes never crash the stream decoder; fed in two pieces
// they decode as fed whole; the same bytes framed with a valid CRC reach the message
// decoders; a decoded report re-encodes to itself; read as one datagram, the same frames.
#include <heliguard/traffic/gdl90.h>

#include <cstddef>
#include <cstdint>
#include <span>

#include "require.h"

namespace gdl90 = heliguard::traffic::gdl90;

namespace {

using heliguard::fuzz::Require;

struct Outcome {
  std::size_t traffic = 0, heartbeats = 0;
  long skipped = 0;
};

Outcome Decode(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  gdl90::Decoder d;
  d.Feed(a);
  d.Feed(b);
  d.Finish();
  return {d.TakeTraffic().size(), d.TakeHeartbeats().size(), d.skipped().total()};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const Outcome whole = Decode(bytes, {});
  const std::size_t cut = size == 0 ? 0 : data[0] % (size + 1);
  const Outcome split = Decode(bytes.first(cut), bytes.subspan(cut));
  Require(whole.traffic == split.traffic && whole.heartbeats == split.heartbeats && whole.skipped == split.skipped);

  if (size > 0) {
    // Past the CRC: the input as a message, framed correctly.
    const Outcome framed = Decode(gdl90::Frame(bytes), {});
    Require(framed.traffic + framed.heartbeats + static_cast<std::size_t>(framed.skipped) == 1);
    heliguard::traffic::SkipReason reason{};
    if (const auto r = gdl90::DecodeTraffic(bytes, reason)) {
      const std::vector<std::uint8_t> once = gdl90::EncodeTraffic(*r);
      const auto again = gdl90::DecodeTraffic(once, reason);
      Require(again.has_value() && gdl90::EncodeTraffic(*again) == once);
    }
  }

  // The input as one UDP datagram: every frame is one outcome in both readers, a message the
  // datagram reader returns being one the stream decoder decodes or counts (an unknown ID, a field
  // that does not decode); the checksum failures are the same.
  gdl90::DatagramReader reader(bytes);
  heliguard::traffic::SkipCounts skipped;
  std::size_t messages = 0;
  while (const auto m = reader.Next(skipped)) {
    Require(!m->empty() && m->size() + 2 <= gdl90::kMaxFrameLength);
    ++messages;
  }
  gdl90::Decoder stream;
  stream.Feed(bytes);
  stream.Finish();
  using heliguard::traffic::SkipReason;
  Require(stream.skipped()[SkipReason::kBadCrc] == skipped[SkipReason::kBadCrc]);
  Require(messages + static_cast<std::size_t>(skipped.total()) ==
          whole.traffic + whole.heartbeats + static_cast<std::size_t>(whole.skipped));
  return 0;
}
