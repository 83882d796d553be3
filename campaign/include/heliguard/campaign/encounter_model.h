// MIT Lincoln Laboratory uncorrelated encounter models: the parameter file (a dynamic Bayesian
// network) and sampled aircraft tracks from it.
#pragma once

#include <heliguard/dynamics/random.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace heliguard::campaign {

/// A parameter file that cannot be used: "<file>:<line>: <reason>".
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A discrete Bayesian network with its counts. Variable indices are 0-based; bins 0-based.
struct BayesianNetwork {
  std::vector<std::string> labels;        ///< without their quotes
  std::vector<std::vector<int>> parents;  ///< parents[j]: every i with G(i, j) = 1, ascending
  std::vector<int> bins;                  ///< r
  /// counts[j]: r_j x q_j counts, bin fastest (entry (k, c) at c * r_j + k), q_j the product of
  /// the parents' bins; empty for a variable the network does not sample.
  std::vector<std::vector<double>> counts;
  std::vector<int> order;  ///< a topological order of the variables

  int size() const { return static_cast<int>(labels.size()); }
  /// The index of `label`, or -1.
  int Find(std::string_view label) const;
  /// The parent configuration of variable j for the given bins of every variable: the first
  /// (lowest-index) parent varies fastest.
  long Configuration(int j, const std::vector<int>& values) const;
  /// Draws a bin of j given its parents' bins: categorical on the counts (no prior); a
  /// configuration never seen (all counts zero) draws uniformly (the model's MATLAB code adds a
  /// Dirichlet(1) prior in em_sample, or takes the first bin with none: a choice either way, for
  /// configurations the data never saw).
  int Sample(int j, const std::vector<int>& values, dynamics::GaussianNoise& rng) const;
};

/// One sampled aircraft: a state every second, from t = 0.
struct SampledTrack {
  std::vector<double> north_m, east_m, up_m;  ///< position; starts at (0, 0, altitude)
  std::vector<double> speed_mps;              ///< horizontal airspeed
  std::vector<double> heading_rad;            ///< from north; starts at 0
  std::vector<double> turn_rate_dps, vertical_rate_fpm, acceleration_kts;  ///< the rates flown
  int attempts = 1;  ///< samples drawn until one was accepted (see SampleTrack)
};

/// The model of the parameter file format of the MIT LL uncorrelated models (as
/// Airspace-Encounter-Models/em-model-manned-bayes reads it): sections labels_initial,
/// G_initial, r_initial, N_initial, the same four for the transition network, boundaries,
/// resample_rates, each headed by "# name". Variables are found by label: the initial network
/// must have "L" (altitude layer, ft), "v" (airspeed, kt), "\dot v" (kt/s), "\dot h" (ft/min)
/// and "\dot \psi" (deg/s); the transition network's first variables repeat the initial ones
/// ("\dot v(t)" for "\dot v"), and each "(t)" variable has a "(t+1)" one, which is sampled.
class EncounterModel {
 public:
  /// Throws ModelError naming the source, the line and the reason.
  static EncounterModel Parse(std::string_view text, const std::string& source);
  /// Reads and parses a file; throws ModelError if it cannot be read.
  static EncounterModel Load(const std::filesystem::path& path);

  const BayesianNetwork& initial() const { return initial_; }
  const BayesianNetwork& transition() const { return transition_; }
  /// Bin edges of each initial variable (r + 1 increasing values), empty for a discrete one.
  const std::vector<std::vector<double>>& boundaries() const { return boundaries_; }
  const std::vector<double>& resample_rates() const { return resample_rates_; }

  /// A continuous value in bin `bin` of initial variable `i`: 0 in a bin that straddles 0 (the
  /// model's "no change" bin of a rate), else uniform within the bin.
  double Dediscretize(int i, int bin, dynamics::GaussianNoise& rng) const;

  /// Samples `duration` s of flight (1 s steps), as the model's own sampler does: the initial
  /// network once, then each second the transition network for the rates (a bin that changes
  /// gets a new value in it; one that stays is redrawn within the bin with the variable's
  /// resample rate, else kept); speed, heading and altitude integrate the rates (explicit
  /// Euler, 1 s; the altitude is integrated but not checked against the ground, as the
  /// campaign flies helicopters at the quadrotor's altitude). A sample whose speed leaves
  /// (0, max_speed_kt) is redrawn whole (the model's
  /// sampler uses 300 kt; its repository keeps rotorcraft below 165 kt), at most 1000 times
  /// (then std::runtime_error). Deterministic in `rng`.
  SampledTrack SampleTrack(double duration, dynamics::GaussianNoise& rng, double max_speed_kt = 300.0) const;

 private:
  BayesianNetwork initial_, transition_;
  std::vector<std::vector<double>> boundaries_;
  std::vector<double> resample_rates_;
  int altitude_ = -1, speed_ = -1, acceleration_ = -1, vertical_ = -1, turn_ = -1;  // initial indices
  // Transition network: for each sampled "(t+1)" variable, its "(t)" variable and the
  // initial variable both stand for.
  struct Step {
    int next, current, initial;
  };
  std::vector<Step> steps_;
};

}  // namespace heliguard::campaign
