// Recorded traffic to timed datagrams, and their sending.
#include <heliguard/live/replay.h>

#include <heliguard/traffic/mavlink.h>
#include <heliguard/traffic/wire_format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

namespace heliguard::live {

ReplayPlan PlanReplay(const std::vector<traffic::TrafficRecord>& records, ReplayWire wire) {
  ReplayPlan plan;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!records[i].time_s || !std::isfinite(*records[i].time_s)) {
      ++plan.without_time;
    } else if (wire == ReplayWire::kMavlink && records[i].ownship) {
      ++plan.ownship;
    } else {
      order.push_back(i);
    }
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return *records[a].time_s < *records[b].time_s; });
  if (order.empty()) return plan;
  const double first = *records[order.front()].time_s;
  const std::unique_ptr<traffic::StreamEncoder> gdl90 =
      wire == ReplayWire::kGdl90 ? traffic::FindWireFormat(traffic::Format::kGdl90).make_encoder() : nullptr;
  std::uint8_t sequence = 0;
  for (const std::size_t i : order) {
    const traffic::TrafficRecord& r = records[i];
    ReplayDatagram d;
    d.at = *r.time_s - first;
    try {
      if (gdl90) {
        gdl90->Append(r, d.bytes);
      } else {
        traffic::mavlink::AdsbVehicle v = traffic::mavlink::FromRecord(r);
        v.sequence = sequence++;
        v.system_id = 1;
        v.component_id = 156;  // MAV_COMP_ID_ADSB
        d.bytes = traffic::mavlink::EncodeAdsbVehicle(v);
      }
    } catch (const std::invalid_argument& e) {
      char address[8];
      std::snprintf(address, sizeof address, "%06X", r.address & 0xFFFFFFu);
      throw std::invalid_argument("record " + std::to_string(i) + " (address " + address + "): " + e.what());
    }
    plan.datagrams.push_back(std::move(d));
  }
  return plan;
}

ReplayResult Replay(const ReplayPlan& plan, UdpSocket& socket, const Endpoint& to, double speed,
                    const std::atomic<bool>* stop) {
  if (!(std::isfinite(speed) && speed > 0.0)) {
    throw std::invalid_argument("replay speed = " + std::to_string(speed) + " is out of range: must be finite and > 0");
  }
  using Clock = std::chrono::steady_clock;
  constexpr auto kSlice = std::chrono::milliseconds(50);
  const Clock::time_point start = Clock::now();
  ReplayResult result;
  for (const ReplayDatagram& d : plan.datagrams) {
    const Clock::time_point due =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(d.at / speed));
    for (Clock::time_point now = Clock::now(); now < due; now = Clock::now()) {
      if (stop && stop->load()) {
        result.stopped = true;
        return result;
      }
      std::this_thread::sleep_for(std::min<Clock::duration>(due - now, kSlice));
    }
    if (stop && stop->load()) {
      result.stopped = true;
      return result;
    }
    if (socket.SendTo(d.bytes, to)) {
      ++result.sent;
    } else {
      ++result.failed;
    }
  }
  return result;
}

}  // namespace heliguard::live
