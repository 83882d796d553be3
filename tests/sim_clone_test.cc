// A run can be copied at any instant, and both copies continue identically: before the
// conflict, in the middle of a maneuver (frozen set, held heading), with a user's mode, and
// in the engine alone.
#include <heliguard/automaton/simulator.h>
#include <heliguard/sim/encounter_runner.h>

#include <gtest/gtest.h>

namespace heliguard::sim {
namespace {

namespace ha = heliguard::automaton;
namespace hd = heliguard::dynamics;
namespace hctl = heliguard::control;

// Everything a run leaves behind, as exact values.
void ExpectSameRun(const HybridController& a, const HybridController& b) {
  const ha::Trajectory& ta = a.simulator().trajectory();
  const ha::Trajectory& tb = b.simulator().trajectory();
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i) {
    ASSERT_EQ(ta.time(i), tb.time(i)) << i;
    ASSERT_EQ(ta.mode(i), tb.mode(i)) << i;
    ASSERT_TRUE(ta.state(i) == tb.state(i)) << "point " << i << " at " << ta.time(i) << " s";
  }
  const ha::EventLog& ea = a.simulator().events();
  const ha::EventLog& eb = b.simulator().events();
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t i = 0; i < ea.size(); ++i) {
    EXPECT_EQ(ea.time(i), eb.time(i));
    EXPECT_EQ(ea.transition(i), eb.transition(i));
  }
  EXPECT_TRUE(a.simulator().state().discrete.values() == b.simulator().state().discrete.values());
  ASSERT_EQ(a.activations().size(), b.activations().size());
  for (std::size_t i = 0; i < a.activations().size(); ++i) {
    EXPECT_EQ(a.activations()[i].time, b.activations()[i].time);
    EXPECT_EQ(a.activations()[i].heading, b.activations()[i].heading);
  }
}

// What two observers heard, as exact values.
void ExpectSameReports(const RunRecorder& a, const RunRecorder& b) {
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t i = 0; i < a.log.size(); ++i) {
    EXPECT_EQ(a.log[i].time, b.log[i].time);
    EXPECT_EQ(a.log[i].text, b.log[i].text);
  }
  ASSERT_EQ(a.telemetry.size(), b.telemetry.size());
  for (std::size_t i = 0; i < a.telemetry.size(); ++i) {
    EXPECT_EQ(a.telemetry[i].time, b.telemetry[i].time);
    EXPECT_EQ(a.telemetry[i].thrust, b.telemetry[i].thrust);
    EXPECT_TRUE(a.telemetry[i].attitude_command == b.telemetry[i].attitude_command);
  }
}

std::unique_ptr<HybridController> StartFig6(const ControllerSetup& setup = {}, RunObserver* observer = nullptr) {
  Scenario s = Fig6Scenario();
  s.hybrid.safety.reaction_time = 0.7;
  auto hc = std::make_unique<HybridController>(s.hybrid, s.waypoint_ned,
                                               std::make_shared<hd::ConstantWind>(s.wind_ned), setup);
  if (observer) hc->AddObserver(*observer);
  hc->Start(StartState(s));
  DeliverReports(s, s.Intruders(), *hc);
  return hc;
}

TEST(CloneTest, ACopiedRunContinuesIdentically) {
  // 5 s: before the conflict (6.7 s); 7.3 s: in the maneuver.
  for (double at : {5.0, 7.3}) {
    SCOPED_TRACE("copied at " + std::to_string(at) + " s");
    RunRecorder whole;
    std::unique_ptr<HybridController> original = StartFig6({}, &whole);
    original->AdvanceTo(at);
    if (at > 7.0) {
      ASSERT_EQ(original->simulator().automaton().mode(original->simulator().state().mode).name(), "safety");
    }
    std::unique_ptr<HybridController> copy = original->Clone();
    ExpectSameRun(*original, *copy);  // the copy holds the past too
    const std::size_t heard_before = whole.telemetry.size();
    RunRecorder original_after, copy_after;
    original->AddObserver(original_after);
    copy->AddObserver(copy_after);
    original->AdvanceTo(30.0);
    copy->AdvanceTo(30.0);
    ExpectSameRun(*original, *copy);
    ExpectSameReports(original_after, copy_after);
    EXPECT_GT(copy_after.telemetry.size(), 1000u);  // 50 Hz for more than 20 s
    EXPECT_FALSE(copy_after.log.empty());           // the maneuver's end at least
    // The copy reports to its own observers only.
    EXPECT_EQ(whole.telemetry.size(), heard_before + original_after.telemetry.size());
    EXPECT_GE(original->activations().size(), 1u);
    // And the copy did not share the original's state: an uncopied run from scratch agrees.
    RunRecorder fresh_heard;
    std::unique_ptr<HybridController> fresh = StartFig6({}, &fresh_heard);
    fresh->AdvanceTo(30.0);
    ExpectSameRun(*fresh, *copy);
    ExpectSameReports(fresh_heard, whole);
  }
}

TEST(CloneTest, ACopyCanBranch) {
  // The copy goes its own way: a report only the copy hears changes only the copy.
  std::unique_ptr<HybridController> original = StartFig6();
  original->AdvanceTo(2.0);
  std::unique_ptr<HybridController> copy = original->Clone();
  hd::AdsbReport close;
  close.address = 0xB00002;
  close.time_of_applicability = close.time_of_receipt = 2.5;
  close.position_ned = original->state().head<3>() + Eigen::Vector3d(60.0, 0.0, 0.0);
  close.velocity_ned = {-30.0, 0.0, 0.0};
  copy->Deliver(close);
  original->AdvanceTo(4.0);
  copy->AdvanceTo(4.0);
  EXPECT_FALSE(original->safety().FindTrack(0xB00002).has_value());
  EXPECT_TRUE(copy->safety().FindTrack(0xB00002).has_value());
  EXPECT_FALSE(original->simulator().state().x == copy->simulator().state().x);
}

TEST(CloneTest, AUsersGuardReadsTheRunItIsEvaluatedIn) {
  // A user's guard that reads the run's safety controller: the copy's run for the copy.
  const ControllerSetup setup = [](HybridController& hc) {
    hc.AddMode("hold", [](double, const hd::QuadrotorState& x, hctl::FlightController& fc, ha::Vector& d) {
      hctl::AttitudeReference level;
      level.angles << 0.0, 0.0, 0.0;
      HybridController::SetMotors(fc.TrackAttitudeHoldingAltitude(x, level, x[2]).motors, d);
    });
    hc.AddTransition({.name = "heard", .source = "position", .target = "hold",
                      .guard = {.function = [](double, const ha::Vector&, const ha::DiscreteState& d) {
                        return 1.5 - static_cast<double>(HybridController::Run(d).safety.track_count());
                      }}});
  };
  std::unique_ptr<HybridController> original = StartFig6(setup);
  original->AdvanceTo(1.0);
  std::unique_ptr<HybridController> copy = original->Clone();
  hd::AdsbReport second;
  second.address = 0xB00003;
  second.time_of_applicability = second.time_of_receipt = 1.5;
  second.position_ned = {3000.0, 3000.0, -100.0};
  copy->Deliver(second);  // a second track: only the copy's guard fires
  original->AdvanceTo(3.0);
  copy->AdvanceTo(3.0);
  EXPECT_EQ(original->simulator().events().size(), 0u);
  ASSERT_EQ(copy->simulator().events().size(), 1u);
  EXPECT_EQ(copy->simulator().events().time(0), 1.5);
}

TEST(CloneTest, TheEnginesRunCopiesWithItsBookkeeping) {
  // A bouncing ball copied between bounces, adaptive steps and all.
  ha::HybridAutomaton a;
  a.AddMode(std::make_shared<ha::LambdaMode>("flight", 2, [](double, const ha::Vector& x, const ha::Vector&, ha::Vector& xd) {
    xd[0] = x[1];
    xd[1] = -9.81;
  }));
  ha::Transition bounce{.name = "bounce", .source = "flight", .target = "flight"};
  bounce.guard.function = [](double, const ha::Vector& x, const ha::Vector&) { return x[0]; };
  bounce.reset = [](double, const ha::Vector& pre, ha::Vector&, ha::Vector& post) {
    post[0] = pre[0];
    post[1] = -0.8 * pre[1];
  };
  a.AddTransition(bounce);
  ha::Simulator original(a);
  original.Initialize("flight", 0.0, ha::Vector{{5.0, 0.0}});
  original.AdvanceTo(1.3);
  ha::Simulator copy(original);
  original.AdvanceTo(6.0);
  copy.AdvanceTo(6.0);
  ASSERT_EQ(original.trajectory().size(), copy.trajectory().size());
  for (std::size_t i = 0; i < copy.trajectory().size(); ++i) {
    ASSERT_EQ(original.trajectory().time(i), copy.trajectory().time(i));
    ASSERT_TRUE(original.trajectory().state(i) == copy.trajectory().state(i));
  }
  EXPECT_GE(copy.events().size(), 3u);
}

// A lone leg (LoneLeg) flies on from a run in "position" where nothing can happen, as the run
// would, bit for bit: from the start with no report to hear, in wind (the baseline's), and
// after Fig. 6's maneuver with the helicopter's reports still arriving (a campaign run's tail:
// their times split the simulator's steps, and the leg's). Asked at the campaign's samples and
// at times off the controller's grid (each a short step of its own).
TEST(CloneTest, ALoneLegIsTheRunBitForBit) {
  struct Case {
    const char* what;
    bool traffic;
  };
  for (const Case& c : {Case{"the lone flight", false}, Case{"after the maneuver", true}}) {
    SCOPED_TRACE(c.what);
    Scenario s = Fig6Scenario();
    s.hybrid.safety.reaction_time = 0.7;
    s.wind_ned = {3.0, -2.0, 0.0};
    s.link.first_report_time = 0.1237;  // reports off the controller's 2 ms grid, as a latency puts them
    HybridController run(s.hybrid, s.waypoint_ned, std::make_shared<hd::ConstantWind>(s.wind_ned));
    run.Start(StartState(s));
    double from = 0.0;
    if (c.traffic) {
      DeliverReports(s, s.Intruders(), run);
      // Past the maneuver: 2 s after the run is back in "position".
      while (run.activations().empty() || run.simulator().state().mode != 0) {
        ASSERT_LT(from, 40.0) << "the maneuver never ended";
        from += 0.01;
        run.AdvanceTo(from);
      }
      from += 2.0;
      run.AdvanceTo(from);
      ASSERT_FALSE(run.simulator().scheduled_times().empty());  // reports still to come
    }
    LoneLeg lone(run);
    const std::size_t activations = run.activations().size();
    for (int k = 1; k <= 1500; ++k) {
      const double t = from + 0.01 * k + (k % 7 == 0 ? 0.0031 : 0.0);
      run.AdvanceTo(t);
      lone.AdvanceTo(t);
      ASSERT_EQ(lone.time(), run.simulator().state().time) << t;
      ASSERT_TRUE(lone.x() == hd::QuadrotorState(run.simulator().state().x)) << "at " << t << " s";
    }
    EXPECT_EQ(run.activations().size(), activations);  // nothing happened
    EXPECT_NEAR(lone.flown(), 15.0, 0.01);
  }
}

}  // namespace
}  // namespace heliguard::sim
