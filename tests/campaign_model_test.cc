// The MIT LL rotorcraft encounter model: the file parsed by label, its counts indexed as the
// model's own code does (checked against the file's own joint counts), sampled marginals
// against the counts, sampled tracks, and malformed files rejected with line and reason.
#include <heliguard/campaign/encounter_model.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <numeric>
#include <sstream>

namespace heliguard::campaign {
namespace {

const EncounterModel& Model() {
  static const EncounterModel m = EncounterModel::Load(HELIGUARD_MODEL_FILE);
  return m;
}

std::string FileText() {
  std::ifstream in(HELIGUARD_MODEL_FILE);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(EncounterModelTest, ParsesTheRotorcraftFileByLabel) {
  const BayesianNetwork& n = Model().initial();
  ASSERT_EQ(n.size(), 7);
  EXPECT_EQ(n.labels[2], "L");
  EXPECT_EQ(n.labels[6], "\\dot \\psi");
  EXPECT_EQ(n.bins, (std::vector<int>{5, 4, 4, 8, 5, 7, 7}));
  EXPECT_EQ(n.parents[3], (std::vector<int>{0, 1, 2}));  // v: G, A, L
  EXPECT_EQ(n.counts[6].size(), 7u * 5 * 4 * 4 * 8 * 5 * 7);
  const BayesianNetwork& t = Model().transition();
  ASSERT_EQ(t.size(), 10);
  EXPECT_TRUE(t.counts[4].empty());                          // "\dot v(t)": the current state
  EXPECT_EQ(t.parents[8], (std::vector<int>{1, 2, 4, 5, 6}));  // \dot h(t+1): A, L, and the rates at t
  EXPECT_EQ(Model().boundaries()[3].size(), 9u);
  EXPECT_TRUE(Model().boundaries()[0].empty());  // G is discrete
  EXPECT_NEAR(Model().resample_rates()[6], 0.128013, 1e-9);
}

// The network is fully connected in index order, so the counts of variable i summed over its
// own bins are the joint counts of its parents, which are variable i-1's counts: that holds
// only with the first parent varying fastest, as the model's code indexes them.
TEST(EncounterModelTest, ParentConfigurationsIndexAsTheModelDoes) {
  const BayesianNetwork& n = Model().initial();
  for (int i = 1; i < n.size(); ++i) {
    const std::vector<double>& c = n.counts[static_cast<std::size_t>(i)];
    const std::vector<double>& prev = n.counts[static_cast<std::size_t>(i - 1)];
    const int r = n.bins[static_cast<std::size_t>(i)];
    ASSERT_EQ(c.size() / static_cast<std::size_t>(r), prev.size()) << n.labels[static_cast<std::size_t>(i)];
    for (std::size_t config = 0; config < prev.size(); ++config) {
      // The parents' bins of this configuration, the first fastest ...
      std::vector<int> values(static_cast<std::size_t>(i));
      std::size_t rest = config;
      for (int p = 0; p < i; ++p) {
        values[static_cast<std::size_t>(p)] = static_cast<int>(rest % static_cast<std::size_t>(n.bins[static_cast<std::size_t>(p)]));
        rest /= static_cast<std::size_t>(n.bins[static_cast<std::size_t>(p)]);
      }
      // ... and where variable i-1's counts keep their joint count: its own bin, then its parents'.
      values.resize(static_cast<std::size_t>(n.size()));
      const std::size_t joint = static_cast<std::size_t>(n.Configuration(i - 1, values)) *
                                    static_cast<std::size_t>(n.bins[static_cast<std::size_t>(i - 1)]) +
                                static_cast<std::size_t>(values[static_cast<std::size_t>(i - 1)]);
      const double column = std::accumulate(c.begin() + static_cast<std::ptrdiff_t>(config * r),
                                            c.begin() + static_cast<std::ptrdiff_t>((config + 1) * r), 0.0);
      ASSERT_EQ(static_cast<std::size_t>(n.Configuration(i, values)), config);
      ASSERT_EQ(column, prev[joint]) << n.labels[static_cast<std::size_t>(i)] << " configuration " << config;
    }
  }
}

// 40,000 initial samples: the frequency of each altitude-layer and airspeed bin is within 5
// binomial standard deviations of its probability in the file (the counts summed over their
// parents' configurations). Seeded, so the check is deterministic; 5 sigma because it is one
// of 12 comparisons, each a sum of many independent draws.
TEST(EncounterModelTest, SampledMarginalsMatchTheCounts) {
  const BayesianNetwork& n = Model().initial();
  dynamics::GaussianNoise rng(2026);
  constexpr int kSamples = 40000;
  std::vector<std::vector<int>> seen(7);
  for (int i = 0; i < 7; ++i) seen[static_cast<std::size_t>(i)].assign(static_cast<std::size_t>(n.bins[static_cast<std::size_t>(i)]), 0);
  for (int s = 0; s < kSamples; ++s) {
    std::vector<int> bins(7);
    for (int i : n.order) bins[static_cast<std::size_t>(i)] = n.Sample(i, bins, rng);
    for (int i = 0; i < 7; ++i) ++seen[static_cast<std::size_t>(i)][static_cast<std::size_t>(bins[static_cast<std::size_t>(i)])];
  }
  for (int i : {2, 3}) {  // L and v
    const std::vector<double>& c = n.counts[static_cast<std::size_t>(i)];
    const int r = n.bins[static_cast<std::size_t>(i)];
    const double total = std::accumulate(c.begin(), c.end(), 0.0);
    for (int k = 0; k < r; ++k) {
      double count = 0.0;
      for (std::size_t at = static_cast<std::size_t>(k); at < c.size(); at += static_cast<std::size_t>(r)) count += c[at];
      const double p = count / total;
      const double f = static_cast<double>(seen[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)]) / kSamples;
      EXPECT_NEAR(f, p, 5.0 * std::sqrt(p * (1.0 - p) / kSamples) + 1e-12) << n.labels[static_cast<std::size_t>(i)] << " bin " << k;
    }
  }
}

// An angle wrapped to (-pi, pi].
double Wrap(double angle) {
  const double r = std::remainder(angle, 2.0 * std::numbers::pi);  // in [-pi, pi]
  return r <= -std::numbers::pi ? r + 2.0 * std::numbers::pi : r;
}

// The rates recorded with a track are the rates it flies. The sampler integrates with explicit
// Euler over 1 s steps (as the model's sample2track): from sample k to k + 1 it flies at the
// speed and heading of sample k, and the heading, altitude and speed of sample k + 1 are those
// of sample k plus turn_rate_dps[k], vertical_rate_fpm[k] and acceleration_kts[k] times 1 s.
// So the course read from the positions alone is the recorded heading, and it turns between
// steps by exactly the recorded turn rate times the step. Euler leaves no truncation error in
// these relations; only double rounding does. Each sample is the previous one plus an increment,
// rounded once (half an ulp of the largest magnitude M in the series), and the test's difference
// of two samples is rounded once more: at most ulp(M) <= 2 eps M together, with the increment's
// own rounding (eps times a smaller number) on top, so a difference is within 4 eps M; we allow
// 8 eps M. A position step of length v with each component off by E gives a course off by at
// most sqrt(2) E / v, plus the rounding of the angles themselves (8 eps of their magnitude).
TEST(EncounterModelTest, SampledTracksTurnClimbAndChangeSpeed) {
  constexpr double kKnot = 1852.0 / 3600.0, kFoot = 0.3048, kDeg = std::numbers::pi / 180.0, kStep = 1.0;
  constexpr double kRounding = 8.0 * std::numeric_limits<double>::epsilon();
  const auto largest = [](const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
  };
  dynamics::GaussianNoise rng(7);
  int turning = 0, climbing = 0, accelerating = 0;
  for (int s = 0; s < 200; ++s) {
    SCOPED_TRACE("track " + std::to_string(s));
    const SampledTrack t = Model().SampleTrack(60.0, rng, 165.0);
    const std::size_t n = t.north_m.size();
    ASSERT_EQ(n, 61u);
    for (const auto* v : {&t.east_m, &t.up_m, &t.speed_mps, &t.heading_rad, &t.turn_rate_dps, &t.vertical_rate_fpm,
                          &t.acceleration_kts}) {
      ASSERT_EQ(v->size(), n);
    }
    const double position_error = kRounding * std::max(largest(t.north_m), largest(t.east_m));
    const double heading_error = kRounding * std::max(largest(t.heading_rad), std::numbers::pi);
    const double up_error = kRounding * largest(t.up_m), speed_error = kRounding * largest(t.speed_mps);
    // The course of the step from sample k to k + 1, from the positions alone.
    const auto course = [&t](std::size_t k) {
      return std::atan2(t.east_m[k + 1] - t.east_m[k], t.north_m[k + 1] - t.north_m[k]);
    };
    bool turns = false, climbs = false, accelerates = false;
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_GT(t.speed_mps[k], 0.0);
      EXPECT_LT(t.speed_mps[k], 165.0 * 1852.0 / 3600.0);
      EXPECT_LE(std::abs(t.turn_rate_dps[k]), 8.0);  // the outer turn-rate boundaries
      turns |= t.turn_rate_dps[k] != 0.0;
      climbs |= t.vertical_rate_fpm[k] != 0.0;
      accelerates |= t.acceleration_kts[k] != 0.0;
      if (k + 1 < n) {  // the step flown from sample k: at the speed and heading of sample k
        const double step = std::hypot(t.north_m[k + 1] - t.north_m[k], t.east_m[k + 1] - t.east_m[k]);
        EXPECT_NEAR(step, t.speed_mps[k] * kStep, 2.0 * position_error);
        EXPECT_NEAR(Wrap(course(k) - t.heading_rad[k]), 0.0, 2.0 * position_error / (t.speed_mps[k] * kStep) + heading_error)
            << "k " << k;
      }
      if (k == 0) continue;
      const double turn = t.turn_rate_dps[k - 1] * kDeg * kStep;
      EXPECT_NEAR(Wrap(t.heading_rad[k] - t.heading_rad[k - 1] - turn), 0.0, heading_error) << "k " << k;
      if (k + 1 < n) {  // the course flown turns by the same angle
        const double course_error = 2.0 * position_error / (t.speed_mps[k - 1] * kStep) +
                                    2.0 * position_error / (t.speed_mps[k] * kStep) + 2.0 * heading_error;
        EXPECT_NEAR(Wrap(course(k) - course(k - 1) - turn), 0.0, course_error) << "k " << k;
      }
      EXPECT_NEAR(t.up_m[k] - t.up_m[k - 1], t.vertical_rate_fpm[k - 1] / 60.0 * kFoot * kStep, up_error) << "k " << k;
      EXPECT_NEAR(t.speed_mps[k] - t.speed_mps[k - 1], t.acceleration_kts[k - 1] * kKnot * kStep, speed_error) << "k " << k;
    }
    turning += turns;
    climbing += climbs;
    accelerating += accelerates;
  }
  // Rotorcraft break the constant-velocity assumption: a good share of them turn within a
  // minute (the model's turn-rate bin around zero, +-1.5 deg/s, means "no turn" and gives 0).
  EXPECT_GT(turning, 40);
  EXPECT_GT(climbing, 50);
  EXPECT_GT(accelerating, 50);
  // The same seed, the same track.
  dynamics::GaussianNoise a(99), b(99);
  EXPECT_EQ(Model().SampleTrack(30.0, a).east_m, Model().SampleTrack(30.0, b).east_m);
}

void ExpectError(const std::string& text, const std::string& expected) {
  try {
    EncounterModel::Parse(text, "bad.txt");
    ADD_FAILURE() << "accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(EncounterModelTest, MalformedFilesNameTheLineAndTheReason) {
  const std::string good = FileText();
  ExpectError(Replace(good, "# resample_rates", "# resample_rate"), "bad.txt:40: unknown section 'resample_rate'");
  ExpectError(Replace(good, "0 1 1 1 1 1 1 \n", "0 1 1 1 1 1 \n"), "bad.txt:4: G_initial row has 6 entries, expected 7");
  ExpectError(Replace(good, "5 4 4 8 5 7 7 \n", "5 4 4 8 5 7 x \n"), "bad.txt:12: r_initial: 'x' is not a finite number");
  ExpectError(Replace(good, "37663495 ", ""), "bad.txt:13: N_initial has 183144 counts, the network needs");
  ExpectError(Replace(good, "50 500 1200 3000 5000", "50 500 1200 3000"), "bad.txt:35: variable 'L' has 4 bins, so 5 boundaries, not 4");
  ExpectError(Replace(good, "50 500 1200 3000 5000", "50 500 400 3000 5000"), "bad.txt:35: boundaries must increase");
  ExpectError(Replace(good, "# boundaries", "# nothing"), "unknown section 'nothing'");
  ExpectError(good.substr(0, good.find("# resample_rates")), "missing section 'resample_rates'");
  ExpectError(Replace(good, "\"L\"", "\"Layer\""), "bad.txt:16: transition variable 3 is 'L', expected the initial network's 'Layer'");
  ExpectError(Replace(Replace(good, "\"L\"", "\"Layer\""), "\"L\"", "\"Layer\""), "the initial network has no 'L' variable");
  ExpectError(Replace(good, "0 0 0 0 0 0 0 \n# r_initial", "1 0 0 0 0 0 0 \n# r_initial"), "G_initial has a cycle");
  ExpectError(Replace(good, "37663495", "-37663495"), "negative count");
  ExpectError("", "missing section 'labels_initial'");
  ExpectError("1 2 3\n", "bad.txt:1: data before the first '# section' line");
  EXPECT_THROW(EncounterModel::Load("no/such/model.txt"), ModelError);
}

}  // namespace
}  // namespace heliguard::campaign
