// One runner for every program that flies the whole system: the encounter program, the
// campaign and the tests fly a Scenario through RunEncounter, with the user's modes if any.
#pragma once

#include <heliguard/safety/wcert_table.h>
#include <heliguard/sim/hybrid_controller.h>
#include <heliguard/sim/scenario.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace heliguard::sim {

/// When the mission is also flown alone, for the baseline flight time.
enum class Baseline {
  kNone,
  kAlways,         ///< the encounter program's: always
  kIfActivated,    ///< the campaign's: only when the safety mode was used (the delay is 0 otherwise)
};

/// How RunEncounter flies and measures.
struct RunOptions {
  Baseline baseline = Baseline::kAlways;
  /// 0: the trajectory is recorded step by step and the separation and the arrival are measured
  /// at every integration step (the plots' source). Above 0 (s): nothing is recorded per step;
  /// the run is sampled at this period instead (a campaign's 10 ms).
  double sample_period = 0.0;
  /// With sample_period > 0: end the run early once nothing can happen any more (see
  /// RunEncounter), and end a baseline at its arrival.
  bool stop_early = false;
  /// The user's modes (ControllerSetup), for every controller the run builds, the baseline's
  /// included: the same vehicle flies both.
  ControllerSetup setup{};
  /// false: the intruders fly, but the ownship hears none of their reports, so it never
  /// avoids them (the unmitigated flight, the risk ratio's reference).
  bool hear_traffic = true;
  /// With sample_period > 0, the built-in modes only, no observer and no glitching report
  /// (IntruderTruth::outliers): the lone legs (the baseline's flight, and the rest of a run that
  /// goes on to its arrival once the early stop's tests say nothing can happen any more) flown
  /// by LoneLeg, without the simulator's guards, records and dispatch, and without the safety
  /// logic's work on reports that nothing can use any more: the same steps and the same states,
  /// bit for bit, for less. false: all through the simulator (the reference a test compares
  /// with).
  bool lone_legs = true;

  /// Throws std::invalid_argument naming a field out of range.
  void Validate() const;
};

/// The rest of a run in "position" where nothing can happen any more, flown without the
/// simulator: a lone leg (RunOptions::lone_legs). Where no set can be entered (the baseline
/// hears no report; a campaign run's tail begins once the early stop's tests say no intruder
/// can reach a set any more) no guard fires: the conflict guard stays positive, and the others
/// leave "safety". And no input changes what the flow reads but the controller's tick: the
/// tracks check and the reports change the safety logic, the GPS fix and the exit check
/// discrete slots the flow does not read. So the flight is the built-in waypoint law at each
/// tick and the plant's flow between, stepped where Simulator::AdvanceTo steps it (from each
/// input's time, or the time asked for, to the next, with the same RK4 and the same snapping):
/// its states are the simulator's, bit for bit. What it leaves out: the guards, the records, the
/// dispatch, and the safety logic's work on the reports to come. Only for a run of the built-in
/// modes and transitions, where nothing can happen: it does not check that.
class LoneLeg {
 public:
  /// From `hc`'s run as it is now (in "position", RK4; else std::logic_error). `hc` must outlive
  /// the leg (its plant and wind are used, not copied); its run is left as it is.
  explicit LoneLeg(const HybridController& hc);
  /// Flies to `t_final` (s, not before time()), as HybridController::AdvanceTo would.
  void AdvanceTo(double t_final);
  const dynamics::QuadrotorState& x() const { return x_; }
  double time() const { return time_; }
  /// The time flown since the leg began, s.
  double flown() const { return time_ - start_; }

 private:
  static double Due(const automaton::Simulator::InputClock& c);

  const dynamics::QuadrotorPlant& plant_;
  const dynamics::WindModel* wind_;
  control::FlightController controller_;
  std::vector<automaton::Simulator::InputClock> clocks_;
  std::vector<double> scheduled_;
  std::size_t next_ = 0;  // the first of scheduled_ still to come
  std::size_t tick_ = 0;  // the controller's clock in clocks_
  double step_, time_, start_;
  dynamics::QuadrotorState x_;
  Eigen::Vector4d motors_;
  automaton::Rk4<dynamics::QuadrotorState> rk4_;
};

/// Flies `scenario` with the hybrid controller: each guarded set's reaction time from its WCERT
/// table when it names one (ApplyWcertTable), else its own; the safety logic's wind bound is
/// Scenario::wind_bound. Measures the smallest horizontal
/// separation to any intruder while its motion is known, the first arrival at the waypoint
/// (Arrived), the activations (a re-target closes one and opens the next) and, per `options`,
/// the baseline flight time. `observer`, if given, follows the encounter's flight (not the
/// baseline's): its points, jumps, telemetry, log lines and activations, as they happen (the
/// encounter program's output files are written so). `keep`, if given, receives the
/// controller at the end of the run.
///
/// With `stop_early` the run ends before the scenario's end only when nothing can happen any
/// more: outside the safety mode the quadrotor stays on the straight line from where it is to
/// its waypoint (and hovers there) unless an activation takes it off, which needs an intruder
/// inside a guarded set. So it ends once, for the rest of the scenario, every intruder's known
/// motion (every 0.5 s) stays farther from that line than FarRange(), checked once a second
/// outside a maneuver; after an activation, only once the quadrotor has also arrived. While well
/// clear is kept, the run also goes on as long as an intruder can still come within
/// kWellClear's horizontal distance of that line (its loss is measured whole).
///
/// Or, sooner, once every intruder recedes (the receding test, for the closed form's sets and
/// the two built-in modes, without the maneuvering set or glitching reports): a guarded set
/// lies in {|x| <= r + rho, y >= -(r + rho)} of its encounter frame, so it holds no relative
/// position farther than sqrt(2) (r + rho) from the ray against the relative velocity. The run
/// ends when, at every remaining 0.5 s, the line to the waypoint stays clear of that ray's
/// wedge over every relative velocity the ownship (between its velocity, the waypoint
/// controller's target and rest) and the helicopter's estimate (its truth within 10 m/s, and
/// its turn over the track's lag) can give, by that distance plus the estimate's position
/// error; and no intruder can come nearer than it has been, nor within kNearMidAirCollision's
/// horizontal distance unless it has been.
EncounterResult RunEncounter(const Scenario& scenario, const RunOptions& options = {},
                             RunObserver* observer = nullptr, std::unique_ptr<HybridController>* keep = nullptr);

/// How far (m) an intruder must stay from the quadrotor's remaining leg for no guarded set of
/// the scenario to be reached: twice the largest extent a set can have at the worst closing
/// speed v (the avoid set's top, AvoidSetModel::Wcmmd, plus r across, lifted by v times the
/// reaction time, twice the latency and 1 s, plus the inflation and ten sigma of the link's
/// position error), plus 200 m.
double FarRange(const Scenario& scenario);

/// Reads the table `scenario` names (Scenario::wcert_table, not empty) into its safety
/// parameters (SafetyParams::wcert_table: every guarded set takes its reaction time from it),
/// with its widened and out-of-trim tables, and clears the names. Errors name the table's
/// file: one that cannot be read, or that is for
/// another maneuver, r_min or a_max (SafetyParams::Validate).
std::shared_ptr<const safety::WcertTable> ApplyWcertTable(Scenario& scenario);

}  // namespace heliguard::sim
