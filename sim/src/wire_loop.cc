#include <heliguard/sim/wire_loop.h>

#include <heliguard/live/udp.h>

#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <stdexcept>
#include <thread>

namespace heliguard::sim {
namespace {

// The service's events, in order (from the service's thread in FlyOverUdp: read after it ends).
struct Collect final : live::DaaLog {
  void OnEvent(const live::DaaEvent& e) override { events.push_back(e); }
  std::vector<live::DaaEvent> events;
};

// Datagrams stamped with the time they were sent, for the other side to take in order.
struct Queue final : live::DatagramSink {
  explicit Queue(std::function<double()> clock) : now(std::move(clock)) {}
  bool Send(std::span<const std::uint8_t> d) override {
    sent.push_back({now(), std::vector<std::uint8_t>(d.begin(), d.end())});
    return true;
  }
  std::function<double()> now;
  std::deque<std::pair<double, std::vector<std::uint8_t>>> sent;
};

// Sends, noting when each ADSB_VEHICLE (message id 246) went, on the service's clock.
struct TimedSink final : live::DatagramSink {
  TimedSink(live::DatagramSink& to, const live::Service& clock) : out(to), service(clock) {}
  bool Send(std::span<const std::uint8_t> d) override {
    if (d.size() > 9 && d[0] == 0xFD && d[7] == 246 && d[8] == 0 && d[9] == 0) sent.push_back(service.Now());
    return out.Send(d);
  }
  live::DatagramSink& out;
  const live::Service& service;
  std::vector<double> sent;
};

void AutopilotSide(const SimulatedAutopilot& autopilot, WireLoopResult& r) {
  r.maneuvers = autopilot.maneuvers();
  r.min_separation = autopilot.min_separation();
  r.min_separation_time = autopilot.min_separation_time();
  r.arrival_time = autopilot.arrival_time();
  r.setpoints = autopilot.setpoints();
  r.reports_sent = autopilot.reports_sent();
}

void Finish(const SimulatedAutopilot& autopilot, const live::ServiceCore& core, WireLoopResult& r) {
  AutopilotSide(autopilot, r);
  r.inputs = core.inputs();
  r.outputs = core.outputs();
}

// Flies `autopilot` paced by the monotonic clock at `time_scale` until `duration` s of scenario
// time (or `stop`), taking the service's datagrams from `socket` as they come.
void Pace(SimulatedAutopilot& autopilot, live::UdpSocket& socket, double duration, double time_scale,
          const std::atomic<bool>* stop) {
  const auto start = std::chrono::steady_clock::now();
  std::array<std::uint8_t, live::Service::kDatagramCapacity> buffer{};
  while (autopilot.time() < duration && !(stop && stop->load())) {
    const double now = std::min(
        duration, time_scale * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    autopilot.AdvanceTo(now);
    while (const std::optional<live::UdpSocket::Received> d = socket.Receive(buffer)) {
      if (!d->truncated) autopilot.OnDatagram(std::span<const std::uint8_t>(buffer.data(), d->size));
    }
    std::array<live::UdpSocket*, 1> sockets{&socket};
    std::array<bool, 1> ready{};
    live::WaitReadable(sockets, std::chrono::milliseconds(1), ready);
  }
}

}  // namespace

WireLoopResult FlyAutopilotOverUdp(const Scenario& scenario, const SimulatedAutopilotParams& autopilot_params,
                                   live::UdpSocket& socket, const live::Endpoint& service, double time_scale,
                                   const std::atomic<bool>* stop) {
  live::UdpSink to_service(socket, service);
  SimulatedAutopilot autopilot(scenario, autopilot_params, to_service);
  Pace(autopilot, socket, scenario.duration, time_scale, stop);
  WireLoopResult r;
  AutopilotSide(autopilot, r);
  return r;
}

live::ServiceParams ServiceParamsFor(const Scenario& scenario, const traffic::Geodetic& reference) {
  if (scenario.hybrid.safety.track.latency_mode != safety::LatencyMode::kAddToReactionTime) {
    throw std::invalid_argument(
        "ServiceParamsFor: the scenario's latency mode must be \"add\" (kAddToReactionTime): the service knows a "
        "report's time of receipt only");
  }
  live::ServiceParams p;
  p.daa.safety = scenario.hybrid.safety;
  p.daa.quad = scenario.hybrid.quad;
  p.daa.position = scenario.hybrid.control.position;
  p.daa.position.cruise_speed = FlownCruise(scenario.hybrid);
  p.daa.waypoint = traffic::LocalNed(reference).ToGeodetic(scenario.waypoint_ned);
  p.daa.track_check_period = scenario.hybrid.track_check_period;
  p.daa.gps_sigma = scenario.hybrid.gps_sigma;
  p.ownship.reference = reference;
  p.gdl90_listen.reset();
  p.mavlink_listen = live::Endpoint::Loopback(0);
  p.autopilot = live::Endpoint::Loopback(9);  // replaced by the caller's autopilot endpoint
  return p;
}

WireLoopResult FlyInMemory(const Scenario& scenario, const live::ServiceParams& service,
                           const SimulatedAutopilotParams& autopilot_params, std::FILE* log) {
  double now = 0.0;  // the service's
  std::unique_ptr<SimulatedAutopilot> autopilot;
  Queue to_service([&autopilot] { return autopilot->time(); });
  Queue to_autopilot([&now] { return now; });
  autopilot = std::make_unique<SimulatedAutopilot>(scenario, autopilot_params, to_service);
  live::ServiceCore core(service, to_autopilot, log);
  Collect events;
  core.SetEventObserver(&events);
  const double period = 1.0 / scenario.hybrid.control.rate_hz;
  const long ticks = std::lround(scenario.duration / period);
  std::vector<std::pair<double, Eigen::Vector3d>> path;
  for (long k = 1; k <= ticks; ++k) {
    // The autopilot flies to the tick, sending what fell due on the way (stamped when sent);
    // the service takes it, decides at its ticks, and what it sends reaches the autopilot now.
    autopilot->AdvanceTo(static_cast<double>(k) * period);
    if (k % std::max(1L, std::lround(0.1 / period)) == 0) {
      path.emplace_back(autopilot->time(), dynamics::Position(autopilot->state()));
    }
    for (; !to_service.sent.empty(); to_service.sent.pop_front()) {
      now = to_service.sent.front().first;
      core.OnDatagram(to_service.sent.front().second, false, now);
    }
    now = autopilot->time();
    core.Tick(now);
    for (; !to_autopilot.sent.empty(); to_autopilot.sent.pop_front()) {
      autopilot->OnDatagram(to_autopilot.sent.front().second);
    }
  }
  core.Stop(now);
  WireLoopResult r;
  r.events = std::move(events.events);
  r.path = std::move(path);
  Finish(*autopilot, core, r);
  return r;
}

WireLoopResult FlyOverUdp(const Scenario& scenario, live::ServiceParams service,
                          const SimulatedAutopilotParams& autopilot_params, double time_scale, std::FILE* log,
                          const std::atomic<bool>* stop) {
  live::UdpSocket socket = live::UdpSocket::Bind(live::Endpoint::Loopback(0));
  service.autopilot = socket.local();
  service.time_scale = time_scale;
  live::Service daa(service, log);
  Collect events;
  daa.SetEventObserver(&events);  // the service thread's until it is joined
  live::UdpSink udp(socket, live::Endpoint::Loopback(daa.mavlink_local().port));
  TimedSink to_service(udp, daa);
  to_service.sent.reserve(8192);
  SimulatedAutopilot autopilot(scenario, autopilot_params, to_service);
  std::atomic<bool> done{false};
  std::thread thread([&] { daa.Run(done); });
  Pace(autopilot, socket, scenario.duration, time_scale, stop);
  done.store(true);
  thread.join();
  WireLoopResult r;
  r.events = std::move(events.events);
  Finish(autopilot, daa.core(), r);
  // On the monotonic clock: the service's divided by the scale.
  const auto wall = [time_scale](std::vector<double> v) {
    for (double& x : v) x /= time_scale;
    return v;
  };
  r.decision_latency = wall(daa.core().decision_latency().Values());
  r.setpoint_latency = wall(daa.core().setpoint_latency().Values());
  // The k-th ADSB_VEHICLE sent is the k-th traffic datagram decided (loopback keeps their order
  // and loses none; a count that differs says otherwise, and then no pairs are made).
  const std::vector<double> decided = daa.core().traffic_decided_at().Values();
  if (decided.size() == to_service.sent.size()) {
    for (std::size_t k = 0; k < decided.size(); ++k) {
      r.send_to_decision.push_back((decided[k] - to_service.sent[k]) / time_scale);
    }
  }
  return r;
}

}  // namespace heliguard::sim
