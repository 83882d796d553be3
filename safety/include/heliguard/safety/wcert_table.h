// WCERT tables over (a_max, v, air speed): the data the safety logic reads its reaction time
// from, written as CSV plus JSON metadata, read back with every field checked, and looked up
// conservatively. wcert/compute_table.h computes them.
#pragma once


#include <filesystem>
#include <memory>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace heliguard::safety {

/// The four configurations of the paper's Figs. 4 and 5.
enum class WcertConfiguration {
  kKinematic,              ///< the relative kinematics the closed form assumes (WCERT must be 0)
  kRotationalInertia,      ///< 6-DOF quadrotor, no translational drag (ct = 0)
  kRotationalInertiaDrag,  ///< 6-DOF quadrotor with the paper's drag
  kRotationalInertiaDragDelay,  ///< same WCERT as with drag; the ADS-B delay adds to the WCMMD
};

/// The table's grid. Defaults: a_max 5..15 m/s^2 step 0.5, v 50..100 m/s step 2.5 (the paper's),
/// the ownship at rest (air speed 0 only).
struct WcertGrid {
  double a_min = 5.0, a_max = 15.0, a_step = 0.5;    ///< m/s^2
  double v_min = 50.0, v_max = 100.0, v_step = 2.5;  ///< m/s
  double s_min = 0.0, s_max = 0.0, s_step = 5.0;     ///< the ownship's air speed, m/s (s_min >= 0)
  int a_count() const;
  int v_count() const;
  int s_count() const;
  double a(int i) const { return a_min + i * a_step; }
  double v(int j) const { return v_min + j * v_step; }
  double s(int k) const { return s_min + k * s_step; }
  /// Throws std::invalid_argument naming the field (steps must divide the ranges).
  void Validate() const;
};

/// What a table gives any point (WcertTable::Bound).
struct WcertBound {
  double wcert = 0.0;    ///< s
  bool outside = false;  ///< v or the air speed was outside the grid: the value is the policy's
};

/// A table file that cannot be used: names the file and the reason.
class WcertTableError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

const char* ConfigurationName(WcertConfiguration c);
/// Parses "kinematic", "ri", "ri_drag", "ri_drag_delay"; throws std::invalid_argument.
WcertConfiguration ParseConfiguration(const std::string& name);

/// WCERT (s) on every grid node (a_max, v, air speed) for one configuration. The paper's table
/// (the defaults) is the head-on encounter, quadrotor at rest, maneuver from the boundary apex.
/// A flight-condition table also flies from cruise: each node is the largest WCERT over
/// `directions` air-velocity headings (evenly spaced, the first along the relative velocity)
/// and `boundary_points` boundary points (evenly spaced in th from 0 to th_c; 1: th_c alone).
class WcertTable {
 public:
  WcertConfiguration configuration = WcertConfiguration::kRotationalInertiaDrag;
  WcertGrid grid;
  double dt = 0.05;      ///< search step, s
  double delay = 0.0;    ///< ADS-B delay added to the WCMMD (kRotationalInertiaDragDelay), s
  double r_min = 20.0;   ///< m
  int directions = 1;       ///< air-velocity headings per node, >= 1
  int boundary_points = 1;  ///< boundary points per node, >= 1
  bool compensate_drag = false;  ///< the maneuver flown (SafetyParams::compensate_drag)
  double max_wcert = 5.0;        ///< the largest WCERT the search would have accepted, s
  /// 0: every start in level trim. Above 0 (m/s^2): each node is also the worst over starts
  /// accelerating at this magnitude against the air velocity, across it either way and along it
  /// (wcert::WcertCondition::acceleration; a start beyond the thrust's force is left out): the
  /// table a maneuver that starts out of trim takes (SafetyParams::out_of_trim_tables). Tables
  /// whose metadata has no such field were all computed in trim.
  double start_acceleration = 0.0;
  std::vector<double> wcert;  ///< a-major, then v, then air speed: wcert[(i * v_count + j) * s_count + k], s

  double At(int i, int j, int k = 0) const {
    return wcert[static_cast<std::size_t>((i * grid.v_count() + j) * grid.s_count() + k)];
  }
  /// Recomputed worst-case minimum maneuver distance, m: the closed form's (AvoidSet::Wcmmd:
  /// v sqrt(2 r / a), or r + v^2 / (2a) where braking is possible, v^2 <= 2 a r) plus
  /// v (WCERT + delay).
  double Wcmmd(int i, int j, int k = 0) const;
  /// Conservative lookup: the largest of the grid values around (a, v) over every air-speed
  /// node up to the one at or above `airspeed`, a bound on the ownship's air speed (the WCERT is
  /// not monotone in it). Outside the grid: std::out_of_range naming the value and the range.
  double Lookup(double a, double v, double airspeed = 0.0) const;
  /// The reaction time for any closing speed v and air-speed bound (a inside the grid, else
  /// std::out_of_range as Lookup): inside the grid, Lookup(). Outside it, the policy flown in
  /// flight, which never refuses: the point is brought onto the grid's edge, and for each axis
  /// it was beyond (v, air speed) the edge's value grows by the table's own outward rise there,
  /// Lookup at the edge less Lookup one step inward (when positive), per step beyond: a linear
  /// extension of the last step's trend; then by one search step (dt). The shipped table
  /// levels off in v beyond about 35 m/s (a column never rises by more than one search step
  /// there, and a search at 175 m/s stays within this bound: CampaignTest), so past v_max
  /// this is the edge's value plus dt; in air speed the rise is steep, and past s_max the
  /// extension is a policy without a proof: the envelope protection keeps the air speed
  /// inside. Not finite v or air speed: max_wcert. `outside` says the point was not in the grid.
  WcertBound Bound(double a, double v, double airspeed = 0.0) const;
  /// What the table's nodes are the worst of, in words (for its metadata and the programs).
  std::string Case() const;

  /// Writes the CSV (a_max_mps2, v_mps, airspeed_mps, wcert_s, wcmmd_m) and the JSON metadata (with the CSV's
  /// row count and FNV-1a checksum). The JSON names the CSV `csv_name` (default: the CSV path's
  /// file name), to be found beside it.
  void Write(const std::filesystem::path& csv, const std::filesystem::path& json,
             const std::string& csv_name = "") const;
  /// Reads a table from its JSON metadata file (the CSV named in it, beside it); rejects a
  /// missing field, a grid mismatch, a missing/extra/reordered row, a non-finite or negative
  /// value, or a CSV whose checksum differs (truncated or edited) with WcertTableError.
  static WcertTable Read(const std::filesystem::path& json);
};

/// The tables of a directory of tables, one per subdirectory (as campaign/data/wcert/widened
/// ships them): every subdirectory's .json files, sorted by path. Throws WcertTableError when
/// `dir` is not a directory or holds none.
std::vector<std::string> WcertTableFiles(const std::filesystem::path& dir);
/// Reads each of `files` (WcertTable::Read).
std::vector<std::shared_ptr<const WcertTable>> ReadWcertTables(const std::vector<std::string>& files);

}  // namespace heliguard::safety
