// GDL90 (FAA / Garmin 560-1058-00 Rev A) framing and the Heartbeat, Ownship and Traffic reports.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <heliguard/traffic/record.h>
#include <heliguard/traffic/skip.h>

namespace heliguard::traffic::gdl90 {

/// Message identifiers handled here.
inline constexpr std::uint8_t kHeartbeat = 0x00;
inline constexpr std::uint8_t kOwnshipReport = 0x0A;
inline constexpr std::uint8_t kTrafficReport = 0x14;

/// CRC-CCITT (polynomial 0x1021, initial value 0) over a message ID and its data, as GDL90 §2.2.3
/// defines it; transmitted least significant byte first.
std::uint16_t Crc(std::span<const std::uint8_t> bytes);

/// A Traffic (0x14) or Ownship (0x0A) report, decoded. Optional fields are empty where the
/// report says "no data".
struct TrafficReport {
  bool ownship = false;
  std::uint8_t alert_status = 0;   ///< s, 4 bits
  std::uint8_t address_type = 0;   ///< t, 4 bits
  std::uint32_t address = 0;       ///< 24 bits
  double latitude_deg = 0.0;       ///< 24-bit semicircles
  double longitude_deg = 0.0;
  std::optional<double> pressure_altitude_ft;  ///< 25 ft steps from -1000 ft; 0xFFF: none
  std::uint8_t misc = 0;           ///< m, 4 bits (track type, report type, air/ground)
  std::uint8_t nic = 0;            ///< navigation integrity category, 4 bits
  std::uint8_t nacp = 0;           ///< navigation accuracy category for position, 4 bits
  std::optional<double> horizontal_velocity_kt;  ///< 0xFFF: none
  std::optional<double> vertical_velocity_fpm;   ///< 64 fpm steps, signed; 0x800: none
  double track_deg = 0.0;          ///< 360/256 deg steps
  std::uint8_t emitter_category = 0;
  std::string callsign;            ///< trailing spaces removed, unprintable bytes as '?'
  std::uint8_t emergency = 0;      ///< emergency/priority code, 4 bits
  /// Not a wire field: the stream's clock when the report arrived (Decoder: the last Heartbeat
  /// with "UTC OK", s since 0000Z, plus 86400 s for each midnight passed); empty before one.
  std::optional<double> time_s;
};

/// In common units. The position is flagged invalid (SkipReason::kNoPosition) where the report
/// says so: latitude, longitude and NIC all zero (GDL90 §3.5.1.3). The track angle is kept only
/// when the report marks it a true track (a heading is not a course over ground).
TrafficRecord ToRecord(const TrafficReport& r);
bool HasPosition(const TrafficReport& r);

/// Heartbeat (0x00).
struct Heartbeat {
  std::uint8_t status1 = 0, status2 = 0;
  std::uint32_t timestamp_s = 0;  ///< seconds since 0000Z, 17 bits
  std::uint16_t message_counts = 0;
  bool utc_ok() const { return (status2 & 0x01) != 0; }
};

/// Stream decoder: feed it arbitrary bytes; it finds frames between 0x7E flags, removes the byte
/// stuffing (0x7D, next byte xor 0x20), checks the CRC and decodes the known messages. Anything
/// else is counted by reason and skipped; a valid frame after garbage is still found. Bytes
/// before the first flag are not counted; bytes between two flags are a frame to GDL90, so
/// other text there (a receiver interleaving NMEA, say) is counted, mostly as bad_crc. Time
/// has the Heartbeat's 1 s resolution: two reports of one aircraft within a second have the
/// same time (BuildTracks keeps the first).
class Decoder {
 public:
  Decoder();
  void Feed(std::span<const std::uint8_t> bytes);
  /// Ends the stream: a frame still open is counted as truncated.
  void Finish();
  /// Decoded reports since the last Take...() call.
  std::vector<TrafficReport> TakeTraffic();
  std::vector<Heartbeat> TakeHeartbeats();
  const SkipCounts& skipped() const { return skipped_; }
  long decoded() const { return decoded_; }
  /// The stream's clock (see TrafficReport::time_s), empty before the first valid Heartbeat.
  std::optional<double> clock() const { return clock_; }

 private:
  void EndFrame();
  void Tick(const Heartbeat& h);
  std::vector<std::uint8_t> frame_;
  bool in_frame_ = false;
  bool escape_ = false;
  std::vector<TrafficReport> traffic_;
  std::vector<Heartbeat> heartbeats_;
  SkipCounts skipped_;
  long decoded_ = 0;
  std::optional<double> clock_;
  std::uint32_t last_timestamp_ = 0;
  long days_ = 0;
};

/// Decodes one unstuffed message (ID + data, without CRC); nullopt with `reason` if it cannot.
std::optional<TrafficReport> DecodeTraffic(std::span<const std::uint8_t> message, SkipReason& reason);
/// Decodes a Heartbeat message (ID + 6 data bytes, without CRC); nullopt with `reason`: a wrong
/// length (kBadLength), a timestamp of 86400 s or more (kOutOfRange).
std::optional<Heartbeat> DecodeHeartbeat(std::span<const std::uint8_t> message, SkipReason& reason);

/// The longest frame either reader unstuffs (message and CRC): longer than any GDL90 message.
inline constexpr std::size_t kMaxFrameLength = 1024;

/// The messages of one UDP datagram (a receiver sends whole frames, one or more a datagram),
/// unstuffed into the reader's own buffer: no allocation. Framing, checks and counts are the
/// stream Decoder's, the datagram taken as a whole stream (fed, then finished): bytes before the
/// first flag are not counted; a frame shorter than an ID and its CRC, or ending in an escape, is
/// kTruncated, as is one the datagram leaves open; a CRC mismatch is kBadCrc; a frame longer than
/// kMaxFrameLength is kBadLength and the bytes up to the next flag are dropped. Which messages are
/// known and whether their fields are valid is the caller's: DecodeTraffic, DecodeHeartbeat.
class DatagramReader {
 public:
  explicit DatagramReader(std::span<const std::uint8_t> datagram) : bytes_(datagram) {}
  /// The next message whose CRC verifies (ID and data, the CRC removed), valid until the next
  /// call; empty at the end of the datagram.
  std::optional<std::span<const std::uint8_t>> Next(SkipCounts& skipped);

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
  bool in_frame_ = false;
  std::array<std::uint8_t, kMaxFrameLength> frame_{};
};

/// Encodes a report's message (ID + 27 data bytes). Throws std::invalid_argument for a field
/// that does not fit its bits (named).
std::vector<std::uint8_t> EncodeTraffic(const TrafficReport& r);
/// Encodes a Heartbeat's message (ID + 6 data bytes); the timestamp must be < 86400 s.
std::vector<std::uint8_t> EncodeHeartbeat(const Heartbeat& h);
/// Frames a message: flag, stuffed message and CRC, flag.
std::vector<std::uint8_t> Frame(std::span<const std::uint8_t> message);

}  // namespace heliguard::traffic::gdl90
