// The avoid set of a helicopter that turns and changes speed, for online use: a family of
// Hamilton-Jacobi tubes (hj::ManeuveringIntruder), one per intruder speed, and the margin of a
// relative state against them with the report's age, the reaction time and the position
// uncertainty covered on top. The tables are nondimensional inside; everything here is SI.
#pragma once

#include <heliguard/reach/hj/value_function.h>

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <vector>

namespace heliguard::reach {

namespace hj {
struct ManeuveringTubeOptions;
}

/// What the maneuvering set covers, SI units. Defaults: the paper's Fig. 6 quadrotor (a_max
/// 14 m/s^2, r_min 20 m) and bounds read from the MIT LL rotorcraft model (docs/reachability.md):
/// turn rate 8 deg/s (the model's largest, above its 99th percentile of 7.4 deg/s), along-track
/// acceleration 1.03 m/s^2 (its largest).
struct ManeuveringSetParams {
  double max_acceleration = 14.0;  ///< the ownship's a_max, m/s^2, > 0
  double min_separation = 20.0;    ///< r_min, m, > 0
  double turn_rate = 0.13962634015954636;  ///< the intruder's |omega| bound, rad/s, >= 0 (8 deg/s)
  double along_track_acceleration = 1.03;  ///< the intruder's |dV/dt| bound, m/s^2, >= 0
  /// How long the intruder may maneuver against the ownship, s, > 0: the tubes' horizon. 2 s
  /// holds the straight intruder's K_h at the paper's a_max (its maneuvers last under 1.7 s).
  double horizon = 2.0;
  /// The tracks' age (time since the estimate was true, plus the reaction time) the speed
  /// spread of every table covers, s, >= 0; an older track gets the rest as a margin.
  double covered_age = 2.5;
  /// Tables at intruder speeds speed_step, 2 speed_step, ... up to max_speed (rounded up), m/s.
  /// Each covers its speed give or take half a step plus what the along-track acceleration adds
  /// over horizon + covered_age, which must stay below the step.
  double speed_step = 10.0;
  double max_speed = 90.0;       ///< m/s, > 0: faster intruders are not covered (Evaluate)
  double max_own_speed = 40.0;   ///< the ownship's ground speed the tables cover, m/s, > 0
  double cell = 0.25;            ///< the tables' relative-position spacing, in r_min, > 0
  double velocity_cell = 0.5;    ///< their ownship-velocity spacing, in sqrt(a_max r_min), > 0
  /// m, >= 0, taken off every margin for the tables' numerical error: 1.5 cells (at 0.25 r_min,
  /// the zero-turn tube was measured within 1.03 cells of eq. 7).
  double resolution_allowance = 7.5;
  /// Headings sampled across the heading the intruder can have turned to since its estimate,
  /// >= 2; the margin allows for the headings between two samples.
  int heading_samples = 5;
  int threads = 1;  ///< solver threads, >= 1

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// One intruder against the ownship, SI, north-east.
struct ManeuveringQuery {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< ownship minus the intruder's estimate now, m
  Eigen::Vector2d own_velocity = Eigen::Vector2d::Zero();       ///< m/s
  Eigen::Vector2d intruder_velocity = Eigen::Vector2d::Zero();  ///< its estimate, m/s
  /// s since the intruder's estimate was true (the report's time of applicability, dead
  /// reckoned since at constant velocity), >= 0.
  double age = 0.0;
  /// s the ownship keeps its velocity before the maneuver starts (the WCERT), >= 0.
  double reaction_time = 0.0;
  double inflation = 0.0;  ///< m, the relative position's uncertainty radius (GPS), >= 0
};

/// What Evaluate finds.
struct ManeuveringMargin {
  /// Whether the tables hold the query: the intruder at most max_speed plus half a step, the
  /// ownship at most max_own_speed. Otherwise margin and heading are NaN.
  bool covered = false;
  /// m: positive when the ownship, keeping its velocity for the reaction time and maneuvering
  /// at a_max from then on, stays r_min clear of the intruder through the horizon whatever
  /// the intruder does within its bounds (since its estimate was true); <= 0: maneuver now.
  double margin = 0.0;
  /// The optimal acceleration heading of the tube's 2 s game, rad from north toward east: its
  /// gradient with respect to the ownship's velocity at the worst heading sample. NaN where the
  /// gradient vanishes (far from every tube) or was not asked for. The safety controller does
  /// not fly it (eq. 6 resolves the encounter; this may only delay it: docs/reachability.md).
  double heading = 0.0;
};

/// A family of maneuvering tubes for one a_max and r_min. Immutable once built; Evaluate
/// allocates nothing and is safe from any number of threads.
class ManeuveringAvoidSet {
 public:
  /// Solves the tables. Throws std::invalid_argument for invalid parameters, std::logic_error
  /// if a table's box turns out too small for its tube (a bug in the box's bound).
  static std::shared_ptr<const ManeuveringAvoidSet> Compute(const ManeuveringSetParams& params);
  /// Writes one file per table into `directory` (created if needed), as hj::ValueFunction::Save.
  void Save(const std::filesystem::path& directory) const;
  /// Reads what Save wrote for exactly these parameters. Throws hj::ValueFunctionError naming
  /// the file that is missing or malformed, or is for other parameters.
  static std::shared_ptr<const ManeuveringAvoidSet> Load(const std::filesystem::path& directory,
                                                         const ManeuveringSetParams& params);

  /// The margin of `query`, and with `heading` the optimal heading. Allocation-free.
  ManeuveringMargin Evaluate(const ManeuveringQuery& query, bool heading = false) const;

  /// A bound (m) on the range of every state whose margin is not positive, for an intruder at
  /// `intruder_speed` (m/s; infinite when the tables do not hold it), an ownship within
  /// max_own_speed, and the query's age, reaction time and inflation: an intruder farther than
  /// this cannot need a maneuver yet.
  double Extent(double intruder_speed, double age, double reaction_time, double inflation) const;

  const ManeuveringSetParams& params() const { return params_; }
  /// The tables, slowest first: table k is for intruder speed (k + 1) speed_step.
  const std::vector<hj::ValueFunction>& tables() const { return tables_; }
  /// Nondimensional units: lengths in r_min, speeds in sqrt(a_max r_min).
  double speed_unit() const { return speed_unit_; }
  /// The speed uncertainty (m/s) every table's spread covers besides its horizon's.
  double covered_speed() const;

 private:
  explicit ManeuveringAvoidSet(const ManeuveringSetParams& params);
  // The options that solve table k (0-based).
  hj::ManeuveringTubeOptions OptionsFor(int k) const;
  void Check(const hj::ValueFunction& table, int k) const;
  // What a query at intruder speed `speed` (m/s) and age (s, with the reaction time) adds to
  // the tube's distance: its table (>= tables_.size(): none holds it), the heading samples,
  // the dead-reckoning drift (m) and every allowance together (m, without the inflation).
  struct Allowance {
    int table = 0;
    bool slow = false;
    double half_range = 0.0, gap = 0.0;
    int samples = 1;
    double drift = 0.0, top_speed = 0.0, total = 0.0;
  };
  Allowance AllowanceFor(double speed, double age) const;

  ManeuveringSetParams params_;
  double speed_unit_ = 1.0, time_unit_ = 1.0;
  std::vector<hj::ValueFunction> tables_;
};

}  // namespace heliguard::reach
