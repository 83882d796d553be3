// Datagrams to traffic reports, ownship fixes and autopilot heartbeats.
#include <heliguard/live/inputs.h>

#include <heliguard/traffic/gdl90.h>
#include <heliguard/traffic/mavlink_autopilot.h>

#include <algorithm>

#include "record_velocity.h"

namespace heliguard::live {

namespace mav = traffic::mavlink;
namespace gdl = traffic::gdl90;

void InputDispatcher::Traffic(const traffic::TrafficRecord& r, double now) {
  if (own_address_ && r.address == *own_address_) {
    ++counts_.own_address;
    return;
  }
  const std::optional<OwnshipState> own = ownship_.At(now);
  if (!ownship_.frame()) {
    ++counts_.before_ownship;
    return;
  }
  const std::optional<Eigen::Vector3d> velocity = GroundVelocity(r);
  if (!velocity) {
    ++counts_.without_velocity;
    return;
  }
  const traffic::Geodetic p{r.latitude_deg, r.longitude_deg,
                            r.altitude_m.value_or(ownship_.frame()->reference().height_m)};
  if (!traffic::GeodeticInRange(p)) {
    counts_.skipped.Add(traffic::SkipReason::kOutOfRange);
    return;
  }
  dynamics::AdsbReport a;
  a.address = r.address;
  const std::size_t n = std::min(r.callsign.size(), a.callsign.size() - 1);
  std::copy_n(r.callsign.begin(), n, a.callsign.begin());
  a.callsign[n] = '\0';
  a.time_of_applicability = a.time_of_receipt = now;
  a.position_ned = ownship_.frame()->ToNed(p);
  if (!r.altitude_m) a.position_ned.z() = own ? own->position_ned.z() : 0.0;  // at the ownship's height
  a.velocity_ned = *velocity;
  a.pressure_altitude = r.altitude_m && r.pressure_altitude;
  a.emitter_category = r.emitter_category;
  ++counts_.reports;
  traffic_.OnReport(a);
}

void InputDispatcher::OnGdl90(std::span<const std::uint8_t> datagram, double now) {
  ++counts_.gdl90_datagrams;
  gdl::DatagramReader reader(datagram);
  bool any = false;
  while (const std::optional<std::span<const std::uint8_t>> m = reader.Next(counts_.skipped)) {
    any = true;
    traffic::SkipReason reason = traffic::SkipReason::kUnknownId;
    const std::uint8_t id = (*m)[0];
    if (id == gdl::kHeartbeat) {
      // The receiver's clock is not used: reports are timed by their receipt.
      if (gdl::DecodeHeartbeat(*m, reason)) {
        ++counts_.other_messages;
        continue;
      }
    } else if (id == gdl::kTrafficReport || id == gdl::kOwnshipReport) {
      if (const std::optional<gdl::TrafficReport> t = gdl::DecodeTraffic(*m, reason)) {
        if (!gdl::HasPosition(*t)) {
          counts_.skipped.Add(traffic::SkipReason::kNoPosition);
        } else if (t->ownship) {
          counts_.ownship_fixes += ownship_.OnOwnshipReport(gdl::ToRecord(*t), now) ? 1 : 0;
        } else {
          Traffic(gdl::ToRecord(*t), now);
        }
        continue;
      }
    }
    counts_.skipped.Add(reason);
  }
  if (!any) ++counts_.datagrams_without_frame;
}

void InputDispatcher::OnMavlink(std::span<const std::uint8_t> datagram, double now) {
  ++counts_.mavlink_datagrams;
  mav::DatagramReader reader(datagram);
  bool any = false;
  while (const std::optional<mav::FrameView> f = reader.Next(counts_.skipped)) {
    any = true;
    traffic::SkipReason reason = traffic::SkipReason::kUnknownId;
    bool used = false;
    switch (f->id) {
      case mav::kHeartbeatId:
        if (const auto h = mav::DecodeHeartbeat(f->payload, reason)) {
          if (autopilot_.OnHeartbeat(f->header, *h, now)) {
            ++counts_.autopilot_heartbeats;
          } else {
            ++counts_.other_messages;
          }
          used = true;
        }
        break;
      case mav::kGlobalPositionIntId:
        if (const auto g = mav::DecodeGlobalPositionInt(f->payload, reason)) {
          counts_.ownship_fixes += ownship_.OnGlobalPosition(*g, now) ? 1 : 0;
          used = true;
        }
        break;
      case mav::kLocalPositionNedId:
        if (const auto l = mav::DecodeLocalPositionNed(f->payload, reason)) {
          ownship_.OnLocalPosition(*l, now);
          used = true;
        }
        break;
      case mav::kAttitudeId:
        if (const auto a = mav::DecodeAttitude(f->payload, reason)) {
          ownship_.OnAttitude(*a, now);
          used = true;
        }
        break;
      case mav::kWindCovId:
        if (const auto w = mav::DecodeWindCov(f->payload, reason)) {
          ownship_.OnWind(*w, now);
          used = true;
        }
        break;
      case mav::kAdsbVehicleId:
        if (f->mavlink1 && f->payload.size() != mav::kAdsbVehicleLength) {
          reason = traffic::SkipReason::kBadLength;  // MAVLink 1 does not truncate payloads
        } else if (const auto v = mav::DecodeAdsbVehicle(f->payload, reason)) {
          if (mav::HasPosition(*v)) {
            Traffic(mav::ToRecord(*v), now);
          } else {
            counts_.skipped.Add(traffic::SkipReason::kNoPosition);
          }
          used = true;
        }
        break;
      default:
        ++counts_.other_messages;  // verified, of a kind the service does not read
        used = true;
        break;
    }
    if (!used) counts_.skipped.Add(reason);
  }
  if (!any) ++counts_.datagrams_without_frame;
}

}  // namespace heliguard::live
