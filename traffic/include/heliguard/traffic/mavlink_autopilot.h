// The MAVLink 2 messages between a detect-and-avoid companion computer and its autopilot
// (common.xml): what it reads (HEARTBEAT, ATTITUDE, LOCAL_POSITION_NED, GLOBAL_POSITION_INT,
// ADSB_VEHICLE) and what it sends (HEARTBEAT, COLLISION, SET_POSITION_TARGET_LOCAL_NED), encoded
// into and decoded from buffers the caller owns, and the frames of one UDP datagram walked in
// place: nothing here allocates, so a live loop handles every datagram in the same memory.
#pragma once

#include <heliguard/traffic/mavlink.h>
#include <heliguard/traffic/skip.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace heliguard::traffic::mavlink {

inline constexpr std::uint32_t kHeartbeatId = 0;
inline constexpr std::uint32_t kAttitudeId = 30;
inline constexpr std::uint32_t kLocalPositionNedId = 32;
inline constexpr std::uint32_t kGlobalPositionIntId = 33;
inline constexpr std::uint32_t kSetPositionTargetLocalNedId = 84;
inline constexpr std::uint32_t kWindCovId = 231;
inline constexpr std::uint32_t kCollisionId = 247;

/// MAV_TYPE, MAV_AUTOPILOT, MAV_STATE and MAV_COMPONENT values this side uses.
inline constexpr std::uint8_t kTypeQuadrotor = 2;
inline constexpr std::uint8_t kTypeOnboardController = 18;
inline constexpr std::uint8_t kAutopilotGeneric = 0;
inline constexpr std::uint8_t kAutopilotInvalid = 8;  ///< "not an autopilot": a companion's own heartbeat
inline constexpr std::uint8_t kStateActive = 4;
inline constexpr std::uint8_t kStateCritical = 5;
inline constexpr std::uint8_t kComponentAutopilot = 1;
inline constexpr std::uint8_t kComponentOnboardComputer = 191;
/// MAV_FRAME_LOCAL_NED: x north, y east, z down from the autopilot's local origin.
inline constexpr std::uint8_t kFrameLocalNed = 1;

/// HEARTBEAT (id 0): who a component is and whether it is alive.
struct Heartbeat {
  std::uint32_t custom_mode = 0;
  std::uint8_t type = kTypeOnboardController;   ///< MAV_TYPE
  std::uint8_t autopilot = kAutopilotInvalid;   ///< MAV_AUTOPILOT
  std::uint8_t base_mode = 0;                   ///< MAV_MODE_FLAG bits
  std::uint8_t system_status = kStateActive;    ///< MAV_STATE
  std::uint8_t mavlink_version = 3;
};

/// ATTITUDE (id 30): roll, pitch, yaw (rad, ZYX Euler) and their body rates (rad/s).
struct Attitude {
  std::uint32_t time_boot_ms = 0;
  float roll = 0.0F, pitch = 0.0F, yaw = 0.0F;
  float rollspeed = 0.0F, pitchspeed = 0.0F, yawspeed = 0.0F;
};

/// LOCAL_POSITION_NED (id 32): position (m) and velocity (m/s) in the autopilot's local NED frame.
struct LocalPositionNed {
  std::uint32_t time_boot_ms = 0;
  float x = 0.0F, y = 0.0F, z = 0.0F;
  float vx = 0.0F, vy = 0.0F, vz = 0.0F;
};

/// GLOBAL_POSITION_INT (id 33): the fused global position in wire units.
struct GlobalPositionInt {
  std::uint32_t time_boot_ms = 0;
  std::int32_t lat_e7 = 0;           ///< degE7
  std::int32_t lon_e7 = 0;           ///< degE7
  std::int32_t alt_mm = 0;           ///< mm above mean sea level
  std::int32_t relative_alt_mm = 0;  ///< mm above home
  std::int16_t vx_cms = 0, vy_cms = 0, vz_cms = 0;  ///< ground velocity, cm/s, NED
  std::uint16_t hdg_cdeg = 0xFFFF;   ///< heading, cdeg, 0..35999; 0xFFFF unknown
};

/// POSITION_TARGET_TYPEMASK bits: a set bit tells the autopilot to ignore that field.
enum PositionTargetIgnore : std::uint16_t {
  kIgnoreX = 1, kIgnoreY = 2, kIgnoreZ = 4,
  kIgnoreVx = 8, kIgnoreVy = 16, kIgnoreVz = 32,
  kIgnoreAx = 64, kIgnoreAy = 128, kIgnoreAz = 256,
  kForceSet = 512,  ///< the acceleration is a force (not used here)
  kIgnoreYaw = 1024, kIgnoreYawRate = 2048,
};
/// An acceleration setpoint alone (position, velocity, yaw and yaw rate ignored): the form PX4's
/// offboard mode and ArduPilot's guided mode take for an acceleration command.
inline constexpr std::uint16_t kAccelerationOnly =
    kIgnoreX | kIgnoreY | kIgnoreZ | kIgnoreVx | kIgnoreVy | kIgnoreVz | kIgnoreYaw | kIgnoreYawRate;

/// SET_POSITION_TARGET_LOCAL_NED (id 84): a setpoint in a local frame; here the avoidance
/// acceleration (afx, afy, afz in m/s^2, NED) with type_mask kAccelerationOnly.
struct SetPositionTargetLocalNed {
  std::uint32_t time_boot_ms = 0;
  float x = 0.0F, y = 0.0F, z = 0.0F;        ///< m
  float vx = 0.0F, vy = 0.0F, vz = 0.0F;     ///< m/s
  float afx = 0.0F, afy = 0.0F, afz = 0.0F;  ///< m/s^2
  float yaw = 0.0F, yaw_rate = 0.0F;         ///< rad, rad/s
  std::uint16_t type_mask = kAccelerationOnly;
  std::uint8_t target_system = 1, target_component = kComponentAutopilot;
  std::uint8_t coordinate_frame = kFrameLocalNed;
};

/// MAV_COLLISION_SRC, MAV_COLLISION_ACTION, MAV_COLLISION_THREAT_LEVEL.
enum class CollisionSource : std::uint8_t { kAdsb = 0, kGlobalPosition = 1 };
enum class CollisionAction : std::uint8_t {
  kNone = 0, kReport = 1, kAscendOrDescend = 2, kMoveHorizontally = 3, kMovePerpendicular = 4, kReturnToLaunch = 5,
  kHover = 6,
};
enum class ThreatLevel : std::uint8_t { kNone = 0, kLow = 1, kHigh = 2 };

/// WIND_COV (id 231): the autopilot's wind estimate (PX4 streams it), m/s NED: the air's motion.
struct WindCov {
  std::uint64_t time_usec = 0;
  float wind_x = 0.0F, wind_y = 0.0F, wind_z = 0.0F;
  float var_horiz = 0.0F, var_vert = 0.0F;  ///< m/s, RMS of the 1 Hz low-passed estimate
  float wind_alt = 0.0F;                    ///< m above mean sea level of the estimate
  float horiz_accuracy = 0.0F, vert_accuracy = 0.0F;  ///< m/s, 1 sigma (0: unknown)
};

/// COLLISION (id 247): one threat, as the avoiding side sees it.
struct Collision {
  std::uint32_t id = 0;                    ///< the intruder's ICAO address (src kAdsb)
  float time_to_minimum_delta = 0.0F;      ///< s until the closest approach
  float altitude_minimum_delta = 0.0F;     ///< m, vertical distance at the closest approach
  float horizontal_minimum_delta = 0.0F;   ///< m, horizontal distance at the closest approach
  CollisionSource src = CollisionSource::kAdsb;
  CollisionAction action = CollisionAction::kNone;
  ThreatLevel threat_level = ThreatLevel::kNone;
};

/// Each message encoded as one MAVLink 2 frame into `out`; the frame's length is returned.
std::size_t Encode(const Heartbeat& m, const FrameHeader& header, FrameBytes& out);
std::size_t Encode(const Attitude& m, const FrameHeader& header, FrameBytes& out);
std::size_t Encode(const LocalPositionNed& m, const FrameHeader& header, FrameBytes& out);
std::size_t Encode(const GlobalPositionInt& m, const FrameHeader& header, FrameBytes& out);
std::size_t Encode(const SetPositionTargetLocalNed& m, const FrameHeader& header, FrameBytes& out);
std::size_t Encode(const Collision& m, const FrameHeader& header, FrameBytes& out);
std::size_t Encode(const WindCov& m, const FrameHeader& header, FrameBytes& out);
/// ADSB_VEHICLE: Encode(const AdsbVehicle&, FrameBytes&) in mavlink.h.

/// Decoders of a payload as it came (MAVLink 2 truncates trailing zeros: a short payload is
/// zero-extended; bytes beyond the message's length, a newer dialect's extensions, are ignored).
/// Empty, with `reason`, for a field no sender may send: a NaN or infinite float (kNonFinite), a
/// latitude beyond 90 deg or longitude beyond 180 deg, a heading beyond 359.99 deg but for the
/// unknown 0xFFFF, an unknown MAV_FRAME or collision enum value (kOutOfRange).
std::optional<Heartbeat> DecodeHeartbeat(std::span<const std::uint8_t> payload, SkipReason& reason);
std::optional<Attitude> DecodeAttitude(std::span<const std::uint8_t> payload, SkipReason& reason);
std::optional<LocalPositionNed> DecodeLocalPositionNed(std::span<const std::uint8_t> payload, SkipReason& reason);
std::optional<GlobalPositionInt> DecodeGlobalPositionInt(std::span<const std::uint8_t> payload, SkipReason& reason);
std::optional<SetPositionTargetLocalNed> DecodeSetPositionTargetLocalNed(std::span<const std::uint8_t> payload,
                                                                         SkipReason& reason);
std::optional<Collision> DecodeCollision(std::span<const std::uint8_t> payload, SkipReason& reason);
std::optional<WindCov> DecodeWindCov(std::span<const std::uint8_t> payload, SkipReason& reason);

/// One verified frame in a datagram: its id, sender and payload as sent (a view into the datagram).
struct FrameView {
  std::uint32_t id = 0;
  FrameHeader header;
  std::span<const std::uint8_t> payload;
  bool mavlink1 = false;  ///< a MAVLink 1 frame (its payload is never truncated)
};

/// The frames of one UDP datagram (MAVLink over UDP sends whole frames, one or more a datagram),
/// walked in place. A candidate frame is a start marker (MAVLink 2 or 1) whose claimed length
/// fits in the datagram; it is returned when its checksum verifies with the message's CRC extra
/// (CrcExtra). Everything else is counted in `skipped` and stepped over:
/// - a candidate longer than what is left: kTruncated, and the walk ends;
/// - a verified frame with an incompatibility flag other than signing: kUnsupported, skipped whole
///   (signatures are skipped unchecked: no key is configured);
/// - an id with no known CRC extra: kUnknownId, skipped whole when it ends the datagram or a start
///   marker follows it (a real message of another type), else by one byte;
/// - a checksum that does not verify: kBadCrc, and the search resumes one byte after its marker.
/// Bytes before the first marker, or between frames, are searched through without a count: a
/// datagram that yields no frame at all is the caller's to count.
class DatagramReader {
 public:
  explicit DatagramReader(std::span<const std::uint8_t> datagram) : bytes_(datagram) {}
  /// The next verified frame, or empty at the end of the datagram.
  std::optional<FrameView> Next(SkipCounts& skipped);

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

}  // namespace heliguard::traffic::mavlink
