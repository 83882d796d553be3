// The hybrid controller of the paper's Fig. 2 on the automaton engine: position mode flies the
// waypoint, safety mode flies the optimal avoidance, with ADS-B reports as discrete inputs.
#pragma once

#include <heliguard/automaton/simulator.h>
#include <heliguard/control/flight_controller.h>
#include <heliguard/dynamics/adsb_link.h>
#include <heliguard/dynamics/quadrotor_plant.h>
#include <heliguard/dynamics/random.h>
#include <heliguard/dynamics/wind.h>
#include <heliguard/safety/safety_controller.h>

#include <any>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace heliguard::sim {

/// Parameters of the hybrid controller and its simulation.
struct HybridParams {
  dynamics::QuadrotorParams quad;
  control::FlightControllerParams control;  ///< 500 Hz by default, zero-order hold
  safety::SafetyParams safety;
  double step = 1e-3;             ///< RK4 step, s, > 0, dividing the controller period
  double gps_rate = 5.0;          ///< ownship GPS fixes used by the safety logic, Hz, > 0
  double gps_sigma = 5.0;         ///< their horizontal error, m, >= 0
  /// The error's correlation time, s, >= 0: 0, a new independent error each fix (white); above
  /// 0, a first-order Gauss-Markov process of standard deviation gps_sigma (GNSS errors from the
  /// atmosphere and multipath drift over tens of seconds: the ownship is "about 5 m off" for a
  /// whole encounter rather than jumping 5 m five times a second).
  double gps_correlation_time = 0.0;
  double track_check_period = 0.5;  ///< how often stale tracks are dropped, s, > 0
  double telemetry_period = 0.02;   ///< commanded attitude and thrust log, s, > 0
  std::uint64_t seed = 1;          ///< GPS noise
  /// A trajectory point per integration step (RunEncounter's separation source without a sample
  /// period, and the plots'); off, only jumps and the reports' arrivals are recorded and the
  /// caller samples the state itself (a campaign).
  bool record_steps = true;

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// The cruise speed the hybrid controller flies with `params`, m/s: the waypoint controller's,
/// capped by the envelope protection (safety::SafetyParams::CruiseCap, infinite without it).
/// Whatever else flies the same vehicle (a simulated autopilot, the live service's exit check)
/// takes it from here.
double FlownCruise(const HybridParams& params);

/// One sample of the commanded attitude and thrust (for the Fig. 6b plots).
struct TelemetrySample {
  double time = 0.0;  ///< s
  automaton::ModeId mode = 0;
  Eigen::Vector3d attitude_command = Eigen::Vector3d::Zero();  ///< roll, pitch, yaw, rad
  double thrust = 0.0;  ///< applied U1, N
};

/// A safety activation, with the guarded set that was entered, in world coordinates (N, E).
struct ActivationRecord {
  double time = 0.0;          ///< s
  std::uint32_t intruder = 0;  ///< ICAO address
  double heading = 0.0;       ///< theta*, rad from north: the heading flown
  /// Eq. 6's heading at the estimated state; the same as `heading` unless the drag-limited
  /// prediction replaced it (SafetyParams::drag_limited_heading).
  double closed_form_heading = 0.0;
  bool heading_replaced = false;
  double range = 0.0;         ///< m
  std::vector<Eigen::Vector2d> guarded_set;  ///< outer ring, m
  /// The relative speed (m/s) the set of the intruder avoided was built for, rounded up to
  /// SafetyParams::speed_quantum ...
  double set_speed = 0.0;
  /// ... from the estimate at its last build or confirmation (SafetyController::confirmed_speed), m/s.
  double confirmed_speed = 0.0;
  /// How far below that set's upper boundary (encounter frame) the activation came, m: about 0
  /// when the guard crossed it continuously, more when a discrete update (a report, a GPS fix, a
  /// rebuilt set) put the ownship inside at once; 0 beside the set.
  double depth = 0.0;
  /// The relative state the controller estimated at activation (GPS fix and true velocity of
  /// the ownship, less the track's), m and m/s.
  reach::RelativeState relative;
  /// The early-reaction time that set was built with (the WCERT table's, or the fixed one), s.
  double reaction_time = 0.0;
  /// The ownship's GPS fix then (m NE), and its error (fix less true position, m NE): what the
  /// simulation knows and the vehicle does not, to tell the noise's share of an outcome
  /// (campaign::Fly).
  Eigen::Vector2d own_fix = Eigen::Vector2d::Zero();
  Eigen::Vector2d fix_error = Eigen::Vector2d::Zero();
  Eigen::Vector2d own_velocity = Eigen::Vector2d::Zero();  ///< its true velocity then, m/s NE
  /// The inflation of that set, m.
  double inflation = 0.0;
};

/// A line of the controller's log (activations, returns, dropped tracks).
struct LogEntry {
  double time = 0.0;  ///< s
  std::string text;
};

/// What a hybrid controller reports as it flies, beside the simulator's points and jumps
/// (automaton::SimulatorObserver): the commanded attitude and thrust every telemetry_period, its
/// log lines (activations, returns, dropped tracks) and each activation. For output files, a
/// telemetry link, a live display; RunRecorder keeps them. Called on the simulating thread;
/// every method does nothing unless overridden.
class RunObserver : public automaton::SimulatorObserver {
 public:
  virtual void OnTelemetry(const TelemetrySample& /*sample*/) {}
  virtual void OnLog(const LogEntry& /*entry*/) {}
  virtual void OnActivation(const ActivationRecord& /*record*/) {}
};

/// A RunObserver that keeps the telemetry and the log lines, in order.
class RunRecorder : public RunObserver {
 public:
  void OnTelemetry(const TelemetrySample& sample) override { telemetry.push_back(sample); }
  void OnLog(const LogEntry& entry) override { log.push_back(entry); }

  std::vector<TelemetrySample> telemetry;
  std::vector<LogEntry> log;
};

/// A slot of a user's typed data in a hybrid controller's run (HybridController::AddData): it
/// reads back as a T, and only as a T.
template <class T>
struct DataSlot {
  std::size_t index = 0;
};

/// Everything of a hybrid controller's run besides the plant's state and the numeric discrete
/// variables. The simulator holds it as the run's data (automaton::DiscreteState::data), so a
/// copy of the simulator is a copy of the whole run, and a reset that throws leaves it as it
/// was. Guards, resets, control laws and hooks read it with HybridController::Run(discrete).
struct HybridRun {
  control::FlightController controller;  ///< the flight controller: integrators, filters, output
  safety::SafetyController safety;       ///< tracks, guarded sets, the frozen set
  dynamics::GaussianNoise gps_noise;     ///< the GPS fixes' error
  std::vector<ActivationRecord> activations{};
  /// The ICAO address of the intruder the maneuver avoids; empty outside a maneuver (or when a
  /// user's transition into "safety" found no track).
  std::optional<std::uint32_t> avoided{};
  long ticks = 0;            ///< controller ticks so far
  automaton::ModeId mode = 0;  ///< the mode of the last controller tick
  long reports_rejected = 0;  ///< reports inconsistent with their track (safety::ReportOutcome::kRejected)
  long track_restarts = 0;    ///< tracks restarted from two reports that agree (kRestarted)
  long velocity_flags = 0;    ///< times a track's reported velocity was found at odds with its positions
  bool gps_started = false;  ///< the first fix draws the error from its stationary distribution
  std::vector<std::uint32_t> dropped{};  ///< the track check's scratch
  std::vector<std::uint32_t> outside{};  ///< the track check's scratch: sets built outside the WCERT grid
  control::PredictedReturn prediction{};  ///< the exit check's scratch
  std::vector<std::any> user_data{};     ///< the user's typed slots (AddData), by DataSlot
  /// Where the run's log lines, telemetry and activations go: the observers of the controller
  /// that owns the simulator (HybridController::Clone() points a copy at its own).
  const std::vector<RunObserver*>* observers = nullptr;

  /// A user's slot (HybridController::AddData); std::bad_any_cast if the slot is another type's.
  template <class T>
  T& operator[](DataSlot<T> slot) { return std::any_cast<T&>(user_data.at(slot.index)); }
  template <class T>
  const T& operator[](DataSlot<T> slot) const { return std::any_cast<const T&>(user_data.at(slot.index)); }
};

class HybridController;
/// Adds a user's modes, transitions, discrete slots and typed data to a controller before it
/// starts (HybridController::AddMode, AddTransition, AddDiscrete, AddData); the encounter runner calls it for
/// every controller it builds. The closures it adds are shared by the controller's Clone()s:
/// they must not refer to the controller (read the run with HybridController::Run(discrete),
/// and copy what they need of the controller, its mission_waypoint() say, by value).
using ControllerSetup = std::function<void(HybridController&)>;

/// Position and safety modes share one flow, the 6-DOF plant with the held motor speeds; what
/// differs is the control law the 500 Hz controller update applies in each:
///   position: the DSC waypoint controller;
///   safety:   full acceleration a_max along the heading theta* fixed at activation (Pontryagin:
///             a constant direction), through eq. 9 to roll and pitch, altitude held (the thrust
///             saturates at full when drag demands it). With SafetyParams::compensate_drag it
///             also cancels the drag of the air velocity (ManeuverForceFor: the ground velocity's,
///             plus the wind drag the waypoint controller had learned at activation, kWindDrag)
///             through the exact tilt inverse; the waypoint controller resumes with that estimate.
/// Transitions: "conflict" (position -> safety) when the smallest guarded-set margin over all
/// intruders reaches zero (SafetyController::Margin, with the ownship's GPS fix and its true
/// velocity); the most urgent intruder gives theta* (eq. 6's, or with
/// SafetyParams::drag_limited_heading the heading safety::ChooseHeading puts in its place), and
/// its range at activation is kept.
/// "clear" (safety -> position) when the ownship is past the closest approach to that intruder
/// (relative position . relative velocity > 0) and its range exceeds the range at activation
/// (the paper's rule, with the first condition added: with 5 m GPS noise a fix can jump the
/// range above its activation value right after activation), and it is outside every guarded
/// set (else "position" would be entered inside one); the waypoint controller then restarts
/// bumplessly. With SafetyParams::checked_exit (heliguard's configuration), "clear" also waits for the exit
/// check, run with every GPS fix while the rest of its guard holds: the return the waypoint
/// controller would fly from there (control::PredictReturn) keeps return_margin clear of every
/// guarded set (SafetyController::ReturnMargin); its margin is kept in kReturnMargin, so the
/// maneuver ends at a fix.
///
/// "retarget" (safety -> safety) when another intruder's set is reached during a maneuver: the
/// most urgent intruder then gives a new theta*.
///
/// Users may add modes (with their own control law, entry and exit hooks and discrete slots) and
/// transitions before Start(), without touching this class: see AddMode(). The conflict guard
/// is a level (Witness::level): "position" entered inside a guarded set, by any transition,
/// starts the maneuver at once. Every transition into "safety", a user's included, sets the
/// maneuver up as "conflict" does (theta*, range, altitude held, the wind drag learned, the
/// record in activations() and the log); every transition out of it ends the maneuver (the
/// avoided set is no longer frozen); every transition into "position" from another mode
/// restarts the waypoint controller bumplessly, with the wind drag it had learned (out of
/// "safety": as "clear" does).
///
/// The controller is a description: its automaton declares the modes, the transitions and the
/// three periodic inputs (the track check, the GPS fix, the 500 Hz flight controller), and it
/// keeps nothing that changes during a run. The run is the simulator's: the plant's state, the
/// discrete variables, and the HybridRun in its data; reports are scheduled inputs of the run.
class HybridController {
 public:
  /// Indices of the discrete variables.
  static constexpr Eigen::Index kMotors = 0;       // 4 held motor speeds, rad/s
  static constexpr Eigen::Index kHeading = 4;      // theta* of the maneuver, rad
  static constexpr Eigen::Index kRange = 5;        // range at activation, m
  static constexpr Eigen::Index kAltitude = 6;     // altitude held in safety mode, m (NED z)
  static constexpr Eigen::Index kGpsError = 7;     // 2: the current GPS fix error, m
  static constexpr Eigen::Index kWindDrag = 9;     // 2: the wind drag the waypoint controller had learned at activation, m/s^2 NE
  static constexpr Eigen::Index kReturnMargin = 11;  // the exit check's last margin, m (-1: not checked)
  static constexpr Eigen::Index kDiscreteSize = 12;  // the user's slots (AddDiscrete) follow

  /// A mode's control law: at each controller tick it writes the held motor speeds into
  /// discrete[kMotors..kMotors+3] (SetMotors() helps), with the run's flight controller.
  using ControlLaw = std::function<void(double t, const dynamics::QuadrotorState& x,
                                        control::FlightController& controller,
                                        automaton::DiscreteState& discrete)>;

  /// What a user mode does when it is entered and left, at the jump (after the transition's own
  /// reset): for example point the flight controller at a climb target and back at the mission
  /// (mission_waypoint()). Either may be empty.
  struct ModeHooks {
    ControlLaw on_enter{};
    ControlLaw on_exit{};
  };

  HybridController(const HybridParams& params, const Eigen::Vector3d& waypoint_ned,
                   std::shared_ptr<const dynamics::WindModel> wind = nullptr, ControllerSetup setup = {});
  ~HybridController();
  // Its observers are its own (Clone() makes a copy of the run).
  HybridController(const HybridController&) = delete;
  HybridController& operator=(const HybridController&) = delete;

  /// Adds a user mode (same plant flow) with its control law and hooks. Before Start().
  void AddMode(const std::string& name, ControlLaw law, ModeHooks hooks);
  void AddMode(const std::string& name, ControlLaw law) { AddMode(name, std::move(law), ModeHooks{}); }
  /// Adds a transition between any modes (names "position", "safety" or the user's). Before
  /// Start(). Its reset (empty: the identity) runs first, then what the class comment says of
  /// the modes it leaves and enters.
  void AddTransition(automaton::Transition transition);
  /// Reserves `size` discrete variables for a user's mode or transitions (a timer, a target
  /// altitude...), set to `initial` at Start(), and returns the index of the first; the
  /// simulator owns them like the others, so resets and updates change them. Before Start().
  Eigen::Index AddDiscrete(const std::string& name, Eigen::Index size = 1, double initial = 0.0);
  /// Reserves a slot of any copyable type in the run (a mode's own state: a counter, a plan, a
  /// filter), set to `initial` at Start(), copied with the run; read and written as
  /// HybridController::Run(discrete)[slot]. Before Start().
  template <class T>
  DataSlot<T> AddData(const std::string& name, T initial) {
    return {AddUserData(name, std::any(std::move(initial)))};
  }
  /// The waypoint the controller was built for, m NED.
  const Eigen::Vector3d& mission_waypoint() const;

  /// Builds and validates the automaton and starts a run in position mode at `x0`, time `t0`:
  /// a fresh flight controller (at the mission waypoint), safety controller and GPS noise.
  void Start(const dynamics::QuadrotorState& x0, double t0 = 0.0);
  /// Delivers an ADS-B report at its time of receipt (after Start(), not in the past).
  void Deliver(const dynamics::AdsbReport& report);
  /// A copy of the run at this instant (after Start()): a copy of the simulator, which holds the
  /// whole run (HybridRun: the flight and safety controllers' state, the GPS noise generator,
  /// the activations; the reports still to come). The copy and this one then continue
  /// identically; they share the automaton, the user's modes included. The copy reports to no
  /// observer until it is given its own.
  std::unique_ptr<HybridController> Clone() const;
  void AdvanceTo(double t);
  /// Reports the run to `observer` (not owned: it must outlive the run or the controller) from
  /// now on, or from Start() when called before it. A Clone() reports to no observer.
  void AddObserver(RunObserver& observer);
  /// Makes room in the trajectory for a run up to time `t` (s), so that AdvanceTo(t) does not
  /// reallocate as it records (after Start()).
  void ReserveUntil(double t);

  /// The run (after Start()). Its functions refer to this controller's description and its data
  /// to this controller's observers: copy a run with Clone(), which keeps both, not by copying
  /// the simulator.
  const automaton::Simulator& simulator() const;
  /// The run (after Start()).
  const HybridRun& run() const { return Run(simulator().state().discrete); }
  const safety::SafetyController& safety() const { return run().safety; }
  const std::vector<ActivationRecord>& activations() const { return run().activations; }
  /// The parameters flown: those given, with the cruise capped when the envelope protection is
  /// on (safety::SafetyParams::CruiseCap).
  const HybridParams& params() const;
  /// The plant every mode flows, and the wind it flies in (null: still air).
  const dynamics::QuadrotorPlant& plant() const;
  const dynamics::WindModel* wind() const;
  dynamics::QuadrotorState state() const { return simulator().state().x; }
  /// The ICAO address of the intruder the maneuver avoids; empty outside a maneuver (or when a
  /// user's transition into "safety" found no track).
  std::optional<std::uint32_t> avoided() const { return run().avoided; }

  /// The run a discrete state holds: for a user's guards, resets and control laws.
  static HybridRun& Run(automaton::DiscreteState& discrete) { return discrete.Get<HybridRun>(); }
  static const HybridRun& Run(const automaton::DiscreteState& discrete) { return discrete.Get<HybridRun>(); }
  /// The ownship's horizontal GPS fix as the safety logic sees it, m.
  static Eigen::Vector2d OwnFix(const automaton::Vector& x, const automaton::Vector& discrete);

  static void SetMotors(const dynamics::MotorCommand& command, automaton::Vector& discrete);

 private:
  // The controller's description, built before Start() and then shared, const, by its clones
  // and by every function of its automaton (hybrid_controller.cc).
  std::size_t AddUserData(const std::string& name, std::any initial);

  struct System;
  explicit HybridController(std::shared_ptr<System> system) : system_(std::move(system)) {}
  std::shared_ptr<System> system_;
  std::unique_ptr<automaton::Simulator> sim_;
  std::vector<RunObserver*> observers_;
};

}  // namespace heliguard::sim
