// The autopilot's presence from its HEARTBEATs.
#include <heliguard/live/autopilot_link.h>

#include <heliguard/common/validate.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace heliguard::live {

namespace {
constexpr std::uint8_t kSafetyArmed = 0x80;  // MAV_MODE_FLAG_SAFETY_ARMED
}  // namespace

void AutopilotLinkParams::Validate() const {
  common::RequirePositive("AutopilotLinkParams", "lost_after", lost_after, "s");
}

AutopilotLink::AutopilotLink(const AutopilotLinkParams& params) : params_(params) { params_.Validate(); }

bool AutopilotLink::OnHeartbeat(const traffic::mavlink::FrameHeader& from, const traffic::mavlink::Heartbeat& h,
                                double now) {
  if (h.autopilot == traffic::mavlink::kAutopilotInvalid) return false;
  if (params_.system_id && from.system_id != *params_.system_id) return false;
  if (system_id_ && (from.system_id != *system_id_ || from.component_id != component_id_)) return false;
  system_id_ = from.system_id;
  component_id_ = from.component_id;
  last_ = now;
  armed_ = (h.base_mode & kSafetyArmed) != 0;
  ++heartbeats_;
  return true;
}

bool AutopilotLink::alive(double now) const {
  return system_id_.has_value() && now >= last_ && now - last_ <= params_.lost_after;
}

}  // namespace heliguard::live
