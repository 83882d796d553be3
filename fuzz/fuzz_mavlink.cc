// MAVLink under libFuzzer: arbitrary bytes (raw or .tlog) never crash the decoder; fed in two
// pieces, or in chunks through a decoder that compacts its buffer often, they decode as fed whole;
// the input as an ADSB_VEHICLE payload with a valid checksum reaches the message decoder; a
// decoded message re-encodes to itself; walked as one UDP datagram, every frame lies inside it.
#include <heliguard/traffic/mavlink.h>
#include <heliguard/traffic/mavlink_autopilot.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "require.h"
#include <vector>

namespace mavlink = heliguard::traffic::mavlink;

namespace {

using heliguard::fuzz::Require;

struct Outcome {
  std::size_t vehicles = 0;
  long skipped = 0;
};

Outcome Decode(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  mavlink::Decoder d;
  d.Feed(a);
  d.Feed(b);
  d.Finish();
  return {d.TakeVehicles().size(), d.skipped().total()};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const Outcome whole = Decode(bytes, {});
  const std::size_t cut = size == 0 ? 0 : data[0] % (size + 1);
  const Outcome split = Decode(bytes.first(cut), bytes.subspan(cut));
  Require(whole.vehicles == split.vehicles && whole.skipped == split.skipped);

  // The same bytes through a decoder that compacts its buffer after 16 bytes, fed in chunks of
  // the input's choosing (1 to 64 bytes): the same as fed whole.
  if (size > 1) {
    mavlink::Decoder d(mavlink::Framing::kDetect, 16);
    const std::size_t chunk = 1 + data[1] % 64;
    for (std::size_t at = 0; at < size; at += chunk) d.Feed(bytes.subspan(at, std::min(chunk, size - at)));
    d.Finish();
    Require(d.TakeVehicles().size() == whole.vehicles && d.skipped().total() == whole.skipped);
  }

  // Past the checksum: the input as a payload, framed correctly (at most 255 bytes).
  const auto payload = bytes.first(std::min<std::size_t>(size, 255));
  mavlink::Decoder d;
  d.Feed(mavlink::EncodeFrame(mavlink::kAdsbVehicleId, mavlink::kAdsbVehicleCrcExtra, payload));
  d.Finish();
  const std::vector<mavlink::AdsbVehicle> got = d.TakeVehicles();
  Require(got.size() + static_cast<std::size_t>(d.skipped().total()) == 1);
  if (!got.empty()) {
    const std::vector<std::uint8_t> once = mavlink::EncodeAdsbVehicle(got[0]);
    mavlink::Decoder again;
    again.Feed(once);
    again.Finish();
    const std::vector<mavlink::AdsbVehicle> back = again.TakeVehicles();
    Require(back.size() == 1 && mavlink::EncodeAdsbVehicle(back[0]) == once);
  }

  // The input as one UDP datagram: every frame found lies inside it, each step moves forward, and
  // the autopilot-side decoders take any payload of their ids (a field out of range is a reason,
  // not a crash).
  mavlink::DatagramReader reader(bytes);
  heliguard::traffic::SkipCounts skipped;
  const std::uint8_t* last = data;
  while (const std::optional<mavlink::FrameView> f = reader.Next(skipped)) {
    Require(f->payload.data() > last && f->payload.data() + f->payload.size() + 2 <= data + size);
    last = f->payload.data();
    heliguard::traffic::SkipReason reason{};
    switch (f->id) {
      case mavlink::kHeartbeatId: Require(mavlink::DecodeHeartbeat(f->payload, reason).has_value()); break;
      case mavlink::kAttitudeId: (void)mavlink::DecodeAttitude(f->payload, reason); break;
      case mavlink::kLocalPositionNedId: (void)mavlink::DecodeLocalPositionNed(f->payload, reason); break;
      case mavlink::kGlobalPositionIntId: (void)mavlink::DecodeGlobalPositionInt(f->payload, reason); break;
      case mavlink::kSetPositionTargetLocalNedId:
        (void)mavlink::DecodeSetPositionTargetLocalNed(f->payload, reason);
        break;
      case mavlink::kCollisionId: (void)mavlink::DecodeCollision(f->payload, reason); break;
      default: break;
    }
  }
  Require(skipped.total() <= static_cast<long>(size));
  return 0;
}
