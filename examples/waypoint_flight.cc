// Flies the quadrotor of the paper from the origin to (500, 500, -100) m and reports the flight.
//
// Until the encounter program exists this is `make demo`: the paper's Fig. 6 delivery mission
// without the helicopter, in the paper's wind of (-10, -10, 0) m/s. Writes the trajectory to
// out/waypoint_flight/trajectory.csv (or to the folder given as the only argument).
#include <heliguard/dynamics/quadrotor_params.h>
#include <heliguard/dynamics/wind.h>
#include <heliguard/sim/closed_loop.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>

namespace {

namespace hd = heliguard::dynamics;
using heliguard::sim::ClosedLoopQuadrotor;

constexpr double kArrivalRadius = 1.0;  // m: "arrived" once within this of the waypoint ...
constexpr double kSettleSpeed = 0.5;    // m/s: ... and slower than this
constexpr double kDeg = 180.0 / std::numbers::pi;

int Run(const std::filesystem::path& out_dir) {
  const hd::QuadrotorParams quad;
  const Eigen::Vector3d waypoint{500.0, 500.0, -100.0};
  const Eigen::Vector3d wind_ned{-10.0, -10.0, 0.0};
  ClosedLoopQuadrotor sim(quad, {}, 1e-3, std::make_shared<hd::ConstantWind>(wind_ned));
  sim.Reset(hd::RestState());
  sim.SetWaypoint(waypoint);

  std::filesystem::create_directories(out_dir);
  const std::filesystem::path csv_path = out_dir / "trajectory.csv";
  std::ofstream csv(csv_path);
  if (!csv) {
    std::fprintf(stderr, "waypoint_flight: cannot write %s\n", csv_path.string().c_str());
    return 1;
  }
  csv << "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,vx_mps,vy_mps,vz_mps,"
         "roll_cmd_rad,pitch_cmd_rad,u1_n\n";

  constexpr double kDuration = 60.0;  // s
  double arrival_time = -1.0, max_speed = 0.0, max_tilt = 0.0, max_error_after = 0.0;
  int saturated_ticks = 0;
  while (sim.time() < kDuration - 0.5 * sim.step()) {
    sim.Step();
    const hd::QuadrotorState& x = sim.state();
    const double err = (hd::Position(x) - waypoint).norm();
    const double speed = hd::Velocity(x).norm();
    max_speed = std::max(max_speed, hd::Velocity(x).head<2>().norm());
    max_tilt = std::max(max_tilt, std::acos(std::cos(x[3]) * std::cos(x[4])));
    if (arrival_time < 0.0 && err < kArrivalRadius && speed < kSettleSpeed) arrival_time = sim.time();
    if (arrival_time >= 0.0) max_error_after = std::max(max_error_after, err);
    if (sim.control().motors.thrust_limited) ++saturated_ticks;
    const long step_index = std::lround(sim.time() / sim.step());
    if (step_index % 20 == 0) {  // 50 Hz log
      const auto& c = sim.control();
      csv << sim.time() << ',' << x[0] << ',' << x[1] << ',' << x[2] << ',' << x[3] << ','
          << x[4] << ',' << x[5] << ',' << x[6] << ',' << x[7] << ',' << x[8] << ','
          << c.attitude.angles[0] << ',' << c.attitude.angles[1] << ',' << c.motors.applied[0]
          << '\n';
    }
  }
  csv.close();
  if (!csv) {
    std::fprintf(stderr, "waypoint_flight: writing %s failed\n", csv_path.string().c_str());
    return 1;
  }

  const hd::QuadrotorState& x = sim.state();
  std::printf("heliguard waypoint flight: origin -> (%.0f, %.0f, %.0f) m, wind (%.0f, %.0f, %.0f) m/s\n",
              waypoint[0], waypoint[1], waypoint[2], wind_ned[0], wind_ned[1], wind_ned[2]);
  if (arrival_time >= 0.0) {
    std::printf("  arrived (within %.1f m, below %.1f m/s) at t = %.2f s\n", kArrivalRadius,
                kSettleSpeed, arrival_time);
    std::printf("  largest distance from the waypoint after arrival: %.3f m\n", max_error_after);
  } else {
    std::printf("  did NOT arrive within %.0f s\n", kDuration);
  }
  std::printf("  final position (%.3f, %.3f, %.3f) m, error %.3f m\n", x[0], x[1], x[2],
              (hd::Position(x) - waypoint).norm());
  std::printf("  hover attitude in the wind: roll %.2f deg, pitch %.2f deg\n", x[3] * kDeg,
              x[4] * kDeg);
  std::printf("  max horizontal ground speed %.2f m/s, max tilt %.1f deg, thrust-limited ticks %d\n",
              max_speed, max_tilt * kDeg, saturated_ticks);
  std::printf("  trajectory: %s\n", csv_path.string().c_str());
  return arrival_time >= 0.0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2) {
    std::fprintf(stderr, "usage: waypoint_flight [OUT_DIR]\n");
    return 2;
  }
  try {
    return Run(argc == 2 ? argv[1] : "out/waypoint_flight");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "waypoint_flight: %s\n", e.what());
    return 2;
  }
}
