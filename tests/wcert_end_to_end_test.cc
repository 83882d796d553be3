// The WCERT search against an independent reference: the full hybrid controller, started at the
// searched WCERT, keeps r_min in the paper's head-on encounter from rest; one step earlier it does not.
#include <heliguard/reach/avoid_set.h>
#include <heliguard/sim/encounter_runner.h>
#include <heliguard/sim/scenario.h>
#include <heliguard/wcert/wcert.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace heliguard::wcert {
namespace {

// The reference shares nothing with the search but the models (plant, flight controller, avoid
// set): no WcertSearch helper (MinDistance, Duration, Heading, Respond, WorstCase) is called. It
// flies the encounter through HybridController (RunEncounter): ADS-B reports into the track
// filter, the guarded set, the conflict guard localized by the simulator's root finder, the
// safety mode's control law at 500 Hz with zero-order hold, and it measures the separation
// itself, from the recorded trajectory and the helicopter's known straight line.
//
// Where the reference differs from the search, and by how much (measured on the cells below):
//  1. When the maneuver starts. The hybrid controller starts it at the first controller tick
//     after the guard has crossed, 0 to one period T = 2 ms late (v T = 0.1 to 0.2 m closer to
//     the helicopter, 2.8 to 5 cm of minimum separation). The search flies the worst phase: the
//     trim command for one period, then the maneuver. The encounter is placed so that the
//     crossing falls eps = 10 us after a tick, the worst phase, in both runs.
//  2. Where the guard crosses. The root finder brackets the crossing to 1e-9 s, and the
//     polygon's apex is the closed-form point; at the 1 um lateral offset (the search's own
//     nudge, so that the heading is the same branch's) the polygon's upper edge is within a few
//     um of the apex: under 1e-7 s at v >= 50 m/s. Checked below to 1e-6 s, far inside eps.
//  3. Integration and sampling. Both integrate RK4 at 1 ms (the hybrid's grid is shifted by the
//     event, by eps) and take the minimum over 1 ms samples: (v_t dt)^2 / (8 r) < 1e-4 m above
//     the true minimum.
//  4. The initial hover. The quadrotor starts at rest at its waypoint, level: the waypoint
//     controller holds it exactly (no lateral drift, as the search's rest state), and the
//     altitude reference the safety mode holds (the waypoint controller's filtered one) flies
//     the same altitude as the search's fixed one (to 1e-5 m).
//  5. The control conversion. Both apply eq. 9 at every tick at the current yaw, which the tilt-up
//     disturbs by up to 0.03 rad at a = 15 m/s^2. (A search that converted once, at yaw 0, came
//     out up to 9.6 cm above the hybrid at a = 15, v = 100: its WCERT was a step short there.)
// Together the hybrid's minimum separation is the search's to within 1 mm on these cells; the
// assertions are exact (>= r_min, < r_min) and that tolerance is in the choice of cells.
//
// The cells: the paper's corners and the middle of (a, v) in [5, 15] x [50, 100], each clearing
// r_min on both sides by at least 3.7 cm (the search's own minimum distances, from WorstCase,
// were printed while choosing them; the test does not use them). Measured minimum separations
// (m), the search at the WCERT / one step below, then the hybrid at the same:
//   RI       (5, 50)   0.20 s   20.208 / 19.924    20.208 / 19.924
//            (5, 100)  0.20 s   20.049 / 19.767    20.049 / 19.767
//            (15, 50)  0.16 s   20.341 / 19.831    20.341 / 19.832
//            (15, 100) 0.24 s   20.381 / 19.878    20.381 / 19.879
//            (10, 75)  0.22 s   20.369 / 19.963    20.370 / 19.963
//            (10, 100) 0.22 s   20.071 / 19.670    20.071 / 19.670
//   RI+drag  (5, 50)   0.75 s   20.378 / 19.868    20.379 / 19.869
//            (5, 100)  0.75 s   20.273 / 19.767    20.273 / 19.768
//            (15, 50)  0.30 s   20.269 / 19.182    20.270 / 19.182
//            (15, 100) 0.40 s   20.370 / 19.326    20.370 / 19.327
//            (10, 75)  0.45 s   20.036 / 19.234    20.037 / 19.234
// A mutant search that returns too small a WCERT fails the first assertion; one that returns too
// large a WCERT (a step or more) fails the second.

constexpr double kMinSeparation = 20.0;  // r_min, m
constexpr double kAltitude = -50.0;      // m (NED z); held, its value does not matter
constexpr double kLateralOffset = 1e-6;  // m off the head-on axis: a deterministic heading
constexpr double kCrossingTick = 125;    // the controller tick (0.25 s) the crossing is placed at
constexpr double kPhase = 1e-5;          // s from that tick to the crossing: the maneuver starts almost a period late

struct Cell {
  double a;  // a_max, m/s^2
  double v;  // relative speed, m/s
};

// The paper's search steps: 0.02 s without drag, 0.05 s with it.
double SearchStep(safety::WcertConfiguration c) { return c == safety::WcertConfiguration::kRotationalInertia ? 0.02 : 0.05; }

struct Encounter {
  double crossing = 0.0;      // where the guard must cross (closed form), s
  double duration = 0.0;      // s
  double min_separation = std::numeric_limits<double>::infinity();  // horizontal, m
  double min_time = 0.0;      // s
  std::vector<double> activations;  // s
  double heading = 0.0;       // theta* at the first activation, rad from north
  double set_speed = -1.0;    // the relative speed the guarded set was built for, m/s
};

// The head-on encounter from rest: the quadrotor hovers at its waypoint (the origin), the
// helicopter comes from the north at v along a line kLateralOffset to the west, and the conflict
// guard is placed to cross just after a controller tick. No noise, no delay, no inflation.
Encounter FlyHeadOn(safety::WcertConfiguration configuration, const Cell& cell, double reaction_time) {
  sim::Scenario s;
  s.start_ned = s.waypoint_ned = {0.0, 0.0, kAltitude};
  // As WcertSearch builds its vehicle: the default quadrotor and controllers, without the
  // translational drag for rotational inertia alone.
  if (configuration == safety::WcertConfiguration::kRotationalInertia) s.hybrid.quad.translational_drag = 0.0;
  safety::SafetyParams& safety = s.hybrid.safety;
  safety.max_acceleration = cell.a;
  safety.min_separation = kMinSeparation;
  safety.reaction_time = reaction_time;
  safety.inflation = 0.0;
  safety.max_latency = 0.0;
  safety.track.latency_mode = safety::LatencyMode::kPropagateByAge;
  safety.speed_quantum = 0.5;  // every cell's v is a multiple: the set is built for v itself
  safety.compensate_drag = false;
  s.hybrid.gps_sigma = 0.0;
  s.link.latency = 0.0;
  s.link.position_sigma = 0.0;
  s.link.report_rate = 2.0;  // the first report, at t = 0, builds the set; the filter stays exact

  // The guarded set's apex (v^2 > 2 a r in every cell): the WCMMD v sqrt(2 r / a) raised by
  // v WCERT. The relative position, ownship minus helicopter, is (-(d0 - v t), +offset) N, E:
  // in the encounter frame (relative velocity along -y) it is (+offset, d0 - v t), on the right
  // branch as in the search, and it reaches the apex at t = (d0 - apex) / v.
  const double a = cell.a, v = cell.v, r = kMinSeparation;
  const double apex = v * std::sqrt(2.0 * r / a) + v * reaction_time;
  const double tick = kCrossingTick / s.hybrid.control.rate_hz;
  Encounter e;
  e.crossing = tick + kPhase;
  const double d0 = apex + v * e.crossing;
  // The closest approach comes about sqrt(2 r / a) (the maneuver time from the apex) plus the
  // reaction time after the crossing, and a few tenths of a second of attitude lag later.
  e.duration = e.crossing + reaction_time + std::sqrt(2.0 * r / a) + 1.0;
  s.duration = e.duration;
  s.intruders.push_back({"HELI1", 0xA00001, {d0, -kLateralOffset, kAltitude}, {-v, 0.0, 0.0}});

  std::unique_ptr<sim::HybridController> hc;
  const sim::EncounterResult result = sim::RunEncounter(s, {.baseline = sim::Baseline::kNone}, nullptr, &hc);
  for (const sim::EncounterResult::Activation& on : result.activations) e.activations.push_back(on.on);
  if (!hc->activations().empty()) e.heading = hc->activations().front().heading;
  // The set is frozen from the activation on: this is the one the guard crossed.
  if (hc->safety().track_count() == 1 && hc->safety().guarded_set(0) != nullptr) {
    e.set_speed = hc->safety().guarded_set(0)->speed();
  }
  const automaton::Trajectory& tr = hc->simulator().trajectory();
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const double t = tr.time(i);
    const Eigen::Vector2d heli(d0 - v * t, -kLateralOffset);
    const double d = (tr.state(i).head<2>() - heli).norm();
    if (d < e.min_separation) e.min_separation = d, e.min_time = t;
  }
  return e;
}

// The run is the encounter it was meant to be: one activation, where the closed form puts the
// crossing, on the right branch's apex heading, on the set for v, and the closest approach
// inside the run.
void ExpectTheIntendedEncounter(const Encounter& e, const Cell& cell) {
  ASSERT_EQ(e.activations.size(), 1u);
  EXPECT_NEAR(e.activations.front(), e.crossing, 1e-6);
  // The apex heading th_c, from +x (east) toward +y (south) in the encounter frame: in the
  // world, pi/2 + th_c from north, sideways and away from the helicopter.
  const double th_c = reach::AvoidSet(cell.a, kMinSeparation).CriticalAngle(cell.v);
  EXPECT_NEAR(e.heading, 0.5 * M_PI + th_c, 1e-6);
  EXPECT_EQ(e.set_speed, cell.v);
  EXPECT_LT(e.min_time, e.duration - 0.25);
}

void CheckCells(safety::WcertConfiguration configuration, const std::vector<Cell>& cells) {
  const WcertSearch search(configuration);
  const double dt = SearchStep(configuration);
  for (const Cell& cell : cells) {
    SCOPED_TRACE(testing::Message() << "a_max " << cell.a << " m/s^2, v " << cell.v << " m/s");
    const double th_c = reach::AvoidSet(cell.a, kMinSeparation).CriticalAngle(cell.v);
    const double wcert = search.FastSearch(cell.a, cell.v, th_c, dt);
    ASSERT_GE(wcert, dt);  // a step below it exists: the negative control can be flown

    const Encounter at = FlyHeadOn(configuration, cell, wcert);
    ExpectTheIntendedEncounter(at, cell);
    EXPECT_GE(at.min_separation, kMinSeparation) << "started at the WCERT " << wcert << " s";

    // The negative control: the reference can fail, and does one search step short.
    const Encounter below = FlyHeadOn(configuration, cell, wcert - dt);
    ExpectTheIntendedEncounter(below, cell);
    EXPECT_LT(below.min_separation, kMinSeparation) << "started at " << wcert - dt << " s, one step below the WCERT";
  }
}

TEST(WcertEndToEndTest, RotationalInertiaWcertKeepsRminInTheHybridControllerAndOneStepLessDoesNot) {
  CheckCells(safety::WcertConfiguration::kRotationalInertia,
             {{5.0, 50.0}, {5.0, 100.0}, {15.0, 50.0}, {15.0, 100.0}, {10.0, 75.0}, {10.0, 100.0}});
}

TEST(WcertEndToEndTest, RotationalInertiaDragWcertKeepsRminInTheHybridControllerAndOneStepLessDoesNot) {
  CheckCells(safety::WcertConfiguration::kRotationalInertiaDrag,
             {{5.0, 50.0}, {5.0, 100.0}, {15.0, 50.0}, {15.0, 100.0}, {10.0, 75.0}});
}

}  // namespace
}  // namespace heliguard::wcert
