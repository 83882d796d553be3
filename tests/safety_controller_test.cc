// The safety controller's guarded-set upkeep (rebuilds put off while the intruder is far, kept
// during the maneuver that avoids it) and the ownship's correlated GPS error.
#include <heliguard/dynamics/random.h>
#include <heliguard/safety/safety_controller.h>
#include <heliguard/sim/hybrid_controller.h>

#include <gtest/gtest.h>

#include <cmath>

#include "support/adsb_report.h"

namespace heliguard::safety {
namespace {

using test::Report;

// A helicopter 3 km north, closing at 50 m/s on a hovering ownship: far beyond the set's reach
// (Extent(50) plus what 0.5 s of closing takes, the fix's jump and 50 m), so its set is put
// off; once it is near, Maintain() builds it, and the margin it reads is positive there (no
// guard crosses at the build). The eager overload builds at once.
TEST(SafetyControllerTest, AFarIntrudersSetIsBuiltWhenItComesNear) {
  SafetyParams p;
  SafetyController far(p);
  const Eigen::Vector2d own(0.0, 0.0), still(0.0, 0.0), heli_v(-50.0, 0.0);
  const PutOff put_off{own, 0.5, 30.0};
  far.OnReport(Report(0.0, {3000.0, 0.0}, heli_v), still, put_off);
  ASSERT_EQ(far.track_count(), 1u);
  EXPECT_EQ(far.guarded_set(0), nullptr);
  EXPECT_GT(far.Margin(0.0, own, still), 0.0);
  const double extent = far.Extent(50.0);
  EXPECT_GT(extent, 50.0 * std::sqrt(2.0 * 20.0 / 14.0));
  // Coasting (no report) to where the range is just inside the put-off threshold.
  const double threshold = extent + (50.0 + 20.0 * 0.5) * 0.5 + 30.0 + 50.0;
  const double t_near = (3000.0 - threshold + 1.0) / 50.0;
  far.Maintain(t_near - 1.0, still, put_off);
  EXPECT_EQ(far.guarded_set(0), nullptr);
  far.Maintain(t_near, still, put_off);
  ASSERT_NE(far.guarded_set(0), nullptr);
  EXPECT_GT(far.Margin(t_near, own, still), 0.0);

  SafetyController eager(p);
  eager.OnReport(Report(0.0, {3000.0, 0.0}, heli_v), still);
  EXPECT_NE(eager.guarded_set(0), nullptr);
}

// K_h and the early-reaction lift grow with the relative speed, so a set built for a speed below
// the true one is too small: the speed must be rounded up to the quantum, never down. Relative
// speeds that are not multiples of the quantum (2 m/s here, to make the rounding visible) get
// the next multiple above; an exact multiple keeps its value. The set built for the rounded speed
// contains the one for the exact speed: every vertex of the exact one, pulled 1 nm toward the
// origin (inside both), is inside it.
TEST(SafetyControllerTest, SetsAreBuiltForTheRelativeSpeedRoundedUp) {
  SafetyParams p;
  p.speed_quantum = 2.0;
  p.inflation = 0.0;
  for (const double v : {5.7, 12.25, 37.3, 50.01, 70.99, 98.3, 40.0}) {
    SafetyController s(p);
    const Eigen::Vector2d own_velocity(3.0, -4.0);  // 5 m/s, not along the closing direction
    const Eigen::Vector2d heli_velocity = own_velocity - Eigen::Vector2d(0.0, v);  // relative: v due east
    s.OnReport(Report(0.0, {0.0, 400.0}, heli_velocity), own_velocity);
    ASSERT_NE(s.guarded_set(0), nullptr);
    const double relative = (own_velocity - s.track(0).velocity()).norm();
    ASSERT_NEAR(relative, v, 1e-9);
    const double built = s.guarded_set(0)->speed();
    EXPECT_GE(built, relative) << "v " << v;
    EXPECT_LT(built, relative + 2.0) << "v " << v;
    EXPECT_EQ(std::remainder(built, 2.0), 0.0) << "v " << v << " built " << built;
    if (v == 40.0) {
      EXPECT_EQ(built, 40.0);
    }
    const reach::GuardedSet exact(s.avoid_set(), relative, p.EffectiveReactionTime(), 0.0);
    int outside = 0;
    for (const Eigen::Vector2d& q : exact.polygon().rings()[0]) {
      if (!s.guarded_set(0)->ContainsPoint(q - 1e-9 * q.normalized())) ++outside;
    }
    EXPECT_EQ(outside, 0) << "v " << v << ": the set for " << built << " m/s misses the exact set's vertices";
  }
}

// A table with an air-speed axis whose every node differs: a 5..15 by 5, v 50..100 by 25, air
// speed 0..20 by 10 m/s; the WCERT rises with the air speed.
std::shared_ptr<const WcertTable> GradedTable() {
  auto t = std::make_shared<WcertTable>();
  t->grid = {5.0, 15.0, 5.0, 50.0, 100.0, 25.0, 0.0, 20.0, 10.0};
  t->directions = 12;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) t->wcert.push_back(0.2 + 0.1 * i + 0.05 * j + 0.3 * k);
    }
  }
  return t;
}

// With a table, each intruder's set takes its reaction time at its own rounded relative speed
// and the ownship's air-speed bound (ground speed plus the wind bound) when it is built; a
// change of the air speed alone rebuilds it; outside the grid it flies the policy's and says so.
TEST(SafetyControllerTest, EachSetTakesItsReactionTimeFromTheTable) {
  SafetyParams p;
  p.wcert_table = GradedTable();
  p.wind_bound = 1.0;
  SafetyController s(p);
  const Eigen::Vector2d heli_v(-50.0, 0.0), own_v(4.0, 0.0);  // relative 54 m/s, air speed up to 5 m/s
  dynamics::AdsbReport slow = Report(0.0, {2000.0, 0.0}, heli_v);
  dynamics::AdsbReport fast = Report(0.0, {0.0, 2000.0}, {0.0, -80.0});  // relative sqrt(80^2 + 4^2) m/s
  fast.address = 0xA00002;
  EXPECT_FALSE(s.OnReport(slow, own_v).outside_envelope);
  s.OnReport(fast, own_v);
  ASSERT_EQ(s.track_count(), 2u);
  const WcertTable& t = *p.wcert_table;
  EXPECT_EQ(s.guarded_set(0)->speed(), 54.0);
  EXPECT_EQ(s.guarded_set(0)->reaction_time(), t.Lookup(14.0, 54.0, 5.0));
  EXPECT_EQ(s.guarded_set(1)->reaction_time(), t.Lookup(14.0, s.guarded_set(1)->speed(), 5.0));
  EXPECT_LT(s.guarded_set(0)->reaction_time(), s.guarded_set(1)->reaction_time());  // 50-75 against 75-100 m/s

  // The same 54 m/s of relative speed at 11 m/s of ground speed (air speed up to 12 m/s): the
  // set is rebuilt for the 20 m/s node.
  const double phi = std::acos((2500.0 + 54.0 * 54.0 - 121.0) / (2.0 * 50.0 * 54.0));
  const Eigen::Vector2d faster = heli_v + 54.0 * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  ASSERT_NEAR(faster.norm(), 11.0, 1e-9);
  const PutOff anywhere{Eigen::Vector2d::Constant(INFINITY), 0.5, 0.0};
  std::vector<std::uint32_t> outside;
  s.Maintain(0.1, faster, anywhere, &outside);
  EXPECT_EQ(s.guarded_set(0)->speed(), 54.0);
  EXPECT_EQ(s.guarded_set(0)->reaction_time(), t.Lookup(14.0, 54.0, 12.0));
  EXPECT_GT(s.guarded_set(0)->reaction_time(), t.Lookup(14.0, 54.0, 5.0));
  EXPECT_TRUE(outside.empty());
  EXPECT_EQ(s.outside_envelope_builds(), 0);

  // Beyond the table's 20 m/s of air speed: built by the out-of-grid policy, counted, reported.
  s.Maintain(0.2, Eigen::Vector2d(25.0, 0.0), anywhere, &outside);
  EXPECT_EQ(s.outside_envelope_builds(), 2);
  EXPECT_EQ(outside, (std::vector<std::uint32_t>{0xA00001, 0xA00002}));
  EXPECT_TRUE(s.outside_envelope(0));
  EXPECT_EQ(s.guarded_set(0)->reaction_time(), t.Bound(14.0, 75.0, 26.0).wcert);
  EXPECT_GT(s.guarded_set(0)->reaction_time(), t.Lookup(14.0, 75.0, 20.0));

  // The latency added in "add" mode comes on top of the table's.
  SafetyParams added = p;
  added.track.latency_mode = LatencyMode::kAddToReactionTime;
  SafetyController a(added);
  a.OnReport(slow, own_v);
  EXPECT_EQ(a.guarded_set(0)->reaction_time(), t.Lookup(14.0, 54.0, 5.0) + added.max_latency);
}

// A table for another maneuver, r_min or a_max range is refused when the parameters are checked.
TEST(SafetyControllerTest, ATableThatDoesNotFitIsRefused) {
  SafetyParams p;
  p.wcert_table = GradedTable();
  EXPECT_NO_THROW(p.Validate());
  p.compensate_drag = true;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p.compensate_drag = false;
  p.min_separation = 30.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p.min_separation = 20.0;
  p.max_acceleration = 16.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p.max_acceleration = 14.0;
  p.wind_bound = -1.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

// Parameters SafetyParams::Validate refuses with an error that contains `what`.
void ExpectRefused(const SafetyParams& q, const std::string& what) {
  try {
    q.Validate();
    ADD_FAILURE() << "accepted: " << what;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

// The graded table for another r_min, its values raised by `add` s.
std::shared_ptr<const WcertTable> GradedTableFor(double r_min, double add) {
  auto t = std::make_shared<WcertTable>(*GradedTable());
  t->r_min = r_min;
  for (double& w : t->wcert) w += add;
  return t;
}

// widen_separation: a set widened to r + rho takes its reaction time from the widened table of
// the smallest r_min at or above r + rho, is K_h at that separation (no disk offset), and the
// maneuver's heading is that set's; with no table covering r + rho the set is the disk offset,
// with the base table's reaction time, and its heading the r set's.
TEST(SafetyControllerTest, AWidenedSetTakesTheTableThatCoversItsSeparation) {
  SafetyParams p;
  p.wcert_table = GradedTable();
  p.widen_separation = true;
  p.inflation = 5.0;
  p.widened_wcert_tables = {GradedTableFor(40.0, 0.4), GradedTableFor(26.0, 0.1), GradedTableFor(30.0, 0.2)};
  p.Validate();
  const Eigen::Vector2d heli_v(-50.0, 0.0), own_v(4.0, 0.0);
  const dynamics::AdsbReport report = Report(0.0, {300.0, 0.0}, heli_v);
  SafetyController s(p);
  s.OnReport(report, own_v);
  const reach::GuardedSet& set = *s.guarded_set(0);
  ASSERT_NE(set.widened_model(), nullptr);
  EXPECT_EQ(set.widened_model()->min_separation(), 25.0);
  EXPECT_EQ(set.reaction_time(), p.widened_wcert_tables[1]->Lookup(14.0, 54.0, 4.0));  // r_min 26, not 30 or 40
  // A smaller r_min's table (here the base one) decides where it asks for more.
  SafetyParams dip = p;
  dip.widened_wcert_tables[1] = GradedTableFor(26.0, -0.1);
  EXPECT_EQ(dip.WidenedReactionTimeFor(54.0, 4.0, 5.0)->wcert, p.wcert_table->Lookup(14.0, 54.0, 4.0));
  EXPECT_EQ(set.inflation(), 5.0);
  // The decision's heading is eq. 6 at 25 m, here on the right branch of a state 8 m to the side.
  const Eigen::Vector2d own(90.0, 8.0);
  const safety::SafetyDecision d = s.Decide(0.0, own, own_v);
  const reach::RelativeState rel{own - Eigen::Vector2d(300.0, 0.0), own_v - heli_v};
  EXPECT_DOUBLE_EQ(d.heading, reach::AvoidSet(14.0, 25.0).OptimalHeading(rel));
  EXPECT_NE(d.heading, reach::AvoidSet(14.0, 20.0).OptimalHeading(rel));

  // No widened table reaches 20 + 25 m: the disk offset with the base table's reaction time.
  SafetyParams far = p;
  far.inflation = 25.0;
  SafetyController f(far);
  f.OnReport(report, own_v);
  EXPECT_EQ(f.guarded_set(0)->widened_model(), nullptr);
  EXPECT_EQ(f.guarded_set(0)->reaction_time(), p.wcert_table->Lookup(14.0, 54.0, 4.0));
  EXPECT_FALSE(far.WidenedReactionTimeFor(54.0, 4.0, 25.0).has_value());
  // Without any table, the fixed reaction time is the widened set's too.
  SafetyParams fixed;
  fixed.widen_separation = true;
  ASSERT_TRUE(fixed.WidenedReactionTimeFor(54.0, 4.0, 5.0).has_value());
  EXPECT_EQ(fixed.WidenedReactionTimeFor(54.0, 4.0, 5.0)->wcert, fixed.EffectiveReactionTime());
  // At or below the widened set's braking speed, sqrt(2 a_max (r + rho)) = sqrt(700) m/s here,
  // the set is the disk offset: eq. 6 brakes there, with no side to flip.
  EXPECT_FALSE(p.WidenedReactionTimeFor(26.0, 4.0, 5.0).has_value());
  EXPECT_TRUE(p.WidenedReactionTimeFor(27.0, 4.0, 5.0).has_value());
  const dynamics::AdsbReport slow = Report(0.0, {300.0, 0.0}, {-20.0, 0.0});  // 24 m/s of closing
  SafetyController b(p);
  b.OnReport(slow, own_v);
  EXPECT_EQ(b.guarded_set(0)->widened_model(), nullptr);
  SafetyParams off = p;
  off.widen_separation = false;
  EXPECT_FALSE(off.WidenedReactionTimeFor(54.0, 4.0, 5.0).has_value());

  // Tables that do not fit are refused, naming themselves.
  SafetyParams bad = p;
  bad.widened_wcert_tables.push_back(GradedTableFor(20.0, 0.0));
  ExpectRefused(bad, "widened_wcert_tables[3] is for r_min 20 m, not above");
  bad = p;
  bad.wcert_table.reset();
  ExpectRefused(bad, "widened_wcert_tables[0] needs wcert_table");
  bad = p;
  bad.widened_wcert_tables[2] = nullptr;
  ExpectRefused(bad, "widened_wcert_tables[2] is empty");
}

// The graded table for starts out of trim at `start` m/s^2, its values raised by `add` s.
std::shared_ptr<const WcertTable> OutOfTrimTable(double start, double add) {
  auto t = std::make_shared<WcertTable>(*GradedTableFor(20.0, add));
  t->start_acceleration = start;
  return t;
}

// out_of_trim_tables: a set built while the ownship accelerates takes the largest of the trim
// table and every out-of-trim table up to the smallest start acceleration at or above the
// ownship's; above them all the largest, counted as outside the envelope; a widened set adds
// the same excess to its own; the return's sets take the acceleration on the way back.
TEST(SafetyControllerTest, AStartOutOfTrimTakesTheTableOfItsAcceleration) {
  SafetyParams p;
  p.wcert_table = GradedTable();
  // Out of order, and the 2 m/s^2 table below the 1 m/s^2 one at every node (a dip).
  p.out_of_trim_tables = {OutOfTrimTable(4.0, 0.6), OutOfTrimTable(1.0, 0.2), OutOfTrimTable(2.0, 0.1)};
  p.Validate();
  const double trim = p.wcert_table->Lookup(14.0, 54.0, 4.0);
  EXPECT_EQ(p.ReactionTimeFor(54.0, 4.0).wcert, trim);
  EXPECT_EQ(p.ReactionTimeFor(54.0, 4.0, 0.0).wcert, trim);
  EXPECT_NEAR(p.OutOfTrimExcess(54.0, 4.0, 0.3).wcert, 0.2, 1e-12);  // the 1 m/s^2 table
  EXPECT_NEAR(p.OutOfTrimExcess(54.0, 4.0, 1.0).wcert, 0.2, 1e-12);
  EXPECT_NEAR(p.OutOfTrimExcess(54.0, 4.0, 1.5).wcert, 0.2, 1e-12);  // 2 m/s^2's dips: 1 m/s^2's decides
  EXPECT_NEAR(p.OutOfTrimExcess(54.0, 4.0, 2.5).wcert, 0.6, 1e-12);
  EXPECT_FALSE(p.OutOfTrimExcess(54.0, 4.0, 4.0).outside);
  EXPECT_NEAR(p.ReactionTimeFor(54.0, 4.0, 3.0).wcert, trim + 0.6, 1e-12);
  // Beyond the largest start acceleration, or not finite: the largest table's, counted.
  for (double beyond : {4.5, double(INFINITY), double(NAN)}) {
    const WcertBound b = p.ReactionTimeFor(54.0, 4.0, beyond);
    EXPECT_NEAR(b.wcert, trim + 0.6, 1e-12) << beyond;
    EXPECT_TRUE(b.outside) << beyond;
  }
  // A table below the trim table's adds nothing.
  SafetyParams low = p;
  low.out_of_trim_tables = {OutOfTrimTable(1.0, -0.1)};
  EXPECT_EQ(low.OutOfTrimExcess(54.0, 4.0, 0.5).wcert, 0.0);
  // Without out-of-trim tables every start is in trim.
  SafetyParams none = p;
  none.out_of_trim_tables.clear();
  EXPECT_EQ(none.ReactionTimeFor(54.0, 4.0, 10.0).wcert, trim);
  EXPECT_FALSE(none.ReactionTimeFor(54.0, 4.0, 10.0).outside);

  // A widened set adds the excess to its own table's.
  SafetyParams widened = p;
  widened.widen_separation = true;
  widened.widened_wcert_tables = {GradedTableFor(26.0, 0.1)};
  ASSERT_TRUE(widened.WidenedReactionTimeFor(54.0, 4.0, 5.0, 3.0).has_value());
  EXPECT_NEAR(widened.WidenedReactionTimeFor(54.0, 4.0, 5.0, 3.0)->wcert,
              widened.WidenedReactionTimeFor(54.0, 4.0, 5.0)->wcert + 0.6, 1e-12);

  // The controller: sets built after SetOwnAcceleration take it, and Maintain rebuilds them when
  // it changes; back in trim, the trim table's again.
  SafetyController s(p);
  const Eigen::Vector2d heli_v(-50.0, 0.0), own_v(4.0, 0.0);
  s.OnReport(Report(0.0, {2000.0, 0.0}, heli_v), own_v);
  EXPECT_EQ(s.guarded_set(0)->reaction_time(), trim);
  const PutOff anywhere{Eigen::Vector2d::Constant(INFINITY), 0.5, 0.0};
  s.SetOwnAcceleration(1.5);
  s.Maintain(0.1, own_v, anywhere);
  EXPECT_NEAR(s.guarded_set(0)->reaction_time(), trim + 0.2, 1e-12);
  EXPECT_EQ(s.outside_envelope_builds(), 0);
  s.SetOwnAcceleration(9.0);
  std::vector<std::uint32_t> outside;
  s.Maintain(0.2, own_v, anywhere, &outside);
  EXPECT_NEAR(s.guarded_set(0)->reaction_time(), trim + 0.6, 1e-12);
  EXPECT_EQ(outside, (std::vector<std::uint32_t>{0xA00001}));
  s.SetOwnAcceleration(0.0);
  s.Maintain(0.3, own_v, anywhere);
  EXPECT_EQ(s.guarded_set(0)->reaction_time(), trim);

  // The return's sets: a return that brakes at 3 m/s^2 for its first second is checked against
  // sets of the 4 m/s^2 table's reaction time, so it keeps less margin than without the
  // out-of-trim tables; one at a constant velocity the same (its settled sample is taken at
  // kSettledAcceleration, 0.5 m/s^2, whose table adds nothing here).
  SafetyParams r = p;
  r.out_of_trim_tables = {OutOfTrimTable(0.5, 0.0), OutOfTrimTable(4.0, 0.6)};
  SafetyController returning(r), in_trim(none);
  returning.OnReport(Report(0.0, {2000.0, 0.0}, heli_v), own_v);
  in_trim.OnReport(Report(0.0, {2000.0, 0.0}, heli_v), own_v);
  control::PredictedReturn braking, steady;
  for (int k = 0; k < 30; ++k) {
    const double t = 0.1 * k, tb = std::min(t, 1.0);
    const Eigen::Vector2d v(4.0 - 3.0 * tb, 0.0);
    braking.samples[static_cast<std::size_t>(k)] = {t, {1200.0 + 4.0 * tb - 1.5 * tb * tb + 1.0 * (t - tb), 0.0}, v};
    steady.samples[static_cast<std::size_t>(k)] = {t, {1200.0 + 4.0 * t, 0.0}, own_v};
  }
  braking.count = steady.count = 30;
  braking.settled = steady.settled = 20;
  EXPECT_LT(returning.ReturnMargin(0.3, braking), in_trim.ReturnMargin(0.3, braking) - 10.0);
  EXPECT_EQ(returning.ReturnMargin(0.3, steady), in_trim.ReturnMargin(0.3, steady));

  // Tables that do not fit are refused, naming themselves.
  SafetyParams bad = p;
  bad.out_of_trim_tables.push_back(GradedTableFor(20.0, 0.0));
  ExpectRefused(bad, "out_of_trim_tables[3] starts in trim");
  bad = p;
  bad.out_of_trim_tables[1] = GradedTableFor(26.0, 0.0);
  ExpectRefused(bad, "out_of_trim_tables[1] starts in trim");
  auto other = std::make_shared<WcertTable>(*OutOfTrimTable(1.0, 0.0));
  other->r_min = 26.0;
  bad.out_of_trim_tables[1] = other;
  ExpectRefused(bad, "out_of_trim_tables[1] is for r_min 26 m, not r_min 20 m");
  bad = p;
  bad.wcert_table.reset();
  ExpectRefused(bad, "out_of_trim_tables[0] needs wcert_table");
  bad = p;
  bad.out_of_trim_tables[2] = nullptr;
  ExpectRefused(bad, "out_of_trim_tables[2] is empty");
  auto narrow = std::make_shared<WcertTable>(*OutOfTrimTable(1.0, 0.0));
  narrow->grid.a_max = 10.0;
  bad = p;
  bad.out_of_trim_tables[0] = narrow;
  ExpectRefused(bad, "out_of_trim_tables[0] covers a_max [5, 10] m/s^2, not [14, 14]");
}

// The vertical screening: an intruder far above or below, level, is no threat (no margin, no
// decision); one near the ownship's heights, or whose vertical rate can bring it there within
// the horizon, is. A barometric altitude widens the threshold unless the ownship's barometer
// relates the two references.
TEST(SafetyControllerTest, TheVerticalScreeningKeepsOnlyWhatCanComeNear) {
  SafetyParams p;
  p.vertical.enabled = true;
  const Eigen::Vector2d own_v(20.0, 0.0);
  const PutOff near{Eigen::Vector2d::Zero(), 0.5, 0.0};  // the ownship at the origin
  // 200 m north, closing at 70 m/s (near enough for its set to be built): the horizon is
  // 200 / 70 + 10 = 12.9 s.
  auto screened = [&](double above, double climb, bool pressure, std::optional<double> offset = std::nullopt) {
    SafetyController s(p);
    s.SetOwnVertical({-100.0, -100.0, 0.0, offset});
    dynamics::AdsbReport r = Report(0.0, {200.0, 0.0}, {-50.0, 0.0});
    r.position_ned.z() = -100.0 - above;
    r.velocity_ned.z() = -climb;
    r.pressure_altitude = pressure;
    s.OnReport(r, own_v, near);
    const bool threat = s.threat(0);
    // The margin and the decision follow the flag.
    EXPECT_EQ(s.Margin(0.0, Eigen::Vector2d::Zero(), own_v) < 1e8, threat);
    EXPECT_EQ(s.Decide(0.0, Eigen::Vector2d::Zero(), own_v).intruder.has_value(), threat);
    return threat;
  };
  const double horizon = 200.0 / 70.0 + 10.0;
  EXPECT_TRUE(screened(10.0, 0.0, false));
  EXPECT_TRUE(screened(-70.0, 0.0, false));
  EXPECT_FALSE(screened(1000.0, 0.0, false));
  // Level, just beyond the threshold plus what 500 ft/min can close within the horizon.
  const double reach = 76.2 + 2.54 * horizon;
  EXPECT_FALSE(screened(reach + 1.0, 0.0, false));
  EXPECT_TRUE(screened(reach - 1.0, 0.0, false));
  // 300 m above, descending at 15 m/s (or 300 m below climbing at 15 m/s): it can be there.
  EXPECT_FALSE(screened(300.0, 0.0, false));
  EXPECT_TRUE(screened(300.0, -15.0, false));
  EXPECT_TRUE(screened(-300.0, 15.0, false));
  EXPECT_FALSE(screened(-300.0, -15.0, false));  // climbing away
  // Barometric: 300 m more of threshold without the ownship's barometer, none with it.
  EXPECT_TRUE(screened(300.0, 0.0, true));
  EXPECT_FALSE(screened(300.0, 0.0, true, 0.0));
  EXPECT_TRUE(screened(300.0, 0.0, true, -250.0));  // the barometer reads 250 m high: the intruder is lower
  EXPECT_FALSE(screened(800.0, 0.0, true));

  // Off, or without the ownship's heights: every intruder is a threat.
  SafetyController unknown(p);
  dynamics::AdsbReport high = Report(0.0, {600.0, 0.0}, {-50.0, 0.0});
  high.position_ned.z() = -2000.0;
  unknown.OnReport(high, own_v, near);
  EXPECT_TRUE(unknown.threat(0));
  p.vertical.enabled = false;
  SafetyController off(p);
  off.SetOwnVertical({-100.0, -100.0, 0.0, std::nullopt});
  off.OnReport(high, own_v, near);
  EXPECT_TRUE(off.threat(0));
}

// While frozen (a maneuver avoids it), the set stays for the speed it had, whatever the reports
// and checks say; unfrozen, the next check brings it to the current speed.
TEST(SafetyControllerTest, AFrozenSetWaitsForTheManeuversEnd) {
  SafetyController s{SafetyParams{}};
  const PutOff near{Eigen::Vector2d::Zero(), 0.5, 0.0};
  s.OnReport(Report(0.0, {200.0, 0.0}, {-50.0, 0.0}), {0.0, 0.0}, near);
  ASSERT_NE(s.guarded_set(0), nullptr);
  EXPECT_EQ(s.guarded_set(0)->speed(), 50.0);
  s.Freeze(0xA00001);
  s.OnReport(Report(0.5, {175.0, 0.0}, {-50.0, 0.0}), {10.0, 0.0}, near);  // 60 m/s now
  s.Maintain(0.6, {10.0, 0.0}, near);
  EXPECT_EQ(s.guarded_set(0)->speed(), 50.0);
  s.Unfreeze();
  s.Maintain(0.7, {10.0, 0.0}, near);
  EXPECT_EQ(s.guarded_set(0)->speed(), 60.0);
}

// The ownship's GPS error with a correlation time: a first-order Gauss-Markov process at the
// fix rate, of standard deviation gps_sigma. Hovering for 400 s at 5 Hz with tau = 1 s (2,000
// fixes, 400 correlation times, n (1 - phi) / (1 + phi) = 200 independent samples' worth): the
// lag-one correlation is exp(-0.2 s / 1 s) = 0.819 (its estimate's standard error is about
// sqrt((1 - phi^2) / n) = 0.013), the variance sigma^2 within 20 % (2 standard errors of a
// variance from 200 independent samples, sqrt(2 / 200) = 10 % each). White
// (tau = 0), the lag-one correlation is 0 within 4 / sqrt(2000) = 0.09.
TEST(SafetyControllerTest, TheGpsErrorIsGaussMarkovWithItsSigma) {
  for (double tau : {1.0, 0.0}) {
    sim::HybridParams p;
    p.gps_sigma = 3.0;
    p.gps_correlation_time = tau;
    p.seed = 7;
    p.record_steps = false;
    sim::HybridController hc(p, {0.0, 0.0, -50.0});
    hc.Start(dynamics::RestState({0.0, 0.0, -50.0}));
    std::vector<double> e;
    for (int k = 1; k <= 2000; ++k) {
      hc.AdvanceTo(0.2 * k + 0.1);  // between fixes: the error of fix k
      e.push_back(hc.simulator().state().discrete[sim::HybridController::kGpsError]);
    }
    double mean = 0.0;
    for (double v : e) mean += v / e.size();
    double var = 0.0, cov = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) {
      var += (e[i] - mean) * (e[i] - mean) / e.size();
      if (i > 0) cov += (e[i] - mean) * (e[i - 1] - mean) / (e.size() - 1);
    }
    SCOPED_TRACE(tau);
    if (tau > 0.0) {
      EXPECT_NEAR(cov / var, std::exp(-0.2 / tau), 0.05);
      EXPECT_NEAR(var, 9.0, 0.2 * 9.0);
    } else {
      EXPECT_NEAR(cov / var, 0.0, 0.09);
      EXPECT_NEAR(var, 9.0, 0.15 * 9.0);
    }
  }
}

// The horizontal specific force of a ZYX attitude at vertical equilibrium (thrust m g / (cos phi
// cos theta) along body -z), per unit mass, NE.
Eigen::Vector2d HorizontalForce(const Eigen::Vector3d& angles) {
  const double sphi = std::sin(angles[0]), cphi = std::cos(angles[0]);
  const double sth = std::sin(angles[1]), cth = std::cos(angles[1]);
  const double spsi = std::sin(angles[2]), cpsi = std::cos(angles[2]);
  const Eigen::Vector3d body_z(cpsi * sth * cphi + spsi * sphi, spsi * sth * cphi - cpsi * sphi, cth * cphi);
  const double thrust = dynamics::kGravity / (cth * cphi);
  return -thrust * body_z.head<2>();
}

// The exact inverse gives the commanded force, at any heading, size and yaw; eq. 9 (the paper's,
// one axis at a time) is off at large combined tilts: at 45 deg of heading and 14 m/s^2 it
// commands roll = -pitch = 45.3 deg, whose force at vertical equilibrium points 54.9 deg from
// north and is 23 % larger (body z = (-0.50, -0.71, 0.50), thrust 2 m g).
TEST(SafetyControllerTest, TheExactTiltInverseGivesTheCommandedForce) {
  const SafetyController s{SafetyParams{}};
  for (double yaw : {0.0, 0.7}) {
    for (double heading : {0.0, 0.785398, 2.0, -2.5}) {
      for (double a : {3.0, 14.0, 17.0}) {
        const Eigen::Vector2d f = HorizontalForce(s.AttitudeFor(heading, a, yaw, yaw, true).angles);
        EXPECT_NEAR(f.x(), a * std::cos(heading), 1e-9 * a) << yaw << " " << heading << " " << a;
        EXPECT_NEAR(f.y(), a * std::sin(heading), 1e-9 * a) << yaw << " " << heading << " " << a;
      }
    }
  }
  const Eigen::Vector2d eq9 = HorizontalForce(s.AttitudeFor(0.785398, 14.0, 0.0, 0.0).angles);
  EXPECT_NEAR(std::atan2(eq9.y(), eq9.x()) * 180.0 / M_PI, 54.9, 0.1);
  EXPECT_NEAR(eq9.norm() / 14.0, 1.228, 0.002);
}

// The maneuver's force: a along theta*, plus the drag of the air velocity when compensating
// ((ct/m) v_ground + the learned wind drag), cut to the force full thrust has with its direction
// kept (sqrt(3) g for the paper's quadrotor, whose full thrust is 2 m g).
TEST(SafetyControllerTest, TheManeuverForceCancelsTheAirVelocitysDrag) {
  const Eigen::Vector2d v(20.0, 0.0), wind_drag(0.0, -1.0);
  const double limit = MaxManeuverForce(dynamics::QuadrotorParams{});
  EXPECT_NEAR(limit, std::sqrt(3.0) * dynamics::kGravity, 1e-9);
  const ManeuverForce plain = ManeuverForceFor(1.0, 8.0, false, 0.33, v, wind_drag, limit);
  EXPECT_EQ(plain.heading, 1.0);
  EXPECT_EQ(plain.acceleration, 8.0);
  const ManeuverForce f = ManeuverForceFor(M_PI / 2, 8.0, true, 0.33, v, wind_drag, limit);
  const Eigen::Vector2d want(0.33 * 20.0, 8.0 - 1.0);
  EXPECT_NEAR(f.acceleration, want.norm(), 1e-12);
  EXPECT_NEAR(f.heading, std::atan2(want.y(), want.x()), 1e-12);
  const ManeuverForce cut = ManeuverForceFor(0.0, 15.0, true, 0.33, v, Eigen::Vector2d::Zero(), limit);
  EXPECT_EQ(cut.acceleration, limit);  // 15 + 6.6 > 17 m/s^2
  EXPECT_NEAR(cut.heading, 0.0, 1e-12);
}

// The risk budget's inflation is the quantile of the relative-position error it stands for: the
// fix's error (own_position_sigma per axis) less the track's (its filter's per-axis sigma: the
// Kalman filter's axes are decoupled and alike, so its position covariance is isotropic), both
// Gaussian. 400,000 draws at 1e-3 expect 400 beyond the radius; a binomial's 4.5 sigma (90) bounds
// the count either way. The inflation rounds that radius up to kInflationStep, is at least
// `inflation`, and a set built from a track takes the track's own sigma.
TEST(SafetyControllerTest, TheRiskBudgetsInflationIsTheErrorsQuantile) {
  SafetyParams p;
  p.risk_budget = 1e-3;
  p.own_position_sigma = 3.0;
  const double track_sigma = 2.0;
  const double radius = p.RiskRadius(track_sigma);
  EXPECT_NEAR(radius, std::sqrt(2.0 * std::log(1000.0)) * std::sqrt(13.0), 1e-12);
  dynamics::GaussianNoise noise(11);
  long beyond = 0;
  constexpr long kDraws = 400000;
  for (long i = 0; i < kDraws; ++i) {
    const Eigen::Vector2d fix(p.own_position_sigma * noise.Next(), p.own_position_sigma * noise.Next());
    const Eigen::Vector2d track(track_sigma * noise.Next(), track_sigma * noise.Next());
    beyond += (fix - track).norm() > radius ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(beyond), 400.0, 90.0);
  const double step = SafetyParams::kInflationStep;
  EXPECT_EQ(p.InflationFor(0.0, track_sigma), std::ceil(radius / step) * step);
  EXPECT_EQ(p.InflationFor(0.0, 0.0), std::max(p.inflation, std::ceil(p.RiskRadius(0.0) / step) * step));
  p.own_position_sigma = 0.1;
  EXPECT_EQ(p.InflationFor(0.0, 0.1), p.inflation);  // the floor
  p.risk_budget = 0.0;
  EXPECT_EQ(p.RiskRadius(5.0), 0.0);
  EXPECT_EQ(p.InflationFor(0.0, 5.0), p.inflation);

  // A set built from a track: a fresh track's sigma is about its measurement sigma (5 m).
  p.risk_budget = 1e-3;
  p.own_position_sigma = 3.0;
  SafetyController c(p);
  c.OnReport(Report(0.0, {300.0, 0.0}, {-30.0, 0.0}), {0.0, 0.0});
  c.OnReport(Report(0.5, {285.0, 0.0}, {-30.0, 0.0}), {0.0, 0.0});
  ASSERT_NE(c.guarded_set(0), nullptr);
  EXPECT_EQ(c.guarded_set(0)->inflation(), p.InflationFor(0.0, c.track(0).PositionSigmaAt(0.5)));
  EXPECT_GT(c.guarded_set(0)->inflation(), p.inflation);
  SafetyParams bad = p;
  bad.risk_budget = 1.0;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad.risk_budget = -1e-3;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

// The exit check's margin is the least over the return's samples up to the settled one (from
// there on the conflict guard watches a vehicle in cruise): a path that stays out of the way
// (east of a helicopter flying north, and moving away) is clear; one that crosses the
// helicopter's course just ahead of it is not; and each sample's set contains the one for its
// own relative speed, so the margin is never above what those sets give.
TEST(SafetyControllerTest, TheReturnMarginIsTheLeastOverThePredictedReturn) {
  SafetyParams p;
  SafetyController c(p);
  const Eigen::Vector2d own_v(0.0, 0.0);
  c.OnReport(Report(0.0, {-120.0, 0.0}, {40.0, 0.0}), own_v);
  ASSERT_NE(c.guarded_set(0), nullptr);
  control::PredictedReturn away, across;
  for (int k = 0; k < 50; ++k) {
    const double t = 0.1 * k;
    away.samples[static_cast<std::size_t>(k)] = {t, {0.0, 300.0 + 20.0 * t}, {0.0, 20.0}};
    across.samples[static_cast<std::size_t>(k)] = {t, {0.0, 60.0 - 20.0 * t}, {0.0, -20.0}};
  }
  away.count = across.count = 50;
  away.settled = across.settled = 40;
  EXPECT_GT(c.ReturnMargin(0.0, away), 100.0);
  EXPECT_LT(c.ReturnMargin(0.0, across), 0.0);
  double least = INFINITY;
  for (int k = 0; k <= across.settled; ++k) {
    const control::ReturnSample& s = across.samples[static_cast<std::size_t>(k)];
    const reach::GuardedSet set(c.avoid_set(), std::ceil((s.velocity - Eigen::Vector2d(40.0, 0.0)).norm() / 0.5) * 0.5,
                                p.EffectiveReactionTime(), p.inflation);
    least = std::min(least, set.VerticalMargin(reach::RelativeState{
                                s.position - c.track(0).PositionAt(s.time), s.velocity - c.track(0).velocity()}));
  }
  EXPECT_LE(c.ReturnMargin(0.0, across), least + 1e-9);
}

}  // namespace
}  // namespace heliguard::safety
