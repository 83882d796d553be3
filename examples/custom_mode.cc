// A user-defined mode plugged into a two-mode hybrid automaton, with a walk-through.
//
// A delivery drone flies along its track ("cruise"). When a traffic report arrives it switches
// to a mode written here, "hold", which brakes to a hover; when the traffic is clear it resumes.
// State: along-track position (m) and speed (m/s). Discrete variable 0: traffic flag.
#include <heliguard/automaton/simulator.h>

#include <cstdio>
#include <iostream>
#include <memory>

// [readme: mode]
namespace ha = heliguard::automaton;

// 1. A mode is a class: a name, a state size and a flow. It keeps nothing of the run: the
//    simulator owns time, state and discrete variables, and passes them in.
class HoldAndHover final : public ha::Mode {
 public:
  explicit HoldAndHover(double time_constant_s) : tau_(time_constant_s) {}
  std::string_view name() const override { return "hold"; }
  Eigen::Index state_size() const override { return 2; }
  void Flow(double, const ha::Vector& x, const ha::Vector&, ha::Vector& xdot) const override {
    xdot[0] = x[1];          // position changes with speed
    xdot[1] = -x[1] / tau_;  // speed decays to a hover
  }

 private:
  double tau_;
};
// [readme: mode]

int main() {
  // [readme: automaton]
  ha::HybridAutomaton automaton;
  // 2. Quick modes can be lambdas: cruise tracks 20 m/s with a 2 s time constant.
  automaton.AddMode(std::make_shared<ha::LambdaMode>(
      "cruise", 2, [](double, const ha::Vector& x, const ha::Vector&, ha::Vector& xdot) {
        xdot[0] = x[1];
        xdot[1] = (20.0 - x[1]) / 2.0;
      }));
  automaton.AddMode(std::make_shared<HoldAndHover>(0.5));

  // 3. Transitions own their guard, a witness function whose sign change is the event.
  auto traffic = [](double, const ha::Vector&, const ha::Vector& d) { return d[0] - 0.5; };
  automaton.AddTransition({.name = "traffic", .source = "cruise", .target = "hold",
                           .guard = {.function = traffic,
                                     .direction = ha::TriggerDirection::kNonPositiveToPositive}});
  automaton.AddTransition({.name = "clear", .source = "hold", .target = "cruise",
                           .guard = {.function = traffic,
                                     .direction = ha::TriggerDirection::kPositiveToNonPositive}});

  // 4. The simulator validates the automaton, then runs it. External events (here two traffic
  //    reports) change discrete variables at their time stamps and guards are re-evaluated.
  ha::Simulator sim(automaton);
  sim.Initialize("cruise", 0.0, ha::Vector{{0.0, 0.0}}, ha::Vector{{0.0}});
  sim.ScheduleEvent("helicopter reported", 12.0, [](double, const ha::Vector&, ha::Vector& d) { d[0] = 1.0; });
  sim.ScheduleEvent("helicopter gone", 20.0, [](double, const ha::Vector&, ha::Vector& d) { d[0] = 0.0; });
  sim.AdvanceTo(30.0);

  // 5. The event log: time, transition, modes, and the state before and after each jump.
  sim.WriteEventsCsv(std::cout);
  // [readme: automaton]
  std::printf("final: mode %s, position %.1f m, speed %.2f m/s after %ld jumps\n",
              std::string(automaton.mode(sim.state().mode).name()).c_str(), sim.state().x[0],
              sim.state().x[1], sim.state().jumps);
  return 0;
}
