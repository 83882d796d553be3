// The maneuvering helicopter's avoid set online: straight, it holds eq. 7's K_h; turning, a
// state it calls clear stays clear against the helicopter's worst turns when the ownship
// follows its heading; its files, its refusals, and a query that allocates nothing.
//
// The tables here are coarse (cell 0.5 r_min = 10 m, intruders up to 30 m/s, ownship up to
// 10 m/s) so that they solve in about a second; the resolution allowance is 1.5 cells, 15 m.
#include <heliguard/reach/avoid_set.h>
#include <heliguard/reach/guarded_set.h>
#include <heliguard/reach/maneuvering_set.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "support/allocation_counter.h"
#include "support/maneuvering_tables.h"

namespace {

namespace hr = heliguard::reach;

hr::ManeuveringSetParams Coarse() { return heliguard::test::CoarseManeuveringParams(); }

std::shared_ptr<const hr::ManeuveringAvoidSet> Straight() {
  static const auto set = [] {
    hr::ManeuveringSetParams p = Coarse();
    p.turn_rate = 0.0;
    p.along_track_acceleration = 0.0;
    p.covered_age = 0.0;
    return hr::ManeuveringAvoidSet::Compute(p);
  }();
  return set;
}

std::shared_ptr<const hr::ManeuveringAvoidSet> Turning() {
  static const auto set = hr::ManeuveringAvoidSet::Compute(Coarse());
  return set;
}

Eigen::Vector2d Unit(double heading) { return {std::cos(heading), std::sin(heading)}; }

// A straight, steady intruder with a fresh report: wherever eq. 7 says the state is inside
// K_h, the set's margin is not positive (it holds K_h); where eq. 7 puts the state more than
// 50 m outside, the margin is positive (the set is not everything). 50 m: the table's speed
// spread (+- 5 m/s over the 2 s horizon, 10 m), the 15 m allowance, two cells of numerical
// error (20 m), and 5 m to spare.
TEST(ManeuveringSetTest, StraightItHoldsEq7AndNotMuchMore) {
  const hr::AvoidSet eq7(14.0, 20.0);
  const auto set = Straight();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), speed(6.0, 33.0),
      own_speed(0.0, 10.0), offset(-120.0, 120.0);
  int inside = 0, far = 0;
  for (int n = 0; n < 20000; ++n) {
    hr::ManeuveringQuery q;
    q.intruder_velocity = speed(rng) * Unit(angle(rng));
    q.own_velocity = own_speed(rng) * Unit(angle(rng));
    q.position = {offset(rng), offset(rng)};
    const hr::ManeuveringMargin m = set->Evaluate(q);
    ASSERT_TRUE(m.covered);
    const hr::RelativeState s{q.position, q.own_velocity - q.intruder_velocity};
    if (eq7.Contains(s)) {
      ++inside;
      EXPECT_LE(m.margin, 0.0) << "eq. 7 inside at position " << q.position.transpose() << ", relative velocity "
                               << s.velocity.transpose();
    } else if (eq7.SignedDistance(s) > 50.0 && q.position.norm() < 100.0) {
      ++far;
      EXPECT_GT(m.margin, 0.0) << "50 m outside eq. 7 at " << q.position.transpose();
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(far, 2000);
}

// The intruder flies one of its worst strategies from the time of its report on: full turn
// either way, or toward the ownship, at full along-track acceleration either way; its report
// is `age` s old and dead reckoned. The ownship keeps its velocity for the reaction time, then
// accelerates at a_max along the set's heading, recomputed every 10 ms from the intruder's true
// state, or along eq. 6's, fixed at the start as the safety controller flies it. From every
// start the set calls clear (margin in (0, 10] m), the range stays above r_min. Exact
// constant-acceleration steps; 0.5 m for the heading's 10 ms hold.
TEST(ManeuveringSetTest, ClearStatesStayClearAgainstTurnsWithEitherHeading) {
  const auto set = Turning();
  const hr::AvoidSet eq7(14.0, 20.0);
  const hr::ManeuveringSetParams& p = set->params();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), speed(8.0, 30.0),
      own_speed(0.0, 10.0), along(0.0, 120.0), across(-60.0, 60.0), age(0.0, 2.5);
  int starts = 0;
  double closest = INFINITY;
  for (int n = 0; n < 40000 && starts < 120; ++n) {
    const double heading0 = angle(rng), v0 = speed(rng), a = age(rng);
    const Eigen::Vector2d e = Unit(heading0), lateral(-e.y(), e.x());
    const Eigen::Vector2d own_velocity = own_speed(rng) * Unit(angle(rng));
    // The ownship mostly ahead of where the intruder is dead reckoned to.
    hr::ManeuveringQuery q;
    q.position = along(rng) * e + across(rng) * lateral;
    q.own_velocity = own_velocity;
    q.intruder_velocity = v0 * e;
    q.age = a;
    q.reaction_time = 0.3;
    const hr::ManeuveringMargin m = set->Evaluate(q);
    if (!m.covered || !(m.margin > 0.0 && m.margin <= 10.0)) continue;
    ++starts;
    for (int strategy = 0; strategy < 12; ++strategy) {
      // The last six fly eq. 6's heading, fixed when the maneuver starts, as the safety
      // controller does.
      const bool eq6 = strategy >= 6;
      // The intruder's true state since its report: it was at -v0 e a from its estimate.
      Eigen::Vector2d heli = -v0 * a * e, own = q.position;
      double psi = heading0, v = v0;
      Eigen::Vector2d own_v = own_velocity;
      const double turn_sign = strategy % 3 == 0 ? 1.0 : strategy % 3 == 1 ? -1.0 : 0.0;
      const double accel = strategy % 6 < 3 ? p.along_track_acceleration : -p.along_track_acceleration;
      bool started = false;
      const double dt = 0.01;
      double heading = 0.0, min_range = INFINITY;

      for (double t = -a; t < q.reaction_time + p.horizon; t += dt) {
        // Toward the ownship: turn to put it ahead.
        const Eigen::Vector2d to_own = own - heli;
        const double toward = Unit(psi).x() * to_own.y() - Unit(psi).y() * to_own.x() > 0.0 ? 1.0 : -1.0;
        const double omega = p.turn_rate * (turn_sign != 0.0 ? turn_sign : toward);
        Eigen::Vector2d u = Eigen::Vector2d::Zero();
        if (t >= q.reaction_time) {
          hr::ManeuveringQuery now;
          now.position = own - heli;
          now.own_velocity = own_v;
          now.intruder_velocity = v * Unit(psi);
          if (eq6) {
            if (!started) heading = eq7.OptimalHeading({now.position, own_v - now.intruder_velocity});
          } else {
            const hr::ManeuveringMargin h = set->Evaluate(now, true);
            if (h.covered && std::isfinite(h.heading)) heading = h.heading;
          }
          started = true;
          u = 14.0 * Unit(heading);
        }
        if (t >= 0.0) {
          own += own_v * dt + 0.5 * u * dt * dt;
          own_v += u * dt;
        }
        heli += v * Unit(psi) * dt;  // 10 ms of a turn at 8 deg/s: 0.1 mm off the arc
        psi += omega * dt;
        v = std::max(v + accel * dt, 0.0);
        if (t >= 0.0) min_range = std::min(min_range, (own - heli).norm());
      }
      closest = std::min(closest, min_range);
      EXPECT_GE(min_range, 20.0 - 0.5) << "start " << n << ", strategy " << strategy << ", age " << a
                                        << (eq6 ? ", eq. 6's heading" : ", the set's heading");
    }
  }
  EXPECT_GE(starts, 100);
  // The starts are near the boundary, not all far: what is left is the 15 m allowance and the
  // speed spread (+- 9.6 m/s about the table's speed) the strategies' +- 1.03 m/s^2 do not use.
  EXPECT_LT(closest, 50.0);
}

// The report's age: wherever the intruder can truly be after turning and changing speed for
// `age` s since its report (steady turns of 0, 1/4, 3/4 and all of the bound either way, the
// last three between and on the sampled headings; full acceleration either way or
// none), the margin from the old report, dead reckoned, is at most the margin a fresh report of
// that true state gives.
TEST(ManeuveringSetTest, AnOldReportCoversWhereTheIntruderCanHaveGone) {
  const auto set = Turning();
  const hr::ManeuveringSetParams& p = set->params();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), speed(8.0, 28.0),
      own_speed(0.0, 10.0), along(-20.0, 120.0), across(-60.0, 60.0), age(0.0, 2.5);
  int compared = 0;
  for (int n = 0; n < 3000; ++n) {
    const double heading0 = angle(rng), v0 = speed(rng), a = age(rng);
    const Eigen::Vector2d e = Unit(heading0), lateral(-e.y(), e.x());
    hr::ManeuveringQuery old;
    old.position = along(rng) * e + across(rng) * lateral;  // from the dead-reckoned estimate
    old.own_velocity = own_speed(rng) * Unit(angle(rng));
    old.intruder_velocity = v0 * e;
    old.age = a;
    const hr::ManeuveringMargin m_old = set->Evaluate(old);
    if (!(m_old.margin < 60.0)) continue;
    const Eigen::Vector2d estimate = Eigen::Vector2d::Zero(), reported = estimate - v0 * a * e;
    for (double turn : {-1.0, -0.75, -0.25, 0.0, 0.25, 0.75, 1.0}) {
      for (double accel : {-1.0, 0.0, 1.0}) {
        Eigen::Vector2d heli = reported;
        double psi = heading0, v = v0;
        const int steps = 250;
        const double dt = a / steps;
        for (int k = 0; k < steps; ++k) {
          heli += v * Unit(psi) * dt;
          psi += turn * p.turn_rate * dt;
          v += accel * p.along_track_acceleration * dt;
        }
        // Compared on one table: at another speed step the fresh query reads a table for other
        // speeds, whose set is larger or smaller for that reason alone.
        if (std::lround(v / p.speed_step) != std::lround(v0 / p.speed_step)) continue;
        hr::ManeuveringQuery fresh = old;
        fresh.position = old.position + estimate - heli;  // the ownship has not moved
        fresh.intruder_velocity = v * Unit(psi);
        fresh.age = 0.0;
        const hr::ManeuveringMargin m_fresh = set->Evaluate(fresh);
        ASSERT_TRUE(m_fresh.covered);
        ++compared;
        EXPECT_LE(m_old.margin, m_fresh.margin + 0.5) << "age " << a << ", turn " << turn << ", accel " << accel;
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

// The heading: straight, the tube's feedback is eq. 6's heading on K_h's approach side (the
// two branches above the circle), 5 m either side of it, away from the cusp (|x| < 5 m, where
// eq. 6 flips from one branch's heading to the other's and either is optimal). On these coarse
// tables (10 m cells) the median difference was 7.4 deg, the 90th percentile 19.9 deg, the
// largest 37.8 deg (at the circle's edge, where the branch ends).
TEST(ManeuveringSetTest, StraightItsHeadingIsEq6sOnTheBoundary) {
  const hr::AvoidSet eq7(14.0, 20.0);
  const auto set = Straight();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), speed(8.0, 30.0),
      own_speed(0.0, 10.0), offset(-100.0, 100.0);
  std::vector<double> errors;
  for (int n = 0; n < 200000 && errors.size() < 400; ++n) {
    hr::ManeuveringQuery q;
    q.intruder_velocity = speed(rng) * Unit(angle(rng));
    q.own_velocity = own_speed(rng) * Unit(angle(rng));
    q.position = {offset(rng), offset(rng)};
    const hr::RelativeState s{q.position, q.own_velocity - q.intruder_velocity};
    if (std::abs(eq7.SignedDistance(s)) > 5.0) continue;
    const Eigen::Vector2d p = hr::GuardedSet::ToEncounter(s);
    if (p.y() <= 0.0) continue;
    const hr::ManeuveringMargin m = set->Evaluate(q, true);
    if (std::abs(p.x()) < 5.0) continue;  // the cusp, where eq. 6 flips between its branches
    ASSERT_TRUE(std::isfinite(m.heading)) << "no heading on the boundary at " << p.transpose();
    const double d = std::remainder(m.heading - eq7.OptimalHeading(s), 2.0 * std::numbers::pi);
    errors.push_back(std::abs(d) * 180.0 / std::numbers::pi);
  }
  ASSERT_EQ(errors.size(), 400u);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 10.0);
  EXPECT_LT(errors[errors.size() * 9 / 10], 25.0);
}

TEST(ManeuveringSetTest, MarginShrinksWithAgeAndReactionTime) {
  const auto set = Turning();
  hr::ManeuveringQuery q;
  q.position = {90.0, 10.0};
  q.intruder_velocity = {25.0, 0.0};
  q.own_velocity = {0.0, 5.0};
  double last = INFINITY;
  for (double age : {0.0, 0.5, 1.0, 2.0, 3.0}) {
    q.age = age;
    const double m = set->Evaluate(q).margin;
    EXPECT_LT(m, last);
    last = m;
  }
  q.age = 0.0;
  const double fresh = set->Evaluate(q).margin;
  q.reaction_time = 1.0;
  EXPECT_LT(set->Evaluate(q).margin, fresh);
  q.inflation = 5.0;
  q.reaction_time = 0.0;
  EXPECT_DOUBLE_EQ(set->Evaluate(q).margin, fresh - 5.0);
}

TEST(ManeuveringSetTest, OutsideItsTablesItSaysSo) {
  const auto set = Turning();
  hr::ManeuveringQuery q;
  q.position = {50.0, 0.0};
  q.intruder_velocity = {36.0, 0.0};  // above 30 + 5
  EXPECT_FALSE(set->Evaluate(q).covered);
  EXPECT_TRUE(std::isnan(set->Evaluate(q).margin));
  q.intruder_velocity = {NAN, 0.0};
  EXPECT_FALSE(set->Evaluate(q).covered);
  EXPECT_EQ(set->Extent(NAN, 0.0, 0.0, 0.0), INFINITY);
  q.intruder_velocity = {30.0, 0.0};
  q.own_velocity = {10.5, 0.0};
  EXPECT_FALSE(set->Evaluate(q).covered);
  q.own_velocity = {9.5, 0.0};
  EXPECT_TRUE(set->Evaluate(q).covered);
  // Far from the intruder: clear, and no heading to follow.
  q.position = {-2000.0, 3000.0};
  const hr::ManeuveringMargin far = set->Evaluate(q, true);
  EXPECT_GT(far.margin, 1000.0);
  EXPECT_TRUE(std::isnan(far.heading));
}

TEST(ManeuveringSetTest, EvaluateAllocatesNothing) {
  const auto set = Turning();
  hr::ManeuveringQuery q;
  q.position = {60.0, 5.0};
  q.intruder_velocity = {20.0, 3.0};
  q.own_velocity = {-2.0, 4.0};
  q.age = 1.2;
  q.reaction_time = 0.4;
  double sum = 0.0;
  const std::size_t before = heliguard::testing::AllocationCount();
  for (int i = 0; i < 100; ++i) {
    const hr::ManeuveringMargin m = set->Evaluate(q, i % 2 == 0);
    sum += m.margin;
  }
  EXPECT_EQ(heliguard::testing::AllocationCount(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(ManeuveringSetTest, FilesRoundTripAndAreCheckedAgainstTheParameters) {
  const auto set = Straight();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "heliguard_maneuvering_tables";
  std::filesystem::remove_all(dir);
  set->Save(dir);
  const auto loaded = hr::ManeuveringAvoidSet::Load(dir, set->params());
  ASSERT_EQ(loaded->tables().size(), set->tables().size());
  for (std::size_t k = 0; k < set->tables().size(); ++k) {
    EXPECT_EQ(loaded->tables()[k].values(), set->tables()[k].values());
  }
  hr::ManeuveringSetParams other = set->params();
  other.turn_rate = 0.1;
  try {
    hr::ManeuveringAvoidSet::Load(dir, other);
    ADD_FAILURE() << "tables for another turn rate were accepted";
  } catch (const heliguard::reach::hj::ValueFunctionError& e) {
    EXPECT_NE(std::string(e.what()).find("maneuvering_01.hjv: a table for other parameters"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(dir / "maneuvering_02.hjv");
  EXPECT_THROW(hr::ManeuveringAvoidSet::Load(dir, set->params()), heliguard::reach::hj::ValueFunctionError);
  std::filesystem::remove_all(dir);
}

TEST(ManeuveringSetTest, BadParametersAreRefusedByName) {
  auto refused = [](hr::ManeuveringSetParams p, const std::string& field) {
    try {
      p.Validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  hr::ManeuveringSetParams p;
  p.speed_step = 9.0;  // under 2 a_h (T + age) + ... : the slowest table's interval reaches 0
  refused(p, "speed_step");
  p = {};
  p.heading_samples = 1;
  refused(p, "heading_samples");
  p = {};
  p.turn_rate = -0.1;
  refused(p, "turn_rate");
  p = {};
  p.horizon = 0.0;
  refused(p, "horizon");
  p = {};
  p.resolution_allowance = NAN;
  refused(p, "resolution_allowance");
}

}  // namespace
