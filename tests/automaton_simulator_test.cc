// The hybrid simulator: event times against closed forms, trigger directions, permissive and
// re-armed transitions, Zeno detection, specification errors, discrete inputs, determinism.
#include <heliguard/automaton/simulator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

namespace heliguard::automaton {
namespace {

constexpr double kG = 9.81;
using Integrator = SimulatorOptions::Integrator;

// Ball: x = (height m, vertical velocity m/s), falling under gravity; the bounce keeps the
// height and reverses the velocity times the restitution e.
HybridAutomaton BouncingBall(double e) {
  HybridAutomaton a;
  a.AddMode(std::make_shared<LambdaMode>("flight", 2, [](double, const Vector& x, const Vector&, Vector& xd) {
    xd[0] = x[1];
    xd[1] = -kG;
  }));
  Transition bounce;
  bounce.name = "bounce";
  bounce.source = bounce.target = "flight";
  bounce.guard.function = [](double, const Vector& x, const Vector&) { return x[0]; };
  bounce.guard.direction = TriggerDirection::kPositiveToNonPositive;
  bounce.reset = [e](double, const Vector& pre, Vector&, Vector& post) {
    post[0] = pre[0];
    post[1] = -e * pre[1];
  };
  a.AddTransition(bounce);
  return a;
}

// Impact k (0-based) of a ball dropped from rest at h0: t_0 = sqrt(2 h0 / g), then each flight
// lasts 2 e^k v0 / g with v0 = g t_0.
double ImpactTime(double h0, double e, int k) {
  const double t0 = std::sqrt(2.0 * h0 / kG);
  double t = t0;
  for (int j = 1; j <= k; ++j) t += 2.0 * std::pow(e, j) * t0;
  return t;
}

SimulatorOptions Tight(Integrator integrator) {
  SimulatorOptions o;
  o.integrator = integrator;
  o.dormand_prince.relative_tolerance = 1e-10;
  o.dormand_prince.absolute_tolerance = 1e-10;
  o.rk4_step = 1e-3;
  return o;
}

class BallTest : public ::testing::TestWithParam<Integrator> {};

// Both integrators reproduce the parabola exactly (DP5 and RK4 are exact for polynomial
// solutions of degree <= 4, and so are their dense outputs), so the impact times carry only
// the localization error: each bracket ends at most 1e-9 s past its root, and the height left
// there (-v * 1e-9 m) shifts the next impact by about as much. Ten impacts: well under 1e-8 s.
TEST_P(BallTest, FirstTenImpactsMatchTheClosedForm) {
  const double h0 = 10.0, e = 0.9;
  Simulator sim(BouncingBall(e), Tight(GetParam()));
  sim.Initialize("flight", 0.0, Vector{{h0, 0.0}});
  sim.AdvanceTo(ImpactTime(h0, e, 9) + 0.1);
  ASSERT_EQ(sim.events().size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(sim.events().time(k), ImpactTime(h0, e, k), 1e-8) << "impact " << k;
    EXPECT_NEAR(sim.events().post_state(k)[1], -e * sim.events().pre_state(k)[1], 1e-12);
  }
}

// With e = 1 the reset preserves v^2 and h, and the flights are integrated exactly, so the
// energy g h + v^2 / 2 may only drift by round-off: checked against the tolerance 1e-10.
TEST_P(BallTest, ElasticBallKeepsItsEnergy) {
  Simulator sim(BouncingBall(1.0), Tight(GetParam()));
  sim.Initialize("flight", 0.0, Vector{{10.0, 0.0}});
  sim.AdvanceTo(ImpactTime(10.0, 1.0, 9) + 0.5);
  ASSERT_EQ(sim.events().size(), 10u);
  const double e0 = kG * 10.0;
  const Vector& x = sim.state().x;
  EXPECT_NEAR((kG * x[0] + 0.5 * x[1] * x[1]) / e0, 1.0, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Integrators, BallTest,
                         ::testing::Values(Integrator::kDormandPrince, Integrator::kRk4),
                         [](const auto& info) {
                           return info.param == Integrator::kRk4 ? std::string("Rk4")
                                                                 : std::string("DormandPrince");
                         });

// Zeno: with e = 0.5 the impacts accumulate at t_inf = t_0 (1 + 2e / (1 - e)) = 3 t_0.
TEST(SimulatorTest, ZenoBallStopsAtTheAccumulationTime) {
  Simulator sim(BouncingBall(0.5), Tight(Integrator::kDormandPrince));
  sim.Initialize("flight", 0.0, Vector{{1.0, 0.0}});
  const double t_inf = 3.0 * std::sqrt(2.0 / kG);
  try {
    sim.AdvanceTo(5.0);
    FAIL() << "no Zeno error";
  } catch (const ZenoError& z) {
    EXPECT_NEAR(z.time(), t_inf, 1e-3);
    EXPECT_NE(std::string(z.what()).find("flight"), std::string::npos) << z.what();
  }
}

// Thermostat: off, T' = -k (T - T_out); on, T' = -k (T - T_out) + q. Switch on at 18, off at
// 22. Exponential flows: DP5 at 1e-10 gives the switching times to ~1e-9 s.
TEST(SimulatorTest, ThermostatSwitchesAtTheAnalyticTimes) {
  constexpr double k = 0.1, t_out = 10.0, q = 2.0, lo = 18.0, hi = 22.0, t_start = 20.0;
  HybridAutomaton a;
  a.AddMode(std::make_shared<LambdaMode>("off", 1, [](double, const Vector& x, const Vector&, Vector& xd) {
    xd[0] = -k * (x[0] - t_out);
  }));
  a.AddMode(std::make_shared<LambdaMode>("on", 1, [](double, const Vector& x, const Vector&, Vector& xd) {
    xd[0] = -k * (x[0] - t_out) + q;
  }));
  Transition on{"heat", "off", "on", {}, {}, 0, TransitionKind::kUrgent};
  on.guard.function = [](double, const Vector& x, const Vector&) { return x[0] - lo; };
  Transition off{"stop", "on", "off", {}, {}, 0, TransitionKind::kUrgent};
  off.guard.function = [](double, const Vector& x, const Vector&) { return x[0] - hi; };
  off.guard.direction = TriggerDirection::kNonPositiveToPositive;
  a.AddTransition(on);
  a.AddTransition(off);
  Simulator sim(a, Tight(Integrator::kDormandPrince));
  sim.Initialize("off", 0.0, Vector{{t_start}});
  sim.AdvanceTo(40.0);
  const double t_eq = t_out + q / k;
  const double first = std::log((t_start - t_out) / (lo - t_out)) / k;
  const double heat = std::log((lo - t_eq) / (hi - t_eq)) / k;
  const double cool = std::log((hi - t_out) / (lo - t_out)) / k;
  ASSERT_GE(sim.events().size(), 6u);
  double expected = first;
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(sim.events().time(i), expected, 1e-8) << "switch " << i;
    expected += (i % 2 == 0) ? heat : cool;
  }
}

// A clock x' = 1 leaving mode "a" for the absorbing mode "b" when g(x) triggers.
Simulator ClockWithGuard(std::function<double(double)> g, TriggerDirection dir,
                         SimulatorOptions options = Tight(Integrator::kDormandPrince),
                         double max_rate = std::numeric_limits<double>::infinity()) {
  HybridAutomaton a;
  auto clock = [](double, const Vector&, const Vector&, Vector& xd) { xd[0] = 1.0; };
  a.AddMode(std::make_shared<LambdaMode>("a", 1, clock));
  a.AddMode(std::make_shared<LambdaMode>("b", 1, clock));
  Transition t{"go", "a", "b", {}, {}, 0, TransitionKind::kUrgent};
  t.guard.function = [g](double, const Vector& x, const Vector&) { return g(x[0]); };
  t.guard.direction = dir;
  t.guard.max_rate = max_rate;
  a.AddTransition(t);
  Simulator sim(a, options);
  sim.Initialize("a", 0.0, Vector{{0.0}});
  return sim;
}

// The clock's flow is integrated exactly, so the adaptive steps grow without bound and would
// step over a whole period of cos: each guard declares |d cos(x)/dt| <= 1.
Simulator ClockWithGuard(std::function<double(double)> g, TriggerDirection dir, double max_rate) {
  return ClockWithGuard(std::move(g), dir, Tight(Integrator::kDormandPrince), max_rate);
}

TEST(SimulatorTest, EachTriggerDirectionFiresOnlyOnItsCrossing) {
  const double half_pi = std::numbers::pi / 2;
  auto cosine = [](double x) { return std::cos(x); };
  // cos falls through zero at pi/2 and rises through it at 3 pi/2.
  Simulator down = ClockWithGuard(cosine, TriggerDirection::kPositiveToNonPositive, 1.0);
  down.AdvanceTo(6.0);
  ASSERT_EQ(down.events().size(), 1u);
  EXPECT_NEAR(down.events().time(0), half_pi, 1e-8);

  Simulator up = ClockWithGuard(cosine, TriggerDirection::kNonPositiveToPositive, 1.0);
  up.AdvanceTo(6.0);
  ASSERT_EQ(up.events().size(), 1u);
  EXPECT_NEAR(up.events().time(0), 3 * half_pi, 1e-8);

  Simulator either = ClockWithGuard(cosine, TriggerDirection::kEither, 1.0);
  either.AdvanceTo(6.0);
  ASSERT_EQ(either.events().size(), 1u);
  EXPECT_NEAR(either.events().time(0), half_pi, 1e-8);

  // Crossings in the other direction only: nothing fires.
  Simulator wrong_up = ClockWithGuard(cosine, TriggerDirection::kNonPositiveToPositive, 1.0);
  wrong_up.AdvanceTo(3.0);  // contains only the falling crossing at pi/2
  EXPECT_EQ(wrong_up.events().size(), 0u);
  Simulator wrong_down = ClockWithGuard([](double x) { return -std::cos(x); },
                                        TriggerDirection::kPositiveToNonPositive, 1.0);
  wrong_down.AdvanceTo(3.0);
  EXPECT_EQ(wrong_down.events().size(), 0u);
  EXPECT_EQ(wrong_down.state().mode, 0u);
}

// g = (x - 1)^2 - 1e-4 is negative only for x in (0.99, 1.01): a 0.02 s excursion inside the
// RK4 step [0.9, 1.2], with the same sign at both step ends. Without a rate bound it is missed (the
// documented limitation); with |dg/dt| <= 2 |x - 1| <= 6 on [0, 4] it is found at 0.99.
TEST(SimulatorTest, ShortExcursionIsFoundOnlyWithARateBound) {
  SimulatorOptions o = Tight(Integrator::kRk4);
  o.rk4_step = 0.3;
  auto dip = [](double x) { return (x - 1.0) * (x - 1.0) - 1e-4; };
  Simulator blind = ClockWithGuard(dip, TriggerDirection::kPositiveToNonPositive, o);
  blind.AdvanceTo(4.0);
  EXPECT_EQ(blind.events().size(), 0u);
  Simulator bounded = ClockWithGuard(dip, TriggerDirection::kPositiveToNonPositive, o, 6.0);
  bounded.AdvanceTo(4.0);
  ASSERT_EQ(bounded.events().size(), 1u);
  EXPECT_NEAR(bounded.events().time(0), 0.99, 1e-8);
}

// Two guards crossing at the same instant: the higher priority fires; at equal priority, the
// first declared.
TEST(SimulatorTest, PriorityBreaksTiesBetweenSimultaneousCrossings) {
  for (int low_first : {0, 1}) {
    HybridAutomaton a;
    auto clock = [](double, const Vector&, const Vector&, Vector& xd) { xd[0] = 1.0; };
    for (const char* name : {"a", "low", "high"}) a.AddMode(std::make_shared<LambdaMode>(name, 1, clock));
    auto at_two = [](double, const Vector& x, const Vector&) { return 2.0 - x[0]; };
    Transition low{"to_low", "a", "low", {at_two}, {}, 1, TransitionKind::kUrgent};
    Transition high{"to_high", "a", "high", {at_two}, {}, 5, TransitionKind::kUrgent};
    if (low_first) {
      a.AddTransition(low);
      a.AddTransition(high);
    } else {
      a.AddTransition(high);
      a.AddTransition(low);
    }
    Simulator sim(a, Tight(Integrator::kRk4));
    sim.Initialize("a", 0.0, Vector{{0.0}});
    sim.AdvanceTo(3.0);
    ASSERT_EQ(sim.events().size(), 1u);
    EXPECT_EQ(sim.automaton().mode(sim.state().mode).name(), "high");
    EXPECT_NEAR(sim.events().time(0), 2.0, 1e-8);
  }
}

// Crossings at 1.0 (low priority) and 1.0 + 5e-10 s (high priority), different functions, in
// the same step: within the 1e-9 s tolerance they are simultaneous, so the high one fires.
TEST(SimulatorTest, PriorityWinsWithinTheTimeTolerance) {
  HybridAutomaton a;
  auto clock = [](double, const Vector&, const Vector&, Vector& xd) { xd[0] = 1.0; };
  for (const char* name : {"a", "low", "high"}) a.AddMode(std::make_shared<LambdaMode>(name, 1, clock));
  a.AddTransition({.name = "to_low", .source = "a", .target = "low",
                   .guard = {[](double, const Vector& x, const Vector&) { return 1.0 - x[0]; }},
                   .priority = 1});
  a.AddTransition({.name = "to_high", .source = "a", .target = "high",
                   .guard = {[](double, const Vector& x, const Vector&) { return 3.0 * (1.0 + 5e-10 - x[0]); }},
                   .priority = 2});
  Simulator sim(a, Tight(Integrator::kRk4));
  sim.Initialize("a", 0.0, Vector{{0.3005}});  // both crossings fall mid-step (near t = 0.6995)
  sim.AdvanceTo(2.0);
  ASSERT_EQ(sim.events().size(), 1u);
  EXPECT_EQ(sim.automaton().mode(sim.state().mode).name(), "high");
}

// g = -(x - 0.2)(x - 0.4)(x - 2.9) crosses downwards at 0.2 and 2.9 inside one 3 s RK4 step.
// With a rate bound (|g'| <= 20 on [0, 3]) the earliest crossing is found, not the last.
TEST(SimulatorTest, RateBoundFindsTheEarliestOfSeveralCrossingsInOneStep) {
  SimulatorOptions o = Tight(Integrator::kRk4);
  o.rk4_step = 3.0;
  auto cubic = [](double x) { return -(x - 0.2) * (x - 0.4) * (x - 2.9); };
  Simulator sim = ClockWithGuard(cubic, TriggerDirection::kPositiveToNonPositive, o, 20.0);
  sim.AdvanceTo(3.0);
  ASSERT_EQ(sim.events().size(), 1u);
  EXPECT_NEAR(sim.events().time(0), 0.2, 1e-8);
}

TEST(SimulatorTest, CrossingExactlyAtTheFinalTimeFires) {
  Simulator sim = ClockWithGuard([](double x) { return 1.5 - x; }, TriggerDirection::kPositiveToNonPositive,
                                 Tight(Integrator::kRk4));
  sim.AdvanceTo(1.5);
  ASSERT_EQ(sim.events().size(), 1u);
  EXPECT_DOUBLE_EQ(sim.events().time(0), 1.5);
}

// A discrete input that breaks the invariant takes the enabled permissive exit at its time.
TEST(SimulatorTest, DiscreteInputThatBreaksTheInvariantTakesThePermissiveExit) {
  HybridAutomaton a;
  auto clock = [](double, const Vector&, const Vector&, Vector& xd) { xd[0] = 1.0; };
  a.AddMode(std::make_shared<LambdaMode>("a", 1, clock,
                                         [](double, const Vector&, const Vector& d) { return 0.5 - d[0]; }));
  a.AddMode(std::make_shared<LambdaMode>("b", 1, clock));
  a.AddTransition({.name = "leave", .source = "a", .target = "b",
                   .guard = {.function = [](double, const Vector&, const Vector&) { return 1.0; },
                             .direction = TriggerDirection::kEither},
                   .kind = TransitionKind::kPermissive});
  Simulator sim(a, Tight(Integrator::kDormandPrince));
  sim.Initialize("a", 0.0, Vector{{0.0}}, Vector{{0.0}});
  sim.ScheduleEvent("forbid", 0.75, [](double, const Vector&, Vector& d) { d[0] = 1.0; });
  sim.AdvanceTo(2.0);
  ASSERT_EQ(sim.events().size(), 1u);
  EXPECT_DOUBLE_EQ(sim.events().time(0), 0.75);
  EXPECT_EQ(sim.state().mode, 1u);
}

// A guard the reset puts exactly at zero: it fires at its crossing, not again right after.
TEST(SimulatorTest, ResetThatLeavesTheGuardAtZeroFiresOnce) {
  for (TriggerDirection dir : {TriggerDirection::kNonPositiveToPositive, TriggerDirection::kEither,
                               TriggerDirection::kPositiveToNonPositive}) {
    HybridAutomaton a;
    a.AddMode(std::make_shared<LambdaMode>("a", 1, [](double, const Vector&, const Vector&, Vector& xd) {
      xd[0] = 1.0;
    }));
    Transition t{"hit", "a", "a", {}, {}, 0, TransitionKind::kUrgent};
    // x - 1 crosses upwards at x = 1; for the falling direction use 1 - x (same crossing).
    const double sign = dir == TriggerDirection::kPositiveToNonPositive ? -1.0 : 1.0;
    t.guard.function = [sign](double, const Vector& x, const Vector&) { return sign * (x[0] - 1.0); };
    t.guard.direction = dir;
    t.reset = [](double, const Vector&, Vector&, Vector& post) { post[0] = 1.0; };
    a.AddTransition(t);
    Simulator sim(a, Tight(Integrator::kDormandPrince));
    sim.Initialize("a", 0.0, Vector{{0.0}});
    sim.AdvanceTo(3.0);
    ASSERT_EQ(sim.events().size(), 1u);
    EXPECT_NEAR(sim.events().time(0), 1.0, 1e-8);
    EXPECT_NEAR(sim.state().x[0], 3.0, 1e-8);
  }
}

// Mode "a" may stay while x <= 5 (its invariant). The permissive exit is enabled from x > 1 but
// is not taken then; it is taken when the invariant would be violated, at x = 5.
HybridAutomaton PermissiveClock(double enabled_from) {
  HybridAutomaton a;
  auto clock = [](double, const Vector&, const Vector&, Vector& xd) { xd[0] = 1.0; };
  a.AddMode(std::make_shared<LambdaMode>("a", 1, clock,
                                         [](double, const Vector& x, const Vector&) { return 5.0 - x[0]; }));
  a.AddMode(std::make_shared<LambdaMode>("b", 1, clock));
  Transition t{"leave", "a", "b", {}, {}, 0, TransitionKind::kPermissive};
  t.guard.function = [enabled_from](double, const Vector& x, const Vector&) { return x[0] - enabled_from; };
  t.guard.direction = TriggerDirection::kNonPositiveToPositive;
  a.AddTransition(t);
  return a;
}

TEST(SimulatorTest, FailedInitializeLeavesNoRunAndPeriodicInputsStartAtTheRun) {
  int calls = 0;
  HybridAutomaton a = PermissiveClock(1.0);
  a.AddPeriodicInput({"fast", 1e-3, 0.0, [&calls](double, ModeId, const Vector&, DiscreteState&) { ++calls; }});
  Simulator sim(a);
  EXPECT_THROW(sim.Initialize("a", 0.0, Vector{{6.0}}), InvariantViolationError);
  EXPECT_THROW(sim.AdvanceTo(1.0), std::logic_error);
  EXPECT_THROW(sim.ScheduleEvent("early", 1.0, [](double, const Vector&, Vector&) {}), std::logic_error);
  EXPECT_EQ(calls, 0);
  sim.Initialize("a", 100.0, Vector{{0.0}});  // from the run's start
  sim.AdvanceTo(100.0105);
  EXPECT_EQ(calls, 11);  // 100.000, 100.001, ..., 100.010
}

TEST(SimulatorTest, PeriodicInputsNameWhatIsWrong) {
  HybridAutomaton a = PermissiveClock(1.0);
  auto noop = [](double, ModeId, const Vector&, DiscreteState&) {};
  for (const PeriodicInput& bad : {PeriodicInput{"zero", 0.0, 0.0, noop}, PeriodicInput{"late", 0.1, -1.0, noop},
                                   PeriodicInput{"none", 0.1, 0.0, {}}}) {
    try {
      a.AddPeriodicInput(bad);
      ADD_FAILURE() << bad.name << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + bad.name + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(a.periodic_inputs().empty());
}

// The run's own data, kept by the simulator: a periodic input's counter and the times it saw.
struct Counter {
  int ticks = 0;
  std::vector<double> seen;
};

// The data is part of the run: a copy of the simulator continues with its own copy (and the same
// results), a reset that throws leaves it as it was, and asking for another type says so.
TEST(SimulatorTest, TheRunsDataIsCopiedWithTheRunAndLeftAsItWasByAThrowingReset) {
  HybridAutomaton a = BouncingBall(0.8);
  a.AddPeriodicInput({"tick", 0.1, 0.0, [](double t, ModeId, const Vector&, DiscreteState& d) {
                        Counter& c = d.Get<Counter>();
                        ++c.ticks;
                        c.seen.push_back(t);
                      }});
  Simulator sim(a);
  sim.Initialize("flight", 0.0, Vector{{5.0, 0.0}}, Vector(), Counter{});
  sim.AdvanceTo(0.55);
  EXPECT_EQ(sim.state().discrete.Get<Counter>().ticks, 6);  // 0, 0.1, ..., 0.5
  Simulator copy(sim);
  copy.AdvanceTo(2.0);
  EXPECT_EQ(sim.state().discrete.Get<Counter>().ticks, 6);  // the copy's ticks are its own
  sim.AdvanceTo(2.0);
  EXPECT_EQ(copy.state().discrete.Get<Counter>().ticks, 21);
  EXPECT_EQ(sim.state().discrete.Get<Counter>().seen, copy.state().discrete.Get<Counter>().seen);
  EXPECT_THROW(sim.state().discrete.Get<int>(), std::logic_error);

  HybridAutomaton b;
  b.AddMode(std::make_shared<LambdaMode>("flight", 2, [](double, const Vector& x, const Vector&, Vector& xd) {
    xd[0] = x[1];
    xd[1] = -kG;
  }));
  Transition bounce{.name = "bounce", .source = "flight", .target = "flight"};
  bounce.guard.function = [](double, const Vector& x, const DiscreteState&) { return x[0]; };
  bounce.reset = [](double, const Vector&, DiscreteState& d, Vector&) {
    ++d.Get<Counter>().ticks;
    d[0] = 99.0;
    throw std::runtime_error("no bounce");
  };
  b.AddTransition(bounce);
  Simulator fails(b);
  fails.Initialize("flight", 0.0, Vector{{1.0, 0.0}}, Vector{{1.0}}, Counter{});
  EXPECT_THROW(fails.AdvanceTo(1.0), std::runtime_error);
  EXPECT_EQ(fails.state().discrete.Get<Counter>().ticks, 0);
  EXPECT_EQ(fails.state().discrete[0], 1.0);
}

TEST(SimulatorTest, PermissiveTransitionIsNotTakenWhileTheInvariantHolds) {
  Simulator sim(PermissiveClock(1.0), Tight(Integrator::kDormandPrince));
  sim.Initialize("a", 0.0, Vector{{0.0}});
  sim.AdvanceTo(4.0);
  EXPECT_EQ(sim.events().size(), 0u);
  EXPECT_EQ(sim.state().mode, 0u);
  sim.AdvanceTo(7.0);
  ASSERT_EQ(sim.events().size(), 1u);
  EXPECT_NEAR(sim.events().time(0), 5.0, 1e-8);
  EXPECT_EQ(sim.state().mode, 1u);
}

TEST(SimulatorTest, InvariantExitWithNoEnabledTransitionIsBlocked) {
  Simulator sim(PermissiveClock(10.0), Tight(Integrator::kDormandPrince));
  sim.Initialize("a", 0.0, Vector{{0.0}});
  try {
    sim.AdvanceTo(7.0);
    FAIL() << "no BlockedError";
  } catch (const BlockedError& e) {
    EXPECT_NE(std::string(e.what()).find("mode 'a'"), std::string::npos) << e.what();
  }
}

// A clock whose rate is discrete[0], in mode "wait" until the flag discrete[1] rises above 0.5,
// then in "alert".
HybridAutomaton FlaggedClock() {
  HybridAutomaton a;
  auto rate = [](double, const Vector&, const Vector& d, Vector& xd) { xd[0] = d[0]; };
  a.AddMode(std::make_shared<LambdaMode>("wait", 1, rate));
  a.AddMode(std::make_shared<LambdaMode>("alert", 1, rate));
  Transition t{"flag", "wait", "alert", {}, {}, 0, TransitionKind::kUrgent};
  t.guard.function = [](double, const Vector&, const Vector& d) { return d[1] - 0.5; };
  t.guard.direction = TriggerDirection::kNonPositiveToPositive;
  a.AddTransition(t);
  return a;
}

// Discrete inputs: a 10 Hz zero-order-hold "controller" sets the clock's rate to 1 or 2
// alternately; an external event at 0.55 s raises a flag that the guard watches. The state is
// then piecewise linear and known exactly, and the jump happens at the event's time exactly.
TEST(SimulatorTest, PeriodicAndExternalInputsChangeDiscreteVariables) {
  HybridAutomaton a = FlaggedClock();
  int ticks = 0;
  a.AddPeriodicInput({"controller", 0.1, 0.0, [&ticks](double, ModeId, const Vector&, DiscreteState& d) {
                        d[0] = (ticks++ % 2 == 0) ? 1.0 : 2.0;
                      }});
  Simulator sim(a, Tight(Integrator::kRk4));
  sim.Initialize("wait", 0.0, Vector{{0.0}}, Vector{{0.0, 0.0}});
  sim.ScheduleEvent("report", 0.55, [](double, const Vector&, Vector& d) { d[1] = 1.0; });
  sim.AdvanceTo(1.0);
  ASSERT_EQ(sim.events().size(), 1u);
  EXPECT_DOUBLE_EQ(sim.events().time(0), 0.55);
  EXPECT_EQ(sim.state().mode, 1u);
  EXPECT_EQ(ticks, 11);  // 0.0, 0.1, ..., 1.0
  // Rates 1, 2, 1, 2, ... over ten 0.1 s intervals: 0.1 * (5 * 1 + 5 * 2) = 1.5.
  EXPECT_NEAR(sim.state().x[0], 1.5, 1e-12);
}

// PeriodicInput::leaves_guards: the same 10 Hz rate-setting controller, promised to leave the
// guards, still changes the flow at once (the same exact state), and without record_steps its
// ticks keep no trajectory point. An input that breaks the promise (it raises the guard's flag
// at 0.3 s) is seen only at the end of the next step, as a crossing localized inside it (here
// an ulp after 0.3 s), instead of as a jump at the input's own time.
TEST(SimulatorTest, AnInputThatLeavesTheGuardsChangesTheFlowAlone) {
  for (const bool promised : {false, true}) {
    HybridAutomaton a = FlaggedClock();
    int ticks = 0;
    PeriodicInput controller{"controller", 0.1, 0.0, [&ticks](double, ModeId, const Vector&, DiscreteState& d) {
                               d[0] = (ticks++ % 2 == 0) ? 1.0 : 2.0;
                             }};
    controller.leaves_guards = true;
    a.AddPeriodicInput(controller);
    PeriodicInput flag{"flag", 10.0, 0.3, [](double, ModeId, const Vector&, DiscreteState& d) { d[1] = 1.0; }};
    flag.leaves_guards = promised;
    a.AddPeriodicInput(flag);
    SimulatorOptions options = Tight(Integrator::kRk4);
    options.record_steps = false;
    Simulator sim(a, options);
    sim.Initialize("wait", 0.0, Vector{{0.0}}, Vector{{0.0, 0.0}});
    sim.AdvanceTo(1.0);
    SCOPED_TRACE(promised ? "the flag promised to leave the guards" : "the flag announced");
    ASSERT_EQ(sim.events().size(), 1u);
    if (promised) {
      EXPECT_GT(sim.events().time(0), 0.3);
      EXPECT_LE(sim.events().time(0), 0.3 + options.rk4_step + 1e-12);
    } else {
      EXPECT_EQ(sim.events().time(0), 0.3);  // the input's own time, not a localized crossing
    }
    EXPECT_EQ(ticks, 11);
    EXPECT_NEAR(sim.state().x[0], 1.5, 1e-12);
    for (std::size_t i = 0; i < sim.trajectory().size(); ++i) {
      EXPECT_NE(sim.trajectory().kind(i), PointKind::kInput) << "at " << sim.trajectory().time(i) << " s";
    }
  }
}

TEST(SimulatorTest, SpecificationErrorsNameWhatIsWrong) {
  EXPECT_THROW(Simulator(HybridAutomaton{}), EmptyAutomatonError);

  auto one = [](double, const Vector&, const Vector&, Vector& xd) { xd.setZero(); };
  HybridAutomaton unknown;
  unknown.AddMode(std::make_shared<LambdaMode>("a", 1, one));
  Transition t{"to_nowhere", "a", "nowhere", {}, {}, 0, TransitionKind::kUrgent};
  t.guard.function = [](double, const Vector& x, const Vector&) { return x[0]; };
  unknown.AddTransition(t);
  try {
    unknown.Validate();
    FAIL();
  } catch (const UnknownModeError& e) {
    EXPECT_EQ(e.transition(), "to_nowhere");
    EXPECT_EQ(e.mode(), "nowhere");
  }

  HybridAutomaton sizes;
  sizes.AddMode(std::make_shared<LambdaMode>("small", 1, one));
  sizes.AddMode(std::make_shared<LambdaMode>("big", 2, one));
  Transition grow{"grow", "small", "big", t.guard, {}, 0, TransitionKind::kUrgent};
  sizes.AddTransition(grow);
  try {
    sizes.Validate();
    FAIL();
  } catch (const StateSizeMismatchError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'small'"), std::string::npos) << what;
    EXPECT_NE(what.find("'big'"), std::string::npos) << what;
  }

  HybridAutomaton dup;
  dup.AddMode(std::make_shared<LambdaMode>("a", 1, one));
  EXPECT_THROW(dup.AddMode(std::make_shared<LambdaMode>("a", 1, one)), InvalidModeError);
  EXPECT_THROW(dup.AddMode(std::make_shared<LambdaMode>("z", 0, one)), InvalidModeError);

  HybridAutomaton no_guard;
  no_guard.AddMode(std::make_shared<LambdaMode>("a", 1, one));
  no_guard.AddTransition(Transition{"blind", "a", "a", {}, {}, 0, TransitionKind::kUrgent});
  EXPECT_THROW(no_guard.Validate(), InvalidTransitionError);

  Simulator inv(PermissiveClock(1.0));
  try {
    inv.Initialize("a", 0.0, Vector{{6.0}});
    FAIL();
  } catch (const InvariantViolationError& e) {
    EXPECT_NE(std::string(e.what()).find("mode 'a'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(inv.Initialize("a", 0.0, Vector{{1.0, 2.0}}), StateSizeMismatchError);
  EXPECT_THROW(inv.Initialize("c", 0.0, Vector{{1.0}}), UnknownModeError);

  // A user reset that returns a state of the wrong size is caught when it fires.
  HybridAutomaton bad_reset;
  bad_reset.AddMode(std::make_shared<LambdaMode>("a", 1, [](double, const Vector&, const Vector&, Vector& xd) {
    xd[0] = 1.0;
  }));
  Transition r{"shrink", "a", "a", {}, {}, 0, TransitionKind::kUrgent};
  r.guard.function = [](double, const Vector& x, const Vector&) { return 1.0 - x[0]; };
  r.reset = [](double, const Vector&, Vector&, Vector& post) { post.resize(3); };
  bad_reset.AddTransition(r);
  Simulator bad(bad_reset);
  bad.Initialize("a", 0.0, Vector{{0.0}});
  EXPECT_THROW(bad.AdvanceTo(2.0), StateSizeMismatchError);
}

// Level semantics. Modes "cruise" and "avoid" (state: a clock). Discrete 0 is a threat flag a
// report sets; "threat" (cruise -> avoid) has the guard 0.5 - threat (<= 0 while threatened).
// "give_up" (avoid -> cruise) is a user's transition at t = 2 s that hands back to cruise while
// the threat still holds: an edge guard is disarmed on entry and never fires again; a level
// guard fires at the instant of entry.
HybridAutomaton ThreatAutomaton(bool level) {
  HybridAutomaton a;
  auto clock = [](double, const Vector&, const Vector&, Vector& xd) { xd[0] = 1.0; };
  a.AddMode(std::make_shared<LambdaMode>("cruise", 1, clock));
  a.AddMode(std::make_shared<LambdaMode>("avoid", 1, clock));
  Transition threat{.name = "threat", .source = "cruise", .target = "avoid"};
  threat.guard.function = [](double, const Vector&, const Vector& d) { return 0.5 - d[0]; };
  threat.guard.level = level;
  a.AddTransition(threat);
  Transition give_up{.name = "give_up", .source = "avoid", .target = "cruise"};
  give_up.guard.function = [](double, const Vector& x, const Vector&) { return x[0] - 2.0; };
  give_up.guard.direction = TriggerDirection::kNonPositiveToPositive;
  a.AddTransition(give_up);
  return a;
}

TEST(SimulatorTest, LevelGuardFiresWhenItsModeIsEnteredWithTheConditionHolding) {
  for (bool level : {false, true}) {
    Simulator sim(ThreatAutomaton(level), Tight(Integrator::kRk4));
    sim.Initialize("cruise", 0.0, Vector{{0.0}}, Vector{{0.0}});
    sim.ScheduleEvent("report", 1.0, [](double, const Vector&, Vector& d) { d[0] = 1.0; });
    sim.AdvanceTo(5.0);
    // Both: the report fires "threat" at 1 s (a crossing at a discrete input), "give_up" at 2 s.
    ASSERT_GE(sim.events().size(), 2u) << "level " << level;
    EXPECT_EQ(sim.TransitionName(0), "threat");
    EXPECT_DOUBLE_EQ(sim.events().time(0), 1.0);
    EXPECT_EQ(sim.TransitionName(1), "give_up");
    EXPECT_NEAR(sim.events().time(1), 2.0, 1e-8);
    if (!level) {
      // Edge: cruise was entered with the threat holding, so it never fires again.
      EXPECT_EQ(sim.events().size(), 2u);
      EXPECT_EQ(sim.automaton().mode(sim.state().mode).name(), "cruise");
    } else {
      // Level: "threat" fires at the instant cruise is entered; then "give_up" cannot fire
      // again (the clock is past 2 s and its edge guard is disarmed on entry).
      ASSERT_EQ(sim.events().size(), 3u);
      EXPECT_EQ(sim.TransitionName(2), "threat");
      EXPECT_EQ(sim.events().time(2), sim.events().time(1));
      EXPECT_EQ(sim.automaton().mode(sim.state().mode).name(), "avoid");
    }
  }
}

TEST(SimulatorTest, TheEventLogNamesJumpsAndScheduledInputsInTheirOrder) {
  HybridAutomaton a = ThreatAutomaton(true);
  a.AddPeriodicInput({"tick", 0.5, 0.0, [](double, ModeId, const Vector&, DiscreteState&) {}});  // not logged
  Simulator sim(a, Tight(Integrator::kRk4));
  sim.Initialize("cruise", 0.0, Vector{{0.0}}, Vector{{0.0}});
  sim.ScheduleEvent("report", 1.0, [](double, const Vector&, Vector& d) { d[0] = 1.0; });
  sim.AdvanceTo(3.0);
  ASSERT_EQ(sim.inputs().size(), 1u);
  EXPECT_EQ(sim.inputs().name(0), "report");
  EXPECT_EQ(sim.automaton().mode(sim.inputs().mode(0)).name(), "cruise");
  EXPECT_EQ(sim.TransitionName(0), "threat");
  std::ostringstream csv;
  sim.WriteEventsCsv(csv);
  std::istringstream lines(csv.str());
  std::vector<std::string> kinds;
  for (std::string line; std::getline(lines, line);) kinds.push_back(line.substr(0, line.find(',', line.find(',') + 1)));
  // The report, then the jump it caused at the same time, then the hand-back and the level guard.
  ASSERT_EQ(kinds.size(), 5u);
  EXPECT_EQ(kinds[0], "t_s,kind");
  EXPECT_EQ(kinds[1], "1,input");
  EXPECT_EQ(kinds[2], "1,jump");
  EXPECT_NE(csv.str().find(",input,report,cruise,cruise,"), std::string::npos) << csv.str();
  EXPECT_NE(csv.str().find(",jump,give_up,avoid,cruise,"), std::string::npos) << csv.str();
}

TEST(SimulatorTest, LevelGuardHoldingAtTheStartFiresAtTheStartTime) {
  Simulator sim(ThreatAutomaton(true), Tight(Integrator::kDormandPrince));
  sim.Initialize("cruise", 0.25, Vector{{0.0}}, Vector{{1.0}});
  sim.AdvanceTo(0.25);
  ASSERT_EQ(sim.events().size(), 1u);
  EXPECT_EQ(sim.events().time(0), 0.25);
  EXPECT_EQ(sim.automaton().mode(sim.state().mode).name(), "avoid");
}

TEST(SimulatorTest, LevelGuardAtExactlyZeroIsPastAFallingCrossing) {
  // g = 0 is the non-positive side: a falling level guard fires there; an edge one does not arm.
  for (bool level : {false, true}) {
    Simulator sim(ThreatAutomaton(level), Tight(Integrator::kRk4));
    sim.Initialize("cruise", 0.0, Vector{{0.0}}, Vector{{0.5}});
    sim.AdvanceTo(1.0);
    EXPECT_EQ(sim.events().size(), level ? 1u : 0u) << "level " << level;
  }
}

TEST(SimulatorTest, ACycleOfLevelGuardsThatHoldAtOnceIsZeno) {
  HybridAutomaton a;
  auto still = [](double, const Vector&, const Vector&, Vector& xd) { xd.setZero(); };
  a.AddMode(std::make_shared<LambdaMode>("a", 1, still));
  a.AddMode(std::make_shared<LambdaMode>("b", 1, still));
  for (auto [from, to] : {std::pair{"a", "b"}, std::pair{"b", "a"}}) {
    Transition t{.name = std::string(from) + "_to_" + to, .source = from, .target = to};
    t.guard.function = [](double, const Vector&, const Vector&) { return -1.0; };
    t.guard.level = true;
    a.AddTransition(t);
  }
  Simulator sim(a);
  sim.Initialize("a", 0.0, Vector{{0.0}});
  EXPECT_THROW(sim.AdvanceTo(1.0), ZenoError);
}

TEST(SimulatorTest, LevelGuardsNeedASideAndAnUrgentTransition) {
  auto one = [](double, const Vector&, const Vector&, Vector& xd) { xd.setZero(); };
  for (auto [direction, kind] : {std::pair{TriggerDirection::kEither, TransitionKind::kUrgent},
                                 std::pair{TriggerDirection::kPositiveToNonPositive, TransitionKind::kPermissive}}) {
    HybridAutomaton a;
    a.AddMode(std::make_shared<LambdaMode>("a", 1, one));
    Transition t{.name = "bad_level", .source = "a", .target = "a", .kind = kind};
    t.guard.function = [](double, const Vector& x, const Vector&) { return x[0]; };
    t.guard.direction = direction;
    t.guard.level = true;
    a.AddTransition(t);
    try {
      a.Validate();
      FAIL();
    } catch (const InvalidTransitionError& e) {
      EXPECT_NE(std::string(e.what()).find("'bad_level'"), std::string::npos) << e.what();
    }
  }
}

std::string BallRunCsv() {
  HybridAutomaton a = BouncingBall(0.8);
  a.AddPeriodicInput({"tick", 0.05, 0.0, [](double, ModeId, const Vector&, DiscreteState&) {}});
  Simulator sim(a);
  sim.Initialize("flight", 0.0, Vector{{5.0, 1.0}});
  sim.AdvanceTo(4.0);
  std::ostringstream out;
  sim.WriteTrajectoryCsv(out);
  sim.WriteEventsCsv(out);
  return out.str();
}

// Records what a simulator reports, for comparison with its own trajectory and event log.
struct PointRecorder : SimulatorObserver {
  int starts = 0;
  Trajectory points;
  std::vector<std::size_t> jumps;
  void OnStart(const Simulator&) override { ++starts; }
  void OnPoint(double t, ModeId mode, PointKind kind, const Vector& x) override { points.Append(t, mode, kind, x); }
  void OnJump(double, std::size_t transition, ModeId, ModeId) override { jumps.push_back(transition); }
};

void ExpectSamePoints(const Trajectory& a, const Trajectory& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.time(i), b.time(i)) << i;
    EXPECT_EQ(a.kind(i), b.kind(i)) << i;
    EXPECT_EQ(a.mode(i), b.mode(i)) << i;
    EXPECT_EQ(a.state(i), b.state(i)) << i;
  }
}

// An observer sees every point of the trajectory and every jump, in order; the steps too when
// the trajectory does not keep them; a copy of the run reports to nobody, and a removed
// observer hears nothing more.
TEST(SimulatorTest, ObserversSeeEveryPointAndJumpAndAreNotCopied) {
  Simulator sim(BouncingBall(0.8), Tight(Integrator::kRk4));
  PointRecorder seen;
  sim.AddObserver(seen);
  sim.Initialize("flight", 0.0, Vector{{10.0, 0.0}});
  sim.ScheduleEvent("nudge", 0.5, [](double, const Vector&, Vector&) {});
  sim.AdvanceTo(2.0);
  EXPECT_EQ(seen.starts, 1);
  ExpectSamePoints(seen.points, sim.trajectory());
  ASSERT_EQ(seen.jumps.size(), sim.events().size());
  ASSERT_FALSE(seen.jumps.empty());
  for (std::size_t i = 0; i < seen.jumps.size(); ++i) EXPECT_EQ(seen.jumps[i], sim.events().transition(i));

  const std::size_t before = seen.points.size();
  Simulator copy(sim);
  copy.AdvanceTo(3.0);
  EXPECT_EQ(seen.points.size(), before);  // the copy's points are its own
  sim.RemoveObserver(seen);
  sim.AdvanceTo(3.0);
  EXPECT_EQ(seen.points.size(), before);

  // Without record_steps the observer still sees every step: the points a recording run keeps.
  SimulatorOptions sparse = Tight(Integrator::kRk4);
  sparse.record_steps = false;
  Simulator quiet(BouncingBall(0.8), sparse), full(BouncingBall(0.8), Tight(Integrator::kRk4));
  PointRecorder all;
  quiet.AddObserver(all);
  quiet.Initialize("flight", 0.0, Vector{{10.0, 0.0}});
  full.Initialize("flight", 0.0, Vector{{10.0, 0.0}});
  quiet.AdvanceTo(2.0);
  full.AdvanceTo(2.0);
  ExpectSamePoints(all.points, full.trajectory());
  EXPECT_LT(quiet.trajectory().size() * 10, all.points.size());  // jumps only, against ~2000 steps
}

TEST(SimulatorTest, SameInputsSameBits) {
  const std::string a = BallRunCsv(), b = BallRunCsv();
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("t_s,mode,kind,x0,x1\n"), std::string::npos);
  EXPECT_NE(a.find("t_s,kind,name,from,to,pre_state,post_state\n"), std::string::npos);
  EXPECT_NE(a.find(",jump,bounce,flight,flight,"), std::string::npos);
}

}  // namespace
}  // namespace heliguard::automaton
