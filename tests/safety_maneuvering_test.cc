// The safety controller with the maneuvering helicopter's set: which intruders it guards (by
// emitter category), how its margin joins the closed form's, how far it looks before putting a
// set off, and what it refuses.
#include <heliguard/safety/safety_controller.h>

#include <gtest/gtest.h>

#include <cmath>

#include "support/adsb_report.h"
#include "support/allocation_counter.h"
#include "support/maneuvering_tables.h"

namespace heliguard::safety {
namespace {

std::shared_ptr<const reach::ManeuveringAvoidSet> Tables() {
  static const auto set = reach::ManeuveringAvoidSet::Compute(test::CoarseManeuveringParams());
  return set;
}

SafetyParams WithTables() {
  SafetyParams p;
  p.maneuvering = Tables();
  return p;
}

dynamics::AdsbReport Heli(double t, const Eigen::Vector2d& position, const Eigen::Vector2d& velocity,
                          std::uint8_t category, std::uint32_t address = 0xA00001) {
  dynamics::AdsbReport r = test::Report(t, position, velocity);
  r.address = address;
  r.emitter_category = category;
  return r;
}

// A helicopter 90 m north, 25 m/s southbound, 8 m east of a hovering ownship: outside eq. 7's
// K_h (its boundary at 25 m/s reaches 42 m ahead, the guarded set with 0.1 s and 5 m about
// 50 m) but inside the maneuvering set's (the helicopter may turn toward the ownship). A
// rotorcraft and a report without a category get the smaller margin; a light aircraft
// (category 1) gets the closed form's, as does every intruder without tables.
TEST(SafetyManeuveringTest, RotorcraftAndUnknownGetTheManeuveringSet) {
  const Eigen::Vector2d own(0.0, 8.0), still(0.0, 0.0), heli(90.0, 0.0), heli_v(-25.0, 0.0);
  SafetyController closed_form({});
  closed_form.OnReport(Heli(0.0, heli, heli_v, dynamics::kEmitterRotorcraft), still);
  const double closed = closed_form.Margin(0.0, own, still);
  EXPECT_GT(closed, 0.0);
  auto margin_of = [&](std::uint8_t category, bool unknown) {
    SafetyParams p = WithTables();
    p.maneuvering_for_unknown = unknown;
    SafetyController c(p);
    c.OnReport(Heli(0.0, heli, heli_v, category), still);
    const SafetyDecision d = c.Decide(0.0, own, still);
    EXPECT_DOUBLE_EQ(d.margin, c.Margin(0.0, own, still));
    EXPECT_EQ(d.maneuvering, d.margin < closed) << "category " << int{category};
    return d;
  };
  const SafetyDecision rotorcraft = margin_of(dynamics::kEmitterRotorcraft, true);
  EXPECT_LE(rotorcraft.margin, 0.0);
  EXPECT_TRUE(rotorcraft.inside);
  EXPECT_TRUE(rotorcraft.maneuvering);
  // Eq. 6's heading whichever set decides.
  EXPECT_DOUBLE_EQ(rotorcraft.heading, reach::AvoidSet(14.0, 20.0).OptimalHeading({own - heli, still - heli_v}));
  EXPECT_DOUBLE_EQ(margin_of(dynamics::kEmitterNoInformation, true).margin, rotorcraft.margin);
  EXPECT_DOUBLE_EQ(margin_of(dynamics::kEmitterNoInformation, false).margin, closed);
  EXPECT_DOUBLE_EQ(margin_of(1, true).margin, closed);
  EXPECT_FALSE(margin_of(1, true).inside);
}

// Faster than the tables: the closed form alone decides.
TEST(SafetyManeuveringTest, BeyondItsTablesTheClosedFormDecides) {
  const Eigen::Vector2d own(0.0, 8.0), still(0.0, 0.0);
  SafetyController closed_form({});
  closed_form.OnReport(Heli(0.0, {150.0, 0.0}, {-95.0, 0.0}, dynamics::kEmitterRotorcraft), still);
  SafetyController fast(WithTables());
  fast.OnReport(Heli(0.0, {150.0, 0.0}, {-95.0, 0.0}, dynamics::kEmitterRotorcraft), still);
  const SafetyDecision d = fast.Decide(0.0, own, still);
  EXPECT_FALSE(d.maneuvering);
  EXPECT_DOUBLE_EQ(d.margin, closed_form.Margin(0.0, own, still));
  EXPECT_EQ(fast.ManeuveringMarginNow(0, 0.0, own, still), -INFINITY);
}

// The margin ages with the report: the same report, read later at the same relative position
// (the ownship moved with the dead-reckoned helicopter), gives a smaller margin, because the
// helicopter may have turned since.
TEST(SafetyManeuveringTest, AnAgingReportShrinksTheMargin) {
  SafetyController c(WithTables());
  const Eigen::Vector2d still(0.0, 0.0), heli(200.0, 0.0), heli_v(-25.0, 0.0), offset(-110.0, 30.0);
  c.OnReport(Heli(0.0, heli, heli_v, dynamics::kEmitterRotorcraft), still);
  double last = INFINITY;
  for (double t : {0.0, 0.5, 1.0, 2.0}) {
    const Eigen::Vector2d own = heli + heli_v * t + offset;
    const double m = c.Margin(t, own, still);
    EXPECT_LT(m, last) << "at t = " << t;
    last = m;
  }
}

// A rotorcraft beyond the closed form's reach but within the maneuvering set's is not put off.
TEST(SafetyManeuveringTest, ItsReachDecidesWhenASetMayBePutOff) {
  const Eigen::Vector2d own(0.0, 0.0), still(0.0, 0.0), heli_v(-25.0, 0.0);
  const PutOff put_off{own, 0.5, 10.0};
  SafetyController c(WithTables());
  const double closed = c.Extent(25.0) + (25.5 + 10.0) * 0.5 + 10.0 + 50.0;  // the closed form's threshold
  const double maneuvering = Tables()->Extent(25.0, 0.5, 0.1, 5.0) + (25.5 + 10.0) * 0.5 + 10.0 + 50.0;
  ASSERT_GT(maneuvering, closed + 20.0);
  const double range = 0.5 * (closed + maneuvering);
  c.OnReport(Heli(0.0, {range, 0.0}, heli_v, dynamics::kEmitterRotorcraft, 0xA00001), still, put_off);
  c.OnReport(Heli(0.0, {range, 0.0}, heli_v, 1, 0xA00002), still, put_off);
  ASSERT_EQ(c.track_count(), 2u);
  EXPECT_NE(c.guarded_set(0), nullptr);
  EXPECT_EQ(c.guarded_set(1), nullptr);
  // Far beyond both: put off.
  SafetyController far(WithTables());
  far.OnReport(Heli(0.0, {maneuvering + 50.0, 0.0}, heli_v, dynamics::kEmitterRotorcraft), still, put_off);
  EXPECT_EQ(far.guarded_set(0), nullptr);
}

TEST(SafetyManeuveringTest, TheDecisionAllocatesNothing) {
  SafetyController c(WithTables());
  const Eigen::Vector2d still(0.0, 0.0);
  for (std::uint32_t i = 0; i < 4; ++i) {
    c.OnReport(Heli(0.0, {90.0 + 20.0 * i, 10.0 * i}, {-25.0, 1.0 * i}, dynamics::kEmitterRotorcraft, 0xA00001 + i),
               still);
  }
  double sum = 0.0;
  const std::size_t before = testing::AllocationCount();
  for (int k = 0; k < 50; ++k) {
    const SafetyDecision d = c.Decide(0.01 * k, {0.0, 8.0}, still);
    sum += d.margin + c.Margin(0.01 * k, {0.0, 8.0}, still);
    sum += c.ManeuveringMarginNow(0, 0.01 * k, {0.0, 8.0}, still);
  }
  EXPECT_EQ(testing::AllocationCount(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(SafetyManeuveringTest, TablesThatDoNotFitAreRefused) {
  SafetyParams p = WithTables();
  p.max_acceleration = 10.0;
  try {
    SafetyController c(p);
    ADD_FAILURE() << "tables for another a_max were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SafetyParams.maneuvering is for a_max 14"), std::string::npos) << e.what();
  }
  p = WithTables();
  p.track.latency_mode = LatencyMode::kAddToReactionTime;
  try {
    SafetyController c(p);
    ADD_FAILURE() << "the maneuvering set was accepted with latency added to the reaction time";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kPropagateByAge"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace heliguard::safety
