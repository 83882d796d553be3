// A MAVLink candidate frame read at its start marker: its layout, id, sender and checksum (private
// to the traffic library; the stream decoder and the datagram reader read frames alike).
#pragma once

#include <heliguard/traffic/mavlink.h>

#include <cstddef>
#include <cstdint>
#include <span>

#include "little_endian.h"

namespace heliguard::traffic::mavlink::frame {

inline constexpr std::size_t kHeader = 10;  // STX, len, incompat, compat, seq, sysid, compid, id x3
inline constexpr std::size_t kHeader1 = 6;  // MAVLink 1: STX, len, seq, sysid, compid, id
inline constexpr std::size_t kChecksum = 2;
inline constexpr std::size_t kSignature = 13;

/// The header's length for a frame starting with `marker` (kStx1: MAVLink 1, else 2).
inline std::size_t HeaderLength(std::uint8_t marker) { return marker == kStx1 ? kHeader1 : kHeader; }

/// What the header at `b` says (HeaderLength(b[0]) bytes must be there).
struct Layout {
  bool v1 = false;
  std::size_t header = 0;     ///< bytes before the payload
  std::size_t length = 0;     ///< payload bytes
  std::uint8_t incompat = 0;  ///< incompatibility flags (0 in MAVLink 1)
  std::size_t total = 0;      ///< the whole frame: header, payload, checksum, signature
  std::uint32_t id = 0;
};

inline Layout LayoutAt(const std::uint8_t* b) {
  Layout f;
  f.v1 = b[0] == kStx1;
  f.header = HeaderLength(b[0]);
  f.length = b[1];
  f.incompat = f.v1 ? 0 : b[2];
  f.total = ClaimedFrameLength(std::span(b, 3));
  f.id = f.v1 ? b[5] : (std::uint32_t{b[7]} | std::uint32_t{b[8]} << 8 | std::uint32_t{b[9]} << 16);
  return f;
}

/// The frame's sender and sequence number.
inline FrameHeader SenderAt(const std::uint8_t* b, const Layout& f) {
  return f.v1 ? FrameHeader{b[2], b[3], b[4]} : FrameHeader{b[4], b[5], b[6]};
}

/// Whether the checksum of the whole frame at `b` (f.total bytes) verifies with `crc_extra`.
inline bool ChecksumVerifies(const std::uint8_t* b, const Layout& f, std::uint8_t crc_extra) {
  std::uint16_t crc = Crc(std::span(b + 1, f.header - 1 + f.length));
  crc = Crc(std::span(&crc_extra, 1), crc);
  return crc == ReadLittleEndian<std::uint16_t>(b + f.header + f.length);
}

}  // namespace heliguard::traffic::mavlink::frame
