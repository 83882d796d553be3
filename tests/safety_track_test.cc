// Intruder tracks on real data: the innovation gate rejects glitches and counts them, a track
// that has gone wrong restarts from two reports that agree, reports that fit the filter's model
// are not rejected, and a reported velocity at odds with the positions flags the track.
#include <heliguard/safety/intruder_track.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "support/adsb_report.h"

namespace heliguard::safety {
namespace {

using test::Report;

// A helicopter at 60 m/s, reported once a second with the filter's own noise (5 m, 1 m/s): the
// reports fit the model (which allows more acceleration than there is), so none is rejected in
// 20,000 (at the 1e-6 rate of a consistent filter, the chance of any is 2 %; this seed has none).
TEST(IntruderTrackTest, ReportsThatFitTheModelAreUsed) {
  IntruderTrack track(TrackParams{}, 0xA00001);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> position(0.0, 5.0), velocity(0.0, 1.0);
  const Eigen::Vector2d v(-60.0, 10.0);
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d truth = Eigen::Vector2d(5000.0, 0.0) + k * v;
    const Eigen::Vector2d p = truth + Eigen::Vector2d(position(rng), position(rng));
    ASSERT_EQ(track.Update(Report(k, p, v + Eigen::Vector2d(velocity(rng), velocity(rng)))), ReportOutcome::kUsed)
        << "report " << k;
  }
  EXPECT_EQ(track.used(), 20000);
  EXPECT_EQ(track.rejected(), 0);
}

// One report in ten is off by 1 km (in a direction that turns from one glitch to the next): each
// is rejected and counted, never restarts the track, and the track stays on the aircraft.
TEST(IntruderTrackTest, PositionGlitchesAreRejectedAndCounted) {
  IntruderTrack track(TrackParams{}, 0xA00001);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> position(0.0, 5.0);
  const Eigen::Vector2d v(-70.0, 0.0);
  long glitches = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d truth = Eigen::Vector2d(8000.0, 300.0) + k * v;
    Eigen::Vector2d p = truth + Eigen::Vector2d(position(rng), position(rng));
    const bool glitch = k % 10 == 5;
    if (glitch) {
      const double a = 0.7 * k;
      p += 1000.0 * Eigen::Vector2d(std::cos(a), std::sin(a));
      ++glitches;
    }
    const ReportOutcome outcome = track.Update(Report(k, p, v));
    EXPECT_EQ(outcome, glitch ? ReportOutcome::kRejected : ReportOutcome::kUsed) << "report " << k;
    EXPECT_LT((track.PositionAt(k) - truth).norm(), 15.0) << "report " << k;
  }
  EXPECT_EQ(track.rejected(), glitches);
  EXPECT_EQ(track.restarts(), 0);
  EXPECT_EQ(track.used(), 200 - glitches);
  EXPECT_NEAR(track.velocity().x(), v.x(), 2.0);
}

// A helicopter that reverses at once (its reports are right; the constant-velocity track is
// not): the first report after the reversal is rejected, the second agrees with it and
// restarts the track on the new motion. Without the second, a glitch is a glitch.
TEST(IntruderTrackTest, ATrackThatWentWrongRestartsFromTwoReportsThatAgree) {
  IntruderTrack track(TrackParams{}, 0xA00001);
  Eigen::Vector2d p(3000.0, 0.0);
  for (int k = 0; k < 10; ++k) {
    ASSERT_EQ(track.Update(Report(k, p, {-50.0, 0.0})), ReportOutcome::kUsed);
    p.x() -= 50.0;
  }
  p.x() += 100.0;  // it turned back at t = 9 s: at t = 10 s it is 50 m further north, flying north
  const Eigen::Vector2d back(50.0, 0.0);
  EXPECT_EQ(track.Update(Report(10.0, p, back)), ReportOutcome::kRejected);
  EXPECT_EQ(track.Update(Report(11.0, p + back, back)), ReportOutcome::kRestarted);
  EXPECT_EQ(track.restarts(), 1);
  EXPECT_LT((track.velocity() - back).norm(), 1.0);
  EXPECT_LT((track.PositionAt(11.0) - (p + back)).norm(), 5.0);
  EXPECT_EQ(track.Update(Report(12.0, p + 2.0 * back, back)), ReportOutcome::kUsed);
  EXPECT_EQ(track.last_receipt(), 12.0);
}

// A transponder whose velocity field is wrong (it reports the aircraft 25 m/s faster than its
// positions move) is flagged once the window holds enough reports, and the flag clears when
// the reports agree again. Reports that fit the model, turning ones included, are not flagged.
TEST(IntruderTrackTest, AReportedVelocityAtOddsWithThePositionsIsFlagged) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> position(0.0, 5.0), velocity(0.0, 1.0);
  IntruderTrack track(TrackParams{}, 0xA00001);
  Eigen::Vector2d p(6000.0, 0.0);
  const Eigen::Vector2d v(-55.0, 0.0);
  int first_flag = -1;
  for (int k = 0; k < 40; ++k) {  // 2 Hz, as the link's reports
    const double t = 0.5 * k;
    const bool wrong = k >= 10 && k < 30;
    const Eigen::Vector2d said = wrong ? Eigen::Vector2d(v + Eigen::Vector2d(-25.0, 0.0)) : v;
    track.Update(Report(t, p + Eigen::Vector2d(position(rng), position(rng)), said));
    if (track.velocity_inconsistent() && first_flag < 0) first_flag = k;
    p += 0.5 * v;
  }
  ASSERT_GE(first_flag, 10);
  EXPECT_LE(first_flag, 18);  // within 4 s of the first wrong report (the 5 s window must see them)
  EXPECT_EQ(track.velocity_flags(), 1);
  EXPECT_FALSE(track.velocity_inconsistent());  // 5 s of agreeing reports since

  // 4 deg/s at 55 m/s (the recorded helicopter's turn, 3.8 m/s^2, more than the filter's white
  // acceleration of 1 m^2/s^3 expects) for 1,000 s: never flagged, never restarted, and few
  // reports (under 0.5 %) fall outside the gate, each followed by one that fits.
  IntruderTrack turning(TrackParams{}, 0xA00001);
  Eigen::Vector2d q(6000.0, 0.0);
  for (int k = 0; k < 2000; ++k) {
    const double heading = 0.5 * k * 4.0 * 3.141592653589793 / 180.0;
    const Eigen::Vector2d w = 55.0 * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    turning.Update(Report(0.5 * k, q + Eigen::Vector2d(position(rng), position(rng)),
                          w + Eigen::Vector2d(velocity(rng), velocity(rng))));
    q += 0.5 * w;
  }
  EXPECT_EQ(turning.velocity_flags(), 0);
  EXPECT_LE(turning.rejected(), 10);
  EXPECT_EQ(turning.restarts(), 0);
}

TEST(IntruderTrackTest, TheGateIsAParameter) {
  TrackParams open;
  open.innovation_gate = std::numeric_limits<double>::infinity();
  IntruderTrack track(open, 0xA00001);
  ASSERT_EQ(track.Update(Report(0.0, {1000.0, 0.0}, {-50.0, 0.0})), ReportOutcome::kUsed);
  EXPECT_EQ(track.Update(Report(1.0, {5000.0, 0.0}, {-50.0, 0.0})), ReportOutcome::kUsed);  // no gate: used
  TrackParams bad;
  bad.innovation_gate = 0.0;
  try {
    IntruderTrack t(bad, 1);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("innovation_gate"), std::string::npos) << e.what();
  }
  bad.innovation_gate = std::nan("");
  EXPECT_THROW(IntruderTrack(bad, 1), std::invalid_argument);
  TrackParams window;
  window.velocity_window = 0.0;
  EXPECT_THROW(IntruderTrack(window, 1), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::safety
