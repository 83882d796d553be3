// The paper's Fig. 3: the 2-D optimal safety control applied to the 6-DOF quadrotor.
//
//   safety_response [--out DIR]
//
// A quadrotor hovering at rest meets a helicopter head-on at 70 m/s and starts the closed-form
// maneuver (full a_max along theta*, eq. 9 to roll and pitch, altitude held) exactly on the
// boundary of K_h, for a_max in {2, 5, 10} m/s^2, without and with translational drag. For each
// case it reports the avoidance duration (start to closest approach), the tracking delay (time
// for the tilt to reach 90 % of the commanded tilt), the minimum distance, and the early
// reaction time (ERT) that restores r_min (bisection to 0.005 s). Writes DIR/response.csv,
// DIR/summary.csv, DIR/summary.json and DIR/response.png (desired and actual roll and pitch).
#include <heliguard/reach/avoid_set.h>
#include <heliguard/safety/safety_controller.h>
#include <heliguard/sim/closed_loop.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/cli.h"
#include "support/output.h"

namespace {

namespace hd = heliguard::dynamics;
namespace hr = heliguard::reach;
namespace hs = heliguard::safety;
namespace ex = heliguard::examples;
namespace hctl = heliguard::control;
namespace hsim = heliguard::sim;

constexpr double kV = 70.0, kR = 20.0, kAltitude = -50.0;

struct Sample {
  double t, roll_cmd, roll, pitch_cmd, pitch;
};

struct Response {
  double min_distance = 0.0, closest_time = 0.0, tracking_delay = -1.0;
  std::vector<Sample> samples;
};

// Flies the maneuver starting `early` s before the boundary; the helicopter comes from the north.
Response Fly(double a, bool drag, double early, bool record) {
  hd::QuadrotorParams quad;
  if (!drag) quad.translational_drag = 0.0;
  hs::SafetyParams sp;
  sp.max_acceleration = a;
  const hs::SafetyController safety(sp);
  const hr::AvoidSet avoid(a, kR);
  hsim::ClosedLoopQuadrotor sim(quad);
  sim.Reset(hd::RestState({0.0, 0.0, kAltitude}));
  // Head-on: the boundary point straight ahead is the apex, at WCMMD (+ v * early).
  const double d0 = avoid.Wcmmd(kV) + kV * early;
  const Eigen::Vector2d heli0(d0, 0.0), heli_v(-kV, 0.0);
  // Relative state (own - heli); nudged 1 mm east so that the heading is the right branch's.
  const hr::RelativeState rel{{-d0, 1e-3}, -heli_v};
  const double heading = avoid.OptimalHeading(rel);
  const hctl::AttitudeReference ref = safety.AttitudeFor(heading, a, 0.0, 0.0);
  sim.HoldAttitude(ref, {kAltitude, 0.0, 0.0});
  const double tilt_cmd = std::acos(std::cos(ref.angles[0]) * std::cos(ref.angles[1]));
  Response r;
  r.min_distance = INFINITY;
  const double horizon = 2.0 * (d0 / kV) + 2.0;
  while (sim.time() < horizon) {
    sim.Step();
    const hd::QuadrotorState& x = sim.state();
    const Eigen::Vector2d heli = heli0 + heli_v * sim.time();
    const double d = (x.head<2>() - heli).norm();
    if (d < r.min_distance) r.min_distance = d, r.closest_time = sim.time();
    const double tilt = std::acos(std::cos(x[3]) * std::cos(x[4]));
    if (r.tracking_delay < 0.0 && tilt >= 0.9 * tilt_cmd) r.tracking_delay = sim.time();
    if (record && std::lround(sim.time() / sim.step()) % 10 == 0) {
      r.samples.push_back({sim.time(), ref.angles[0], x[3], ref.angles[1], x[4]});
    }
  }
  return r;
}

double EarlyReactionTime(double a, bool drag) {
  if (Fly(a, drag, 0.0, false).min_distance >= kR) return 0.0;
  double lo = 0.0, hi = 0.5;
  while (Fly(a, drag, hi, false).min_distance < kR) hi *= 2.0;
  while (hi - lo > 0.005) {
    const double mid = 0.5 * (lo + hi);
    (Fly(a, drag, mid, false).min_distance >= kR ? hi : lo) = mid;
  }
  return hi;
}

int Run(const ex::CommandLine& cli) {
  ex::OutputDir out(cli.String("out"));
  std::ofstream& csv = out.Open("response.csv");
  csv << "case,drag,a_max_mps2,t_s,roll_cmd_deg,roll_deg,pitch_cmd_deg,pitch_deg\n";
  std::ofstream& sum = out.Open("summary.csv");
  sum << "drag,a_max_mps2,avoidance_duration_s,closed_form_duration_s,tracking_delay_s,min_distance_m,ert_s\n";
  nlohmann::ordered_json cases = nlohmann::ordered_json::array();
  std::printf("%-6s %6s %12s %12s %10s %10s %8s\n", "drag", "a_max", "duration s", "closed form", "delay s",
              "min dist m", "ERT s");
  int index = 0;
  for (bool drag : {false, true}) {
    for (double a : {2.0, 5.0, 10.0}) {
      const Response r = Fly(a, drag, 0.0, true);
      const double ert = EarlyReactionTime(a, drag);
      const hr::AvoidSet avoid(a, kR);
      const double closed = avoid.ManeuverTime(avoid.CriticalAngle(kV), kV);
      constexpr double kDeg = 180.0 / std::numbers::pi;
      for (const Sample& s : r.samples) {
        csv << index << ',' << (drag ? 1 : 0) << ',' << a << ',' << s.t << ',' << s.roll_cmd * kDeg << ','
            << s.roll * kDeg << ',' << s.pitch_cmd * kDeg << ',' << s.pitch * kDeg << '\n';
      }
      csv << "\n\n";
      sum << (drag ? 1 : 0) << ',' << a << ',' << r.closest_time << ',' << closed << ',' << r.tracking_delay << ','
          << r.min_distance << ',' << ert << '\n';
      cases.push_back({{"drag", drag}, {"a_max_mps2", a}, {"avoidance_duration_s", r.closest_time},
                       {"tracking_delay_s", r.tracking_delay}, {"min_distance_m", r.min_distance}, {"ert_s", ert}});
      std::printf("%-6s %6.0f %12.2f %12.2f %10.2f %10.2f %8.3f\n", drag ? "yes" : "no", a, r.closest_time, closed,
                  r.tracking_delay, r.min_distance, ert);
      ++index;
    }
  }
  out.Open("summary.json") << nlohmann::ordered_json{{"v_mps", kV}, {"r_min_m", kR}, {"cases", cases}}.dump(2) << '\n';
  out.Commit();

  std::ofstream& gp = out.Open("response.gp");
  gp << "set datafile separator ','\nset terminal pngcairo size 1300,900\nset output '"
     << out.External("response.png").string() << "'\nset multiplot layout 2,2\nset key bottom right\n"
     << "set xlabel 't (s)'\n";
  const char* colors[3] = {"#1f77b4", "#2ca02c", "#d62728"};
  for (int drag = 0; drag < 2; ++drag) {
    for (int axis = 0; axis < 2; ++axis) {
      gp << "set title '" << (axis == 0 ? "roll" : "pitch") << (drag ? ", with drag" : ", without drag")
         << " (dashed: desired, solid: actual)'\nset ylabel '" << (axis == 0 ? "roll" : "pitch") << " (deg)'\nplot ";
      for (int k = 0; k < 3; ++k) {
        const int idx = 3 * drag + k;
        const double a = k == 0 ? 2 : (k == 1 ? 5 : 10);
        gp << (k ? ", " : "") << "'" << out.Final("response.csv").string() << "' index " << idx << " u 4:"
           << (axis == 0 ? 5 : 7) << " w l dt 2 lc rgb '" << colors[k] << "' notitle, '' index " << idx << " u 4:"
           << (axis == 0 ? 6 : 8) << " w l lc rgb '" << colors[k] << "' t 'a_{max} = " << a << "'";
      }
      gp << "\n";
    }
  }
  gp << "unset multiplot\n";
  gp.flush();
  ex::RunGnuplot(out.Pending("response.gp"));
  out.Commit();
  std::printf("wrote %s\n", out.Final("response.png").string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("safety_response");
  cli.AddValue("out", "out/safety_response", "output directory");
  return ex::RunProgram("safety_response", cli, argc, argv, Run);
}
