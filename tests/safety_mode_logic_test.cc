// The avoidance's mode logic outside the simulator: a maneuver's start (the decision and its
// heading, checked under drag) and the clear rule, on a safety controller fed by hand.
#include <heliguard/dynamics/quadrotor_params.h>
#include <heliguard/safety/mode_logic.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "support/adsb_report.h"

namespace heliguard::safety {
namespace {

using test::Report;

constexpr std::uint32_t kHeli = 0xA00001;  // test::Report's address

// A helicopter 60 m north, coming south at 50 m/s at a hovering ownship: inside its set. The
// clear rule is negative before the closest approach (1.2 s on); once the helicopter is 400 m
// past (9.2 s), the range is above its value at the start and every set is clear: positive.
// Without a track of the intruder avoided there is nothing to avoid (1).
TEST(ModeLogicTest, TheClearRuleHoldsPastTheClosestApproachAndFartherThanAtTheStart) {
  SafetyController safety{SafetyParams{}};
  const Eigen::Vector2d own(0.0, 0.0), still(0.0, 0.0);
  safety.OnReport(Report(0.0, {60.0, 5.0}, {-50.0, 0.0}), still);
  ASSERT_TRUE(safety.Decide(0.0, own, still).inside);
  const double start_range = safety.Decide(0.0, own, still).range;
  EXPECT_LT(ClearRule(safety, kHeli, start_range, 0.0, own, still), 0.0);
  EXPECT_LT(ClearRule(safety, kHeli, start_range, 1.1, own, still), 0.0);  // 5 m before the closest approach
  EXPECT_GT(ClearRule(safety, kHeli, start_range, 9.2, own, still), 0.0);  // 400 m past it
  EXPECT_EQ(ClearRule(safety, std::nullopt, start_range, 0.0, own, still), 1.0);
  EXPECT_EQ(ClearRule(safety, 0xABCDEF, start_range, 0.0, own, still), 1.0);
}

// The start of a maneuver flies the decision's heading (eq. 6), unless the heading check is on
// and the drag-limited point mass says it would lose a chase: a 60 m/s helicopter 60 m behind a
// quadrotor flying 45 m/s on its track, 1 m off it, inside a set with a 3 s reaction time. At
// 15 m/s of closing eq. 6 brakes the relative velocity, running ahead; the quadrotor's top air
// speed is 51 m/s.
TEST(ModeLogicTest, AManeuverStartsOnTheDecisionsHeadingOrTheCheckedOne) {
  const dynamics::QuadrotorParams quad;
  const Eigen::Vector2d own(0.0, 0.0), cruise(45.0, 0.0), no_wind(0.0, 0.0);
  SafetyParams p;
  p.compensate_drag = true;
  p.reaction_time = 3.0;
  SafetyController eq6(p);
  eq6.OnReport(Report(0.0, {-60.0, -1.0}, {60.0, 0.0}), cruise);
  const ManeuverStart plain = StartManeuver(eq6, 0.0, own, cruise, quad, no_wind);
  ASSERT_TRUE(plain.decision.intruder.has_value());
  EXPECT_TRUE(plain.decision.inside);
  EXPECT_EQ(plain.heading.heading, plain.decision.heading);
  EXPECT_FALSE(plain.heading.replaced);

  p.drag_limited_heading = true;
  SafetyController checked(p);
  checked.OnReport(Report(0.0, {-60.0, -1.0}, {60.0, 0.0}), cruise);
  const ManeuverStart start = StartManeuver(checked, 0.0, own, cruise, quad, no_wind);
  EXPECT_EQ(start.decision.heading, plain.decision.heading);
  ASSERT_TRUE(start.heading.replaced) << "eq. 6's heading passes at " << start.heading.closed_form_miss << " m";
  EXPECT_LT(start.heading.closed_form_miss, p.min_separation);
  EXPECT_GE(start.heading.miss, start.heading.closed_form_miss + p.heading_margin);
  EXPECT_EQ(start.heading.miss,
            PredictPass(ManeuverModelFor(p, quad, no_wind), start.heading.heading, own - Eigen::Vector2d(-60.0, -1.0),
                        cruise, {60.0, 0.0})
                .miss);
}

}  // namespace
}  // namespace heliguard::safety
