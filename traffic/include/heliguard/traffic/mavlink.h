// MAVLink 2 framing and the ADSB_VEHICLE message (id 246) as the current common.xml defines it.
#pragma once

#include <heliguard/traffic/record.h>
#include <heliguard/traffic/skip.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace heliguard::traffic::mavlink {

inline constexpr std::uint8_t kStx = 0xFD;   ///< MAVLink 2 start-of-frame marker
inline constexpr std::uint8_t kStx1 = 0xFE;  ///< MAVLink 1 start-of-frame marker
/// The time stamps a telemetry log's records may carry: microseconds since 1970, from the year
/// 2000 (inclusive) to 2100 (exclusive); anything else before a start marker is not a log's.
inline constexpr std::uint64_t kTlogEarliestUs = 946684800ull * 1000000ull;
inline constexpr std::uint64_t kTlogLatestUs = 4102444800ull * 1000000ull;
inline constexpr std::uint32_t kAdsbVehicleId = 246;
inline constexpr std::uint8_t kAdsbVehicleCrcExtra = 184;
inline constexpr std::size_t kAdsbVehicleLength = 38;  ///< payload bytes before truncation
inline constexpr std::uint8_t kIncompatSigned = 0x01;  ///< a 13-byte signature follows the checksum

/// ADSB_FLAGS bits: which fields are valid.
enum AdsbFlags : std::uint16_t {
  kValidCoords = 1,
  kValidAltitude = 2,
  kValidHeading = 4,
  kValidVelocity = 8,
  kValidCallsign = 16,
  kValidSquawk = 32,
  kSimulated = 64,
  kVerticalVelocityValid = 128,
  kBaroValid = 256,
  kSourceUat = 32768,
};

/// CRC-16/MCRF4XX (MAVLink's X.25 "accumulate"), starting from `crc`.
std::uint16_t Crc(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0xFFFF);
/// The CRC extra of message `id` for the messages whose frames this decoder can verify
/// (ADSB_VEHICLE and the common ones an autopilot interleaves: HEARTBEAT, SYS_STATUS,
/// SYSTEM_TIME, GPS_RAW_INT, ATTITUDE, ATTITUDE_QUATERNION, LOCAL_POSITION_NED,
/// GLOBAL_POSITION_INT; and what a detect-and-avoid companion sends: SET_POSITION_TARGET_LOCAL_NED,
/// COLLISION); empty for any other id.
std::optional<std::uint8_t> CrcExtra(std::uint32_t id);

/// ADSB_VEHICLE with its wire units, plus the frame header it came in.
struct AdsbVehicle {
  std::uint32_t icao_address = 0;
  std::int32_t lat_e7 = 0;          ///< degE7
  std::int32_t lon_e7 = 0;          ///< degE7
  std::int32_t altitude_mm = 0;     ///< mm above mean sea level
  std::uint16_t heading_cdeg = 0;   ///< course over ground, cdeg, < 36000
  std::uint16_t hor_velocity_cms = 0;  ///< cm/s
  std::int16_t ver_velocity_cms = 0;   ///< cm/s, positive up
  std::uint16_t flags = 0;          ///< AdsbFlags
  std::uint16_t squawk = 0;
  std::uint8_t altitude_type = 0;   ///< ADSB_ALTITUDE_TYPE: 0 pressure (QNH), 1 geometric
  std::string callsign;             ///< up to 8 characters (the 9th wire byte is a NUL)
  std::uint8_t emitter_type = 0;    ///< ADSB_EMITTER_TYPE
  std::uint8_t tslc = 0;            ///< s since the last communication
  // The frame, not the message:
  std::uint8_t sequence = 0, system_id = 0, component_id = 0;
  /// From a telemetry log (.tlog), where each frame is preceded by its UNIX time in
  /// microseconds, big-endian (the format QGroundControl, Mission Planner and MAVProxy write):
  /// those 8 bytes in seconds, when they read as a time in 2000..2099. Empty in a raw stream.
  std::optional<double> time_s;
};

/// In common units, with the invalid fields (by flags) left empty. The position needs
/// kValidCoords (HasPosition).
TrafficRecord ToRecord(const AdsbVehicle& v);
bool HasPosition(const AdsbVehicle& v);
/// The ADSB_VEHICLE of a record, to the wire's resolution (the frame header left at its
/// defaults); the inverse of ToRecord. Throws std::invalid_argument naming the field that does
/// not fit (a position or altitude beyond 32 bits of its unit, a track outside [0, 360] deg, a
/// speed or vertical rate beyond 16 bits of cm/s).
AdsbVehicle FromRecord(const TrafficRecord& r);

/// Stream decoder: feed it arbitrary bytes (a raw link or a .tlog). MAVLink 2 frames, and
/// MAVLink 1 frames (0xFE, no truncation, no signature), are decoded. A candidate frame is
/// accepted only when its checksum verifies; after a failed candidate, the search resumes one
/// byte after its start marker, so garbage does not hide a later frame (only a random
/// candidate that passes the 16-bit checksum by chance, about 1 in 65536, would consume bytes).
/// A candidate whose id has no known CRC extra cannot be verified and is counted as
/// unknown_id (a real message of another type, or noise); a verified frame of a type not
/// decoded here (HEARTBEAT, ...) is counted as unknown_id and consumed whole. Signed frames are
/// accepted without checking the signature (no key is configured); frames with any other
/// incompatibility flag are counted as unsupported. Payloads are zero-extended to the
/// message's length (MAVLink 2 truncates trailing zeros); bytes beyond it (extension fields of
/// a newer dialect) are ignored.
///
/// Framing: a telemetry log (8-byte time before each frame) or a raw stream. kDetect decides
/// from the first 9 bytes: a log starts with a valid time followed by a start marker. In a log
/// the 8 bytes after each verified frame are taken as the next frame's time and not searched,
/// and a frame that cannot be verified is skipped whole when valid times surround it.
enum class Framing { kDetect, kRaw, kTlog };

class Decoder {
 public:
  /// `compact_after`: searched bytes are dropped from the buffer once there are more than
  /// this many (> 8; tests and the fuzzer use small values to exercise it).
  explicit Decoder(Framing framing = Framing::kDetect, std::size_t compact_after = std::size_t{1} << 16);
  void Feed(std::span<const std::uint8_t> bytes);
  /// Ends the stream: an incomplete frame still pending is counted as truncated.
  void Finish();
  std::vector<AdsbVehicle> TakeVehicles();
  const SkipCounts& skipped() const { return skipped_; }
  long decoded() const { return decoded_; }
  /// kDetect until the first 9 bytes (or the end of a shorter stream), then what was detected.
  Framing framing() const { return framing_; }

 private:
  void Parse();
  std::size_t ClaimedLength(std::size_t p) const;      // what the candidate at p says its frame takes
  std::optional<double> TimeBefore(std::size_t p) const;  // a valid .tlog time in the 8 bytes before p
  std::vector<std::uint8_t> buffer_;  // up to 8 bytes of context (a .tlog time), then pending bytes
  std::size_t next_ = 0;              // where the search for a start marker resumes (may be past the end)
  std::size_t dropped_ = 0;           // stream bytes compacted away before buffer_
  Framing framing_;
  std::size_t compact_after_;
  bool finishing_ = false;
  std::vector<AdsbVehicle> vehicles_;
  SkipCounts skipped_;
  long decoded_ = 0;
};

/// Decodes an ADSB_VEHICLE payload (already zero-extended or not); nullopt with `reason` for a
/// field out of range: latitude, longitude, heading or altitude (beyond 100 km) where flagged
/// valid, an altitude type other than 0 or 1, an ICAO address beyond 24 bits.
std::optional<AdsbVehicle> DecodeAdsbVehicle(std::span<const std::uint8_t> payload, SkipReason& reason);

/// The longest MAVLink 2 frame: header, 255 payload bytes, checksum, signature.
inline constexpr std::size_t kMaxFrameLength = 10 + 255 + 2 + 13;
using FrameBytes = std::array<std::uint8_t, kMaxFrameLength>;

/// A frame's sender and sequence number.
struct FrameHeader {
  std::uint8_t sequence = 0;
  std::uint8_t system_id = 1;
  std::uint8_t component_id = 1;
};

/// EncodeFrame into `out` (no allocation); returns the frame's length in bytes. The same errors.
std::size_t EncodeFrameInto(std::uint32_t id, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                            const FrameHeader& header, FrameBytes& out);
/// Encodes a MAVLink 2 frame of message `id` (payload truncated of trailing zeros, as MAVLink 2
/// senders do; at least one byte is kept). Throws std::invalid_argument for a payload longer
/// than 255 bytes or an id beyond 24 bits.
std::vector<std::uint8_t> EncodeFrame(std::uint32_t id, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                                      std::uint8_t sequence = 0, std::uint8_t system_id = 1,
                                      std::uint8_t component_id = 1);
/// The ADSB_VEHICLE frame of `v` (header fields from `v`). Throws std::invalid_argument for a
/// callsign longer than 8 characters.
std::vector<std::uint8_t> EncodeAdsbVehicle(const AdsbVehicle& v);
/// EncodeAdsbVehicle into `out` (no allocation); returns the frame's length.
std::size_t Encode(const AdsbVehicle& v, FrameBytes& out);
/// Appends `frame` to a telemetry log: its UNIX time in microseconds, big-endian, then the frame.
void AppendTlog(std::vector<std::uint8_t>& log, std::uint64_t time_us, std::span<const std::uint8_t> frame);

/// The bytes a frame whose first 3 bytes are `head` claims to take (marker, header, payload,
/// CRC, and the signature when its flag is set): MAVLink 1 when head[0] is kStx1, else 2.
std::size_t ClaimedFrameLength(std::span<const std::uint8_t> head);
/// The time a telemetry log record's 8-byte big-endian stamp gives (us since 1970), when it is
/// one a log may carry (kTlogEarliestUs to kTlogLatestUs); empty otherwise.
std::optional<std::uint64_t> TlogStamp(std::span<const std::uint8_t> stamp);

}  // namespace heliguard::traffic::mavlink
