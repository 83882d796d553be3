// Users' modes and transitions through the encounter runner and a campaign: a hand-back into
// "position" inside a guarded set restarts the maneuver (the conflict guard is a level); a
// "hold and climb" mode entered on a user's event flies with its own hooks and discrete slot.
#include <heliguard/campaign/campaign.h>
#include <heliguard/sim/encounter_runner.h>

#include <gtest/gtest.h>

#include <cmath>

namespace heliguard::sim {
namespace {

namespace ha = heliguard::automaton;
namespace hd = heliguard::dynamics;
namespace hctl = heliguard::control;

// The reaction time Fig. 6 needs with this 6-DOF model (see sim_hybrid_test.cc).
constexpr double kWcertFig6 = 0.7;

std::vector<std::string> EventNames(const HybridController& hc) {
  std::vector<std::string> names;
  const ha::Simulator& sim = hc.simulator();
  for (std::size_t e = 0; e < sim.events().size(); ++e) names.push_back(sim.TransitionName(e));
  return names;
}

// The newcomer's trap: a user's transition hands back to "position" 0.5 s into every maneuver,
// still deep inside the helicopter's guarded set. With an edge guard "conflict" would stay
// disarmed there and the quadrotor would fly its route into the helicopter; as a level it fires
// at the instant of entry, so each hand-back is followed, at the same time, by a new activation,
// and the separation is kept.
TEST(UserModeTest, HandingBackInsideTheSetRestartsTheManeuver) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.reaction_time = kWcertFig6;
  RunOptions options;
  options.baseline = Baseline::kNone;
  options.setup = [](HybridController& hc) {
    hc.AddTransition({.name = "hand_back",
                      .source = "safety",
                      .target = "position",
                      .guard = {.function =
                                    [](double t, const ha::Vector&, const ha::DiscreteState& d) {
                                      return t - (HybridController::Run(d).activations.back().time + 0.5);
                                    },
                                .direction = ha::TriggerDirection::kNonPositiveToPositive}});
  };
  std::unique_ptr<HybridController> hc;
  const EncounterResult r = RunEncounter(s, options, nullptr, &hc);
  const std::vector<std::string> names = EventNames(*hc);
  ASSERT_GE(names.size(), 3u);
  EXPECT_EQ(names[0], "conflict");
  EXPECT_EQ(names[1], "hand_back");
  // Right after the hand-back, at the same instant: the level guard fired.
  EXPECT_EQ(names[2], "conflict");
  EXPECT_EQ(hc->simulator().events().time(2), hc->simulator().events().time(1));
  // Every entry into safety was set up and recorded (theta*, the record, the log).
  EXPECT_EQ(hc->activations().size(), r.activations.size());
  EXPECT_FALSE(r.separation_violated) << r.min_separation << " m";
  EXPECT_GE(r.min_separation, s.hybrid.safety.min_separation);
}

// "Climb 20 m when a helicopter is reported": a mode of the user's, entered on the first
// report (a discrete input), with entry and exit hooks that point the flight controller at the
// climb target and back at the mission, and a discrete slot for the target altitude. It leaves
// for "position" once within 0.5 m of the target.
void AddClimbMode(HybridController& hc) {
  const Eigen::Index target = hc.AddDiscrete("climb_target_z_m");
  const Eigen::Vector3d mission = hc.mission_waypoint();
  HybridController::ModeHooks hooks;
  hooks.on_enter = [target](double, const hd::QuadrotorState& x, hctl::FlightController& fc, ha::Vector& d) {
    d[target] = x[2] - 20.0;  // NED: up is negative z
    fc.SetWaypoint({x[0], x[1], d[target]});
  };
  hooks.on_exit = [mission](double, const hd::QuadrotorState&, hctl::FlightController& fc, ha::Vector&) {
    fc.SetWaypoint(mission);
  };
  hc.AddMode("climb",
             [](double, const hd::QuadrotorState& x, hctl::FlightController& fc, ha::Vector& d) {
               HybridController::SetMotors(fc.Update(x).motors, d);
             },
             hooks);
  hc.AddTransition({.name = "reported",
                    .source = "position",
                    .target = "climb",
                    .guard = {.function = [](double, const ha::Vector&, const ha::DiscreteState& d) {
                      return 0.5 - static_cast<double>(HybridController::Run(d).safety.track_count());
                    }}});
  hc.AddTransition({.name = "climbed",
                    .source = "climb",
                    .target = "position",
                    .guard = {.function = [target](double, const ha::Vector& x, const ha::Vector& d) {
                      return x[2] - (d[target] + 0.5);
                    }}});
}

// A user's mode with typed data of its own in the run: a "pause" of 1 s at the first report
// whose guard reads the entry time from the data, and whose hook counts the pauses. The data is
// copied with the run and reads back only as its own type.
struct PauseLog {
  int pauses = 0;
  double entered_at = -1.0;  // s
};

TEST(UserModeTest, AUsersTypedDataIsPartOfTheRun) {
  Scenario s = Fig6Scenario();
  DataSlot<PauseLog> slot;
  HybridController hc(s.hybrid, s.waypoint_ned, std::make_shared<hd::ConstantWind>(s.wind_ned),
                      [&slot](HybridController& c) {
                        slot = c.AddData("pause_log", PauseLog{});
                        HybridController::ModeHooks hooks;
                        hooks.on_enter = [slot](double t, const hd::QuadrotorState&, hctl::FlightController&,
                                                ha::DiscreteState& d) {
                          PauseLog& log = HybridController::Run(d)[slot];
                          ++log.pauses;
                          log.entered_at = t;
                        };
                        c.AddMode("pause",
                                  [](double, const hd::QuadrotorState& x, hctl::FlightController& fc,
                                     ha::DiscreteState& d) { HybridController::SetMotors(fc.Update(x).motors, d); },
                                  hooks);
                        c.AddTransition({.name = "heard", .source = "position", .target = "pause",
                                         .guard = {.function = [slot](double, const ha::Vector&,
                                                                      const ha::DiscreteState& d) {
                                           const HybridRun& run = HybridController::Run(d);
                                           return run[slot].pauses > 0 ? 1.0 : 0.5 - static_cast<double>(run.safety.track_count());
                                         }}});
                        c.AddTransition({.name = "resume", .source = "pause", .target = "position",
                                         .guard = {.function = [slot](double t, const ha::Vector&,
                                                                      const ha::DiscreteState& d) {
                                                     return t - (HybridController::Run(d)[slot].entered_at + 1.0);
                                                   },
                                                   .direction = ha::TriggerDirection::kNonPositiveToPositive}});
                      });
  hc.Start(StartState(s));
  DeliverReports(s, s.Intruders(), hc);
  hc.AdvanceTo(0.5);
  ASSERT_EQ(hc.run()[slot].pauses, 1);
  EXPECT_EQ(hc.run()[slot].entered_at, 0.0);  // the first report is received at once
  std::unique_ptr<HybridController> copy = hc.Clone();
  hc.AdvanceTo(3.0);
  copy->AdvanceTo(3.0);
  for (const HybridController* c : {&hc, copy.get()}) {
    const std::vector<std::string> names = EventNames(*c);
    ASSERT_EQ(names.size(), 2u);
    EXPECT_EQ(names[1], "resume");
    EXPECT_NEAR(c->simulator().events().time(1), 1.0, 1e-6);
    EXPECT_EQ(c->run()[slot].pauses, 1);  // "heard" does not fire again: its guard reads the count
  }
  EXPECT_THROW(static_cast<void>(hc.run()[DataSlot<int>{slot.index}]), std::bad_any_cast);
  EXPECT_THROW(hc.AddData("late", 0), std::logic_error);
}

TEST(UserModeTest, ClimbModeFliesThroughTheEncounterRunner) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.reaction_time = kWcertFig6;
  RunOptions options;
  options.setup = AddClimbMode;
  std::unique_ptr<HybridController> hc;
  const EncounterResult r = RunEncounter(s, options, nullptr, &hc);
  const std::vector<std::string> names = EventNames(*hc);
  ASSERT_GE(names.size(), 2u);
  EXPECT_EQ(names[0], "reported");
  EXPECT_EQ(names[1], "climbed");
  const ha::EventLog& ev = hc->simulator().events();
  // Entered at the first report (t = 0), left 20 m higher, within the guard's 0.5 m.
  EXPECT_EQ(ev.time(0), 0.0);
  EXPECT_NEAR(ev.pre_state(1)[2], ev.pre_state(0)[2] - 20.0 + 0.5, 1e-6);
  EXPECT_GT(r.time_in_mode.at("climb"), 1.0);
  // The mission resumed (the exit hook restored the waypoint) and the encounter stayed safe.
  EXPECT_GT(r.flight_time, 0.0);
  EXPECT_FALSE(r.separation_violated) << r.min_separation << " m";
  // The baseline flies the same vehicle, user mode included, with no report: it never climbs.
  EXPECT_GT(r.baseline_flight_time, 0.0);
}

TEST(UserModeTest, ClimbModeFliesThroughACampaign) {
  campaign::CampaignParams p;
  p.kinematic = true;  // no WCERT table needed: the mode's use is what is checked here
  p.setup = AddClimbMode;
  p.Validate();
  for (long i = 0; i < 3; ++i) {
    const campaign::Encounter e = campaign::MakeEncounter(p, i);
    campaign::FlightDetails details;
    const campaign::EncounterRow row = campaign::Fly(e, details);
    SCOPED_TRACE("encounter " + std::to_string(i));
    EXPECT_GT(details.time_in_mode.at("climb"), 1.0);
    EXPECT_LT(details.time_in_mode.at("climb"), 30.0);  // it ends: 20 m at the controller's climb rate
    EXPECT_GT(row.min_separation, 0.0);
  }
}

}  // namespace
}  // namespace heliguard::sim
