// A user's mode for the quadrotor, flown in an encounter and in a campaign.
//
//   climb_mode [--encounters N]
//
// "Climb 20 m when a helicopter is reported": a mode written here, outside heliguard, with
// its own control law, entry and exit hooks and a discrete slot. The same set-up function
// flies the paper's Fig. 6 through the encounter runner and a small in-assumption campaign
// (with the shipped flight-condition WCERT table), and the program prints how long each spent
// climbing and how close the helicopter came. The README's "Defining a mode" shows this file
// between its markers.
#include <heliguard/campaign/campaign.h>
#include <heliguard/sim/encounter_runner.h>

#include <cstdio>
#include <memory>

#include "support/cli.h"

namespace {

namespace ex = heliguard::examples;

// The shipped flight-condition table (campaign/data/wcert/), as the campaign program uses it.
constexpr const char* kShippedTable = HELIGUARD_DEFAULT_WCERT_TABLE;

// [readme: climb mode]
namespace ha = heliguard::automaton;
namespace hd = heliguard::dynamics;
namespace hs = heliguard::safety;
namespace hctl = heliguard::control;
namespace hsim = heliguard::sim;

void AddClimbMode(hsim::HybridController& hc) {
  const Eigen::Index target = hc.AddDiscrete("climb_target_z_m");  // a slot the simulator owns
  const Eigen::Vector3d mission = hc.mission_waypoint();
  hsim::HybridController::ModeHooks hooks;
  hooks.on_enter = [target](double, const hd::QuadrotorState& x, hctl::FlightController& fc, ha::Vector& d) {
    d[target] = x[2] - 20.0;  // NED: up is negative z
    fc.SetWaypoint({x[0], x[1], d[target]});
  };
  hooks.on_exit = [mission](double, const hd::QuadrotorState&, hctl::FlightController& fc, ha::Vector&) {
    fc.SetWaypoint(mission);  // back to the mission
  };
  hc.AddMode("climb",
             [](double, const hd::QuadrotorState& x, hctl::FlightController& fc, ha::Vector& d) {
               hsim::HybridController::SetMotors(fc.Update(x).motors, d);  // the waypoint controller
             },
             hooks);
  // Entered on the first report (a discrete input), left once within 0.5 m of the target.
  hc.AddTransition({.name = "reported", .source = "position", .target = "climb",
                    .guard = {.function = [](double, const ha::Vector&, const ha::DiscreteState& d) {
                      return 0.5 - static_cast<double>(hsim::HybridController::Run(d).safety.track_count());
                    }}});
  hc.AddTransition({.name = "climbed", .source = "climb", .target = "position",
                    .guard = {.function = [target](double, const ha::Vector& x, const ha::Vector& d) {
                      return x[2] - (d[target] + 0.5);
                    }}});
}
// [readme: climb mode]

int Run(const ex::CommandLine& cli) {
  const long n = cli.Integer("encounters", 1, 100000);
  // [readme: climb flown]
  hsim::Scenario fig6 = hsim::Fig6Scenario();
  fig6.hybrid.safety.reaction_time = 0.6;  // what this 6-DOF model needs for Fig. 6
  hsim::RunOptions options;
  options.setup = AddClimbMode;
  const hsim::EncounterResult r = hsim::RunEncounter(fig6, options);
  std::printf("Fig. 6: %.1f s climbing, separation %.1f m, flight time %.1f s\n", r.time_in_mode.at("climb"),
              r.min_separation, r.flight_time);

  heliguard::campaign::CampaignParams params;  // the in-assumption campaign's defaults
  params.wcert_table = std::make_shared<const hs::WcertTable>(hs::WcertTable::Read(kShippedTable));
  params.setup = AddClimbMode;
  params.Validate();
  for (long i = 0; i < n; ++i) {
    heliguard::campaign::FlightDetails details;
    const auto row = heliguard::campaign::Fly(heliguard::campaign::MakeEncounter(params, i), details);
    std::printf("encounter %ld: %.1f s climbing, separation %.1f m\n", i, details.time_in_mode.at("climb"),
                row.min_separation);
  }
  // [readme: climb flown]
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("climb_mode");
  cli.AddValue("encounters", "5", "campaign encounters to fly with the climb mode");
  return ex::RunProgram("climb_mode", cli, argc, argv, Run);
}
