// Campaign encounters: pure in (seed, index), the drawn geometry flown as drawn, rows that read
// back, the kinematic boundary's violations, and parameter checks.
#include <heliguard/campaign/campaign.h>
#include <heliguard/campaign/daa_export.h>
#include <heliguard/campaign/results.h>
#include <heliguard/reach/avoid_set.h>
#include <heliguard/traffic/traffic_log.h>
#include <heliguard/wcert/compute_table.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>
#include <tuple>
#include <vector>

namespace heliguard::campaign {
namespace {

// The campaign's default: the flight-condition table for the drag-compensating maneuver shipped
// in campaign/data/wcert (TheShippedTablesAreWhatTheCodeComputes checks it).
std::shared_ptr<const safety::WcertTable> Table() {
  static const auto table = std::make_shared<const safety::WcertTable>(safety::WcertTable::Read(HELIGUARD_WCERT_TABLE));
  return table;
}

// The same flight-condition table for r_min at ASTM F3442's NMAC distance, shipped in
// campaign/data/wcert/nmac.
std::shared_ptr<const safety::WcertTable> NmacTable() {
  static const auto table =
      std::make_shared<const safety::WcertTable>(safety::WcertTable::Read(HELIGUARD_NMAC_WCERT_TABLE));
  return table;
}

// The tables for the widened sets shipped beside it, in campaign/data/wcert/widened (the
// campaign program's default with it).
const std::vector<std::shared_ptr<const safety::WcertTable>>& WidenedTables() {
  static const auto tables = safety::ReadWcertTables(safety::WcertTableFiles(HELIGUARD_WIDENED_WCERT_DIR));
  return tables;
}

// The tables for maneuvers that start out of trim, shipped in campaign/data/wcert/out_of_trim
// (the campaign program's default with the flight-condition table), by start acceleration.
const std::vector<std::shared_ptr<const safety::WcertTable>>& OutOfTrimTables() {
  static const auto tables = [] {
    auto t = safety::ReadWcertTables(safety::WcertTableFiles(HELIGUARD_OUT_OF_TRIM_WCERT_DIR));
    std::sort(t.begin(), t.end(),
              [](const auto& a, const auto& b) { return a->start_acceleration < b->start_acceleration; });
    return t;
  }();
  return tables;
}

// The paper's table (RI + drag, at rest, head-on, boundary apex), coarse (a 5..15 by 2.5, v
// 5..115 by 10): enough for the lookups, cheap to compute in a test.
std::shared_ptr<const safety::WcertTable> PaperTable() {
  static const std::shared_ptr<const safety::WcertTable> table = [] {
    safety::WcertGrid g;
    g.a_step = 2.5;
    g.v_min = 5.0;
    g.v_max = 115.0;
    g.v_step = 10.0;
    return std::make_shared<const safety::WcertTable>(
        wcert::ComputeWcertTable(safety::WcertConfiguration::kRotationalInertiaDrag, g, 0.05, 0.0, 2));
  }();
  return table;
}

// Flies encounters 0 .. n-1 on two threads; returns how many violated r_min.
long Violations(const CampaignParams& p, long n) {
  std::atomic<long> next{0}, violations{0};
  auto work = [&] {
    for (long i; (i = next.fetch_add(1)) < n;) violations += Fly(MakeEncounter(p, i)).violation ? 1 : 0;
  };
  std::thread other(work);
  work();
  other.join();
  return violations.load();
}

CampaignParams Params(ModelKind model = ModelKind::kAssumption) {
  CampaignParams p;
  p.model = model;
  p.seed = 42;
  p.wcert_table = Table();
  p.widened_wcert_tables = WidenedTables();
  p.out_of_trim_tables = OutOfTrimTables();
  if (model == ModelKind::kRotorcraft) {
    p.rotorcraft = std::make_shared<const EncounterModel>(EncounterModel::Load(HELIGUARD_MODEL_FILE));
  }
  return p;
}

TEST(CampaignTest, AnEncounterIsAPureFunctionOfSeedAndIndex) {
  const CampaignParams p = Params();
  const std::string first = FormatRow(Fly(MakeEncounter(p, 7)));
  (void)Fly(MakeEncounter(p, 3));  // another encounter in between changes nothing
  EXPECT_EQ(FormatRow(Fly(MakeEncounter(p, 7))), first);
  CampaignParams other = p;
  other.seed = 43;
  EXPECT_NE(MakeEncounter(other, 7).draw.seed, MakeEncounter(p, 7).draw.seed);
  EXPECT_NE(MakeEncounter(p, 8).draw.seed, MakeEncounter(p, 7).draw.seed);
}

// The undisturbed paths (the quadrotor's leg, the helicopter's straight line) are closest at
// the drawn time, at the drawn miss distance, with the drawn relative course.
TEST(CampaignTest, TheAssumptionGeometryIsAsDrawn) {
  const CampaignParams p = Params();
  for (long i = 0; i < 20; ++i) {
    const Encounter e = MakeEncounter(p, i);
    const EncounterDraw& d = e.draw;
    ASSERT_EQ(e.scenario.intruders.size(), 1u);
    const sim::IntruderSpec& h = e.scenario.intruders[0];
    const Eigen::Vector2d own = e.scenario.start_velocity_ned.head<2>();
    const Eigen::Vector2d rel_p = e.scenario.start_ned.head<2>() - h.position_ned.head<2>();
    const Eigen::Vector2d rel_v = own - h.velocity_ned.head<2>();
    const double t_cpa = -rel_p.dot(rel_v) / rel_v.squaredNorm();
    EXPECT_NEAR(t_cpa, d.cpa_time, 1e-9);
    EXPECT_NEAR((rel_p + t_cpa * rel_v).norm(), std::abs(d.miss_distance), 1e-9);
    EXPECT_NEAR(rel_v.norm(), d.closing_speed, 1e-9);
    EXPECT_NEAR(own.norm(), d.quad_speed, 1e-9);
    EXPECT_NEAR(h.velocity_ned.head<2>().norm(), d.helicopter_speed, 1e-9);
    const double course = std::atan2(h.velocity_ned.y(), h.velocity_ned.x()) - std::atan2(own.y(), own.x());
    EXPECT_NEAR(std::remainder(course * 180.0 / std::numbers::pi - d.relative_course, 360.0), 0.0, 1e-9);
    // Each guarded set takes its reaction time from the table; the draw records the table's at
    // the undisturbed closing speed and the leg's air-speed bound.
    EXPECT_EQ(e.scenario.hybrid.safety.wcert_table, Table());
    ASSERT_TRUE(e.scenario.wind_bound.has_value());
    EXPECT_EQ(*e.scenario.wind_bound, d.wind_speed);
    EXPECT_EQ(d.wcert, Table()->Bound(d.max_acceleration, d.closing_speed, d.quad_speed + d.wind_speed).wcert);
    // The risk budget's inflation from the drawn GPS sigma and the track's, at least 5 m; without
    // a budget, the fixed max(5 m, 3 sqrt(2) sigma).
    EXPECT_EQ(e.scenario.hybrid.safety.risk_budget, 1e-3);
    EXPECT_EQ(e.scenario.hybrid.safety.own_position_sigma, d.position_sigma);
    EXPECT_EQ(e.scenario.hybrid.safety.inflation, 5.0);
    CampaignParams fixed = p;
    fixed.risk_budget = 0.0;
    EXPECT_EQ(MakeEncounter(fixed, i).scenario.hybrid.safety.inflation,
              std::max(5.0, 3.0 * std::sqrt(2.0) * d.position_sigma));
    EXPECT_EQ(MakeEncounter(fixed, i).scenario.hybrid.safety.risk_budget, 0.0);
    EXPECT_TRUE(e.scenario.hybrid.safety.compensate_drag);
    EXPECT_EQ(e.scenario.hybrid.safety.max_acceleration, d.max_acceleration);
    EXPECT_EQ(e.scenario.link.latency, d.latency);
  }
}

// A sampled rotorcraft passes the quadrotor's undisturbed position at cpa_time at the miss
// distance, on the drawn relative course; and it turns.
TEST(CampaignTest, TheRotorcraftGeometryIsAsDrawn) {
  const CampaignParams p = Params(ModelKind::kRotorcraft);
  int turning = 0;
  for (long i = 0; i < 20; ++i) {
    const Encounter e = MakeEncounter(p, i);
    const EncounterDraw& d = e.draw;
    ASSERT_EQ(e.scenario.recorded_intruders.size(), 1u);
    const dynamics::IntruderState h = e.scenario.recorded_intruders[0].track->StateAt(d.cpa_time);
    const Eigen::Vector2d own_at_cpa = e.scenario.start_velocity_ned.head<2>() * d.cpa_time;
    EXPECT_NEAR((h.position_ned.head<2>() - own_at_cpa).norm(), std::abs(d.miss_distance), 1e-6);
    const Eigen::Vector2d rel_v = e.scenario.start_velocity_ned.head<2>() - h.velocity_ned.head<2>();
    EXPECT_NEAR(std::abs((h.position_ned.head<2>() - own_at_cpa).dot(rel_v)), 0.0, 1e-6 * rel_v.norm() + 1e-9);
    EXPECT_NEAR(h.velocity_ned.head<2>().norm(), d.helicopter_speed, 1e-9);
    EXPECT_EQ(h.position_ned.z(), -p.altitude);
    turning += d.max_turn_rate > 0.0;
  }
  EXPECT_GT(turning, 5);
}

// With vertical geometry the helicopter passes vertical_miss above the quadrotor at the closest
// approach: level in the assumption model, on the sampled track's climbs and descents in the
// rotorcraft model; the horizontal geometry and every draw before it are those of the campaign
// without it, and the safety logic screens in the vertical.
TEST(CampaignTest, TheVerticalGeometryIsAsDrawn) {
  for (const ModelKind model : {ModelKind::kAssumption, ModelKind::kRotorcraft}) {
    CampaignParams flat = Params(model);
    CampaignParams p = flat;
    p.vertical = true;
    int climbing = 0;
    for (long i = 0; i < 20; ++i) {
      const Encounter e = MakeEncounter(p, i), f = MakeEncounter(flat, i);
      const EncounterDraw& d = e.draw;
      EXPECT_EQ(d.cpa_time, f.draw.cpa_time);
      EXPECT_EQ(d.miss_distance, f.draw.miss_distance);
      EXPECT_EQ(f.draw.vertical_miss, 0.0);
      EXPECT_GE(d.vertical_miss, p.vertical_miss.lo);
      EXPECT_LE(d.vertical_miss, p.vertical_miss.hi);
      EXPECT_TRUE(e.scenario.hybrid.safety.vertical.enabled);
      EXPECT_FALSE(f.scenario.hybrid.safety.vertical.enabled);
      const std::vector<sim::IntruderTruth> truth = e.scenario.Intruders(), flat_truth = f.scenario.Intruders();
      ASSERT_EQ(truth.size(), 1u);
      const dynamics::IntruderState h = truth[0].motion->StateAt(d.cpa_time);
      const dynamics::IntruderState g = flat_truth[0].motion->StateAt(d.cpa_time);
      EXPECT_NEAR(h.position_ned.z(), -p.altitude - d.vertical_miss, 1e-6);
      EXPECT_NEAR((h.position_ned.head<2>() - g.position_ned.head<2>()).norm(), 0.0, 1e-9);
      if (model == ModelKind::kAssumption) {
        EXPECT_EQ(h.velocity_ned.z(), 0.0);
      }
      climbing += d.max_vertical_rate > 0.5;
    }
    if (model == ModelKind::kRotorcraft) {
      EXPECT_GT(climbing, 5);
    }
  }
}

// An encounter written as a DAIDALUS .daa file reads back to the same encounter: the ownship on
// its undisturbed leg and the helicopter on its path, every second, for both encounter models,
// to half the writer's resolution: 0.5e-9 deg is 0.056 mm north and 0.037 mm east here, 0.5e-4
// ft is 0.015 mm, under 0.1 mm together.
TEST(CampaignTest, AnEncounterWrittenAsDaaReadsBack) {
  const traffic::LocalNed frame({48.3537, 11.7861, 450.0});
  for (const ModelKind model : {ModelKind::kAssumption, ModelKind::kRotorcraft}) {
    CampaignParams p = Params(model);
    p.vertical = true;
    const Encounter e = MakeEncounter(p, 3);
    const std::vector<std::uint8_t> file = traffic::EncodeTraffic(EncounterRecords(e, frame), traffic::Format::kDaa);
    const traffic::TrafficLog log = traffic::DecodeTraffic(file, traffic::Format::kDaa);
    ASSERT_EQ(log.skipped.total(), 0);
    const traffic::TrackSet set = traffic::BuildTracks(log.records, frame, {30.0, 0.0});
    ASSERT_EQ(set.aircraft.size(), 1u);
    const dynamics::RecordedTrack& heli = set.aircraft[0].track;
    const std::vector<sim::IntruderTruth> truth = e.scenario.Intruders();
    EXPECT_EQ(set.aircraft[0].callsign, truth[0].callsign);
    EXPECT_EQ(set.outliers, 0);
    int own = 0;
    for (const traffic::TrafficRecord& r : log.records) {
      if (!r.ownship) continue;
      const double t = *r.time_s;
      const Eigen::Vector3d p_own = frame.ToNed({r.latitude_deg, r.longitude_deg, *r.altitude_m});
      EXPECT_LT((p_own - (e.scenario.start_ned + t * e.scenario.start_velocity_ned)).norm(), 1e-4) << "t " << t;
      EXPECT_NEAR(*r.ground_speed_mps, e.draw.quad_speed, 1e-6);
      ++own;
    }
    EXPECT_EQ(own, static_cast<int>(std::floor(e.scenario.duration)) + 1);
    for (const dynamics::TrackSample& s : heli.samples()) {
      const Eigen::Vector3d expected = truth[0].motion->StateAt(s.t).position_ned;
      EXPECT_LT((s.position_ned - expected).norm(), 1e-4) << ModelName(model) << " t " << s.t;
    }
    EXPECT_GE(heli.samples().size(), static_cast<std::size_t>(std::floor(e.scenario.duration)));
  }
  EXPECT_THROW(EncounterRecords(MakeEncounter(Params(), 0), frame, 0.0), std::invalid_argument);
}

TEST(CampaignTest, RowsReadBack) {
  const EncounterRow r = Fly(MakeEncounter(Params(), 2));
  const std::string text = FormatRow(r);
  const std::optional<EncounterRow> back = ParseRow(text);
  ASSERT_TRUE(back);
  EXPECT_EQ(FormatRow(*back), text);
  EXPECT_FALSE(ParseRow(text.substr(0, text.size() - 3) + ",x"));
  EXPECT_FALSE(ParseRow(text.substr(0, text.rfind(','))));  // a row cut short
  EXPECT_FALSE(ParseRow(text + ",1"));
  EXPECT_FALSE(ParseRow(""));
  for (std::size_t cut = 1; cut < 8; ++cut) EXPECT_FALSE(ParseRow(text.substr(0, text.size() - cut))) << cut;
}

// The header, the writer and the reader come from one field list: every field has its own
// column, written and read back bit for bit at the written precision.
TEST(CampaignTest, EveryRowFieldHasItsColumnAndRoundTrips) {
  const std::vector<RowField>& fields = RowFields();
  const std::string header = RowHeader();
  EXPECT_EQ(static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1, fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    EXPECT_EQ(RowColumn(fields[i].name), static_cast<int>(i) + 1);
    // A row whose every field is zero but field i: only column i may change.
    EncounterRow r;
    r.draw.index = 1;
    const std::string before = FormatRow(r);
    switch (fields[i].kind) {
      case RowField::Kind::kIndex: *static_cast<long*>(fields[i].at(r)) = 7; break;
      case RowField::Kind::kSeed: *static_cast<std::uint64_t*>(fields[i].at(r)) = 18446744073709551615ull; break;
      case RowField::Kind::kReal: *static_cast<double*>(fields[i].at(r)) = -12.345678; break;
      case RowField::Kind::kCount: *static_cast<int*>(fields[i].at(r)) = 3; break;
      case RowField::Kind::kFlag: *static_cast<bool*>(fields[i].at(r)) = true; break;
    }
    const std::string after = FormatRow(r);
    const std::optional<EncounterRow> back = ParseRow(after);
    ASSERT_TRUE(back) << fields[i].name;
    EXPECT_EQ(FormatRow(*back), after) << fields[i].name;
    std::vector<std::string> a, b;
    std::stringstream sa(before), sb(after);
    for (std::string x; std::getline(sa, x, ',');) a.push_back(x);
    for (std::string x; std::getline(sb, x, ',');) b.push_back(x);
    ASSERT_EQ(a.size(), fields.size());
    ASSERT_EQ(b.size(), fields.size());
    for (std::size_t j = 0; j < fields.size(); ++j) EXPECT_EQ(a[j] != b[j], j == i) << fields[i].name << " / " << j;
  }
  EXPECT_THROW(RowColumn("no_such_column"), std::invalid_argument);
}

// What a resumed campaign must match changes with whatever changes what is flown.
TEST(CampaignTest, TheIdentityCoversEveryParameter) {
  CampaignParams base = Params();
  base.kinematic = true;
  const std::string id = CampaignIdentity(base, "", "");
  std::vector<CampaignParams> changed(20, base);
  changed[0].seed = 2;
  changed[1].quad_speed.hi = 20.0;
  changed[2].altitude = 120.0;
  changed[3].after_cpa = 10.0;
  changed[4].margin = 30.0;
  changed[5].latency_mode = safety::LatencyMode::kAddToReactionTime;
  changed[6].inflation = 6.0;
  changed[7].inflation_sigmas = 2.0;
  changed[8].gps_correlation_time = 0.0;
  changed[9].step = 0.001;
  changed[10].speed_quantum = 1.0;
  changed[11].setup = [](sim::HybridController&) {};
  changed[12].vertical = true;
  changed[13] = changed[12];
  changed[13].vertical_miss.hi = 100.0;
  changed[14].fly_unmitigated = true;
  changed[15].min_separation = 152.4;
  changed[16].checked_exit = false;
  changed[17].risk_budget = 1e-4;
  changed[18].widen_separation = false;
  changed[19].drag_limited_heading = false;
  EXPECT_NE(CampaignIdentity(changed[13], "", ""), CampaignIdentity(changed[12], "", ""));
  for (std::size_t i = 0; i < changed.size(); ++i) EXPECT_NE(CampaignIdentity(changed[i], "", ""), id) << i;
  EXPECT_NE(id.find(RowHeader()), std::string::npos);  // a new column is a new campaign
}

// Fly samples every 10 ms and stops early once nothing can come near: it must tell the same
// story as the full recorded run to the scenario's end (RunEncounter, every integration step):
// the same violation verdict, activations, near mid-air collision and loss of well clear, and
// the separation within what 10 ms of closing can hide at a closest approach. With the
// kinematic boundary (violations happen: the verdicts are compared on both sides) and with the
// campaign's own sets (inflated, widened, with the tables' reaction times), whose receding test
// (RunEncounter) ends most clear passes a few seconds after the closest approach.
TEST(CampaignTest, FlyAgreesWithTheFullRun) {
  for (const bool kinematic : {true, false}) {
    for (ModelKind model : {ModelKind::kAssumption, ModelKind::kRotorcraft}) {
      CampaignParams p = Params(model);
      p.kinematic = kinematic;
      if (kinematic) p.wcert_table.reset();
      int clear = 0, ended_soon = 0;  // clear passes, and those ended within 12 s of the closest approach
      for (long i = 0; i < 12; ++i) {
        const Encounter e = MakeEncounter(p, i);
        FlightDetails details;
        const EncounterRow row = Fly(e, details);
        double flown = 0.0;
        for (const auto& [mode, seconds] : details.time_in_mode) flown += seconds;
        clear += row.activations == 0;
        ended_soon += row.activations == 0 && flown < e.draw.cpa_time + 12.0;
        std::unique_ptr<sim::HybridController> hc;
        const sim::EncounterResult full = sim::RunEncounter(e.scenario, {.baseline = sim::Baseline::kNone}, nullptr, &hc);
        SCOPED_TRACE(std::string(ModelName(model)) + (kinematic ? " kinematic" : "") + " encounter " + std::to_string(i));
        EXPECT_EQ(row.violation, full.separation_violated);
        EXPECT_EQ(row.activations, static_cast<int>(full.activations.size()));
        EXPECT_EQ(row.near_mid_air_collision, full.near_mid_air_collision);
        EXPECT_EQ(row.well_clear_lost, full.well_clear_lost);
        // A closest approach at d sampled every 10 ms at up to 150 m/s of closing (85 m/s of
        // rotorcraft, a quadrotor sped up by its maneuver) misses it by at most
        // sqrt(d^2 + 0.75^2) - d (half a sample spacing of 1.5 m, across).
        const double d = full.min_separation;
        EXPECT_NEAR(row.min_separation, d, std::sqrt(d * d + 0.5625) - d + 1e-6);
        if (row.activations > 0) {
          EXPECT_NEAR(row.flight_time, full.flight_time, 0.011);
        }
      }
      // FarRange alone ends a clear pass only once the helicopter is kilometres off.
      EXPECT_GE(clear, 4);
      EXPECT_GE(2 * ended_soon, clear) << ended_soon << " of " << clear << " clear passes ended soon";
    }
  }
}

// The lone legs (RunOptions::lone_legs: the baseline, and a run's tail once nothing can happen
// but it goes on to its arrival) flown by the runner itself are the simulator's flights bit for
// bit: every time and separation the same double, on encounters that used the safety mode (both
// lone legs flown) and on clear passes. Only the sets built from the tail's reports are not built,
// so outside_envelope can only be smaller.
TEST(CampaignTest, TheLoneLegsAreTheSimulatorsBitForBit) {
  for (ModelKind model : {ModelKind::kAssumption, ModelKind::kRotorcraft}) {
    const CampaignParams p = Params(model);
    int activated = 0, tails = 0;
    for (long i = 0; i < 40 && activated < 6; ++i) {
      const Encounter e = MakeEncounter(p, i);
      // The campaign's options (campaign::Fly).
      sim::RunOptions options{.baseline = sim::Baseline::kIfActivated, .sample_period = 0.01, .stop_early = true};
      std::unique_ptr<sim::HybridController> lone_hc, full_hc;
      options.lone_legs = true;
      const sim::EncounterResult lone = sim::RunEncounter(e.scenario, options, nullptr, &lone_hc);
      options.lone_legs = false;
      const sim::EncounterResult full = sim::RunEncounter(e.scenario, options, nullptr, &full_hc);
      SCOPED_TRACE(std::string(ModelName(model)) + " encounter " + std::to_string(i));
      activated += !full.activations.empty();
      // The simulator stopped where the tail began, before the arrival.
      tails += lone_hc->simulator().state().time < full_hc->simulator().state().time;
      EXPECT_EQ(lone.flight_time, full.flight_time);
      EXPECT_EQ(lone.baseline_flight_time, full.baseline_flight_time);
      EXPECT_EQ(lone.min_separation, full.min_separation);
      EXPECT_EQ(lone.min_separation_time, full.min_separation_time);
      EXPECT_EQ(lone.min_separation_3d, full.min_separation_3d);
      EXPECT_EQ(lone.near_mid_air_collision, full.near_mid_air_collision);
      EXPECT_EQ(lone.well_clear_lost, full.well_clear_lost);
      ASSERT_EQ(lone.activations.size(), full.activations.size());
      for (std::size_t a = 0; a < full.activations.size(); ++a) {
        EXPECT_EQ(lone.activations[a].on, full.activations[a].on);
        EXPECT_EQ(lone.activations[a].off, full.activations[a].off);
      }
      EXPECT_EQ(lone_hc->activations().size(), full_hc->activations().size());
      EXPECT_LE(lone.outside_envelope, full.outside_envelope);
      // The same time in each mode, but for the rounding of a sum split in two.
      for (const auto& [mode, seconds] : full.time_in_mode) EXPECT_NEAR(lone.time_in_mode.at(mode), seconds, 1e-9);
    }
    EXPECT_GE(activated, 3) << ModelName(model);
    EXPECT_GE(tails, 3) << ModelName(model);
  }
}

// The in-assumption campaign as the program runs it by default (seed 1, every default range,
// the drag-compensating maneuver with the shipped flight-condition table): no encounter of the
// first 1,000 comes closer than r_min. The same campaign with the purely kinematic boundary
// (WCERT 0, no inflation), right only for the kinematic vehicle, has violations: the 6-DOF
// quadrotor's attitude lag is what the table's reaction times cover.
//
// And every activation of those 1,000 comes no later than the guarded set promises, which a
// set too small for the encounter (built for a lower speed, without the reaction time's lift or
// without the inflation) breaks even where r_min is kept. The bound, from the controller's own
// estimate at activation (relative state p in the encounter frame, speed v), with tau the
// reaction time the set was lifted by (its own, from the table) and rho its inflation:
//   T(p) >= tau + (rho - depth - (C + tau) d) / v
// where T(p) = (y - Y_v(|x|)) / v is the closed form's time left before the maneuver must
// start (AvoidSet::TimeToManeuver, infinite beside K_h). Derivation: the set was built for
// s >= c, the speed c at its last confirmation rounded up, and its polygon contains
// K_h(s) (+) [0, s tau] e_y (+) disk(rho), whose upper boundary above x is at least
// Y_s(|x|) + s tau + rho; the activation came `depth` below it (0 at a continuous crossing). The
// boundary Y_v(x) rises with v at a rate below C = 2 sqrt(2 r / a) (dY/dv at fixed x is at most
// dy/dv = v (1 + cos^2 th) sin th / a <= 2 v sin th_c / a, with sin th_c = sqrt(2 a r) / v), so
// a speed that grew by d = max(v - c, 0) since the confirmation lowers the bound by (C + tau) d.
// No tolerance is needed beyond round-off (1e-9 s): the polygon stands outside the exact set.
TEST(CampaignTest, TheInAssumptionCampaignHasNoViolations) {
  CampaignParams p;
  p.wcert_table = Table();
  p.widened_wcert_tables = WidenedTables();
  p.Validate();
  std::atomic<long> next{0}, violations{0}, activations{0}, late{0}, tight{0};
  std::mutex mutex;
  auto work = [&] {
    for (long i; (i = next.fetch_add(1)) < 1000;) {
      const Encounter e = MakeEncounter(p, i);
      FlightDetails details;
      violations += Fly(e, details).violation ? 1 : 0;
      const std::vector<sim::ActivationRecord>& records = details.activations;
      const safety::SafetyParams& sp = e.scenario.hybrid.safety;
      ASSERT_EQ(sp.track.latency_mode, safety::LatencyMode::kPropagateByAge);  // tau is the WCERT alone
      const reach::AvoidSet avoid(sp.max_acceleration, sp.min_separation);
      const double C = 2.0 * std::sqrt(2.0 * sp.min_separation / sp.max_acceleration);
      for (const sim::ActivationRecord& on : records) {
        ++activations;
        const double rho = on.inflation;  // the entered set's (the risk budget's, at least sp.inflation)
        EXPECT_GE(rho, sp.inflation) << "encounter " << i;
        const double tau = on.reaction_time;  // the entered set's, from the table
        const double v = on.relative.velocity.norm();
        const double d = std::max(v - on.confirmed_speed, 0.0);
        const double bound = tau + (rho - on.depth - (C + tau) * d) / v;
        const double lead = avoid.TimeToManeuver(on.relative);
        EXPECT_GT(on.confirmed_speed, 0.0) << "encounter " << i;
        EXPECT_GE(on.set_speed, on.confirmed_speed) << "encounter " << i;
        if (bound > tau) ++tight;
        if (lead >= bound - 1e-9) continue;
        std::lock_guard<std::mutex> lock(mutex);
        if (++late <= 5) {
          ADD_FAILURE() << "encounter " << i << " at t = " << on.time << " s: " << lead << " s before the closed-form "
                        << "boundary, below the bound " << bound << " s (set for " << on.set_speed
                        << " m/s, confirmed at " << on.confirmed_speed << " m/s, now " << v << " m/s; depth "
                        << on.depth << " m)";
        }
      }
    }
  };
  std::thread other(work);
  work();
  other.join();
  EXPECT_EQ(violations.load(), 0);
  EXPECT_GT(activations.load(), 200);
  EXPECT_EQ(late.load(), 0) << "of " << activations.load() << " activations";
  // Not a vacuous bound: the drift and depth terms leave it above tau for nearly every activation
  // (331 of 332 when this was written; the slack's median is 0.40 s, its minimum 0.01 s).
  EXPECT_GT(tight.load(), activations.load() * 9 / 10);
  p.kinematic = true;
  p.wcert_table.reset();
  p.Validate();
  EXPECT_GT(Violations(p, 1000), 0);
}

// Encounter 38049 of the seed-1 campaign, one of the logic's losses of the 100,000-encounter
// campaign the checked exit was made for: a 27.4 m/s helicopter overtakes a 10.2 m/s
// quadrotor on its own course (17.2 m/s of closing, 1.3 m of miss). Eq. 6 runs the quadrotor
// ahead; the paper's exit rule ends the maneuver as soon as the range grows, the waypoint
// controller slows back to cruise in front of the helicopter, and the next activation starts
// decelerating and faster than cruise, from sets built outside the table's grid (14.0 m). The
// checked exit waits until slowing down is safe: r_min kept (38.3 m). (The widened sets, the
// default now, keep it with either exit: they start the maneuver earlier.)
TEST(CampaignTest, TheCheckedExitKeepsTheFormerLogicViolation) {
  CampaignParams p;
  p.wcert_table = Table();
  p.widened_wcert_tables = WidenedTables();
  p.Validate();
  EXPECT_FALSE(Fly(MakeEncounter(p, 38049)).violation);  // the default
  // The checked exit alone, with the disk offset the loss was found with.
  p.widen_separation = false;
  const EncounterRow checked = Fly(MakeEncounter(p, 38049));
  EXPECT_FALSE(checked.violation) << checked.min_separation << " m";
  EXPECT_LE(checked.activation_error_ratio, 1.0);  // the noise is inside the inflation
  p.checked_exit = false;
  const EncounterRow paper = Fly(MakeEncounter(p, 38049));
  EXPECT_TRUE(paper.violation) << paper.min_separation << " m";
  EXPECT_FALSE(paper.NoiseViolation());  // the logic's
  EXPECT_FALSE(paper.SideFlipViolation());
  EXPECT_GT(paper.outside_envelope, checked.outside_envelope);
}

// Encounter 50418, the other loss of the logic identified in the 100,000 encounters the checked
// exit was made for: a 27.8 m/s helicopter overtakes an 18.0 m/s quadrotor (9.8 m/s of closing).
// With the paper's exit rule and every start taken as in trim (and the disk offset it was found
// with), the quadrotor slows back to cruise in front of the helicopter and the next maneuver
// starts too late (11.4 m). Either fix keeps r_min on its own: the checked exit (33.8 m), or the
// out-of-trim reaction times (40.0 m), whose sets, built while the quadrotor accelerates, start
// the maneuver earlier.
TEST(CampaignTest, EitherFixKeepsTheFormerSlowOvertake) {
  CampaignParams p;
  p.wcert_table = Table();
  p.widened_wcert_tables = WidenedTables();
  p.widen_separation = false;
  p.checked_exit = false;
  p.Validate();
  const EncounterRow paper = Fly(MakeEncounter(p, 50418));
  EXPECT_TRUE(paper.violation) << paper.min_separation << " m";
  EXPECT_FALSE(paper.NoiseViolation());  // the logic's
  EXPECT_FALSE(paper.SideFlipViolation());
  p.checked_exit = true;
  const EncounterRow checked = Fly(MakeEncounter(p, 50418));
  EXPECT_FALSE(checked.violation) << checked.min_separation << " m";
  p.checked_exit = false;
  p.out_of_trim_tables = OutOfTrimTables();
  const EncounterRow out_of_trim = Fly(MakeEncounter(p, 50418));
  EXPECT_FALSE(out_of_trim.violation) << out_of_trim.min_separation << " m";
  p.checked_exit = true;
  p.widen_separation = true;  // the default
  EXPECT_FALSE(Fly(MakeEncounter(p, 50418)).violation);
}

// What the 100,000-encounter campaign still loses (6, each with one activation), and how a row
// tells it: in encounter 51163 (head-on at 72 m/s, 3.4 m of miss, 4.5 m of GPS sigma) the
// estimated relative state is within the set's inflation (the error of the miss it predicts is
// 0.66 of it), but on the other side of the helicopter's path: eq. 6 at the estimate dodges the
// other way than at the truth, and r_min is lost by 0.35 m. The row says so (side_flipped), and
// an encounter the maneuver keeps does not. This is the diagnosis of a known gap
// (docs/campaigns.md): a side choice robust to the estimate's error changes this test.
TEST(CampaignTest, TheDiskOffsetLosesToTheNoiseFlippingTheManeuversSide) {
  CampaignParams p;
  p.wcert_table = Table();
  p.widen_separation = false;
  const EncounterRow lost = Fly(MakeEncounter(p, 51163));
  EXPECT_TRUE(lost.violation);
  EXPECT_EQ(lost.activations, 1);
  EXPECT_LE(lost.activation_error_ratio, 1.0);
  EXPECT_TRUE(lost.side_flipped);
  EXPECT_TRUE(lost.SideFlipViolation());
  EXPECT_FALSE(lost.NoiseViolation());
  const EncounterRow kept = Fly(MakeEncounter(p, 38049));
  EXPECT_FALSE(kept.side_flipped);
}

// The six side flips of the 100,000-encounter campaign with the disk offset (51163 above, and
// five like it: near head-on or steep crossings with 3-11 m of miss, high GPS sigma, low a_max),
// flown with the widened sets, the default: each keeps r_min. The disk offset loses each.
TEST(CampaignTest, TheWidenedSetsKeepTheFormerSideFlips) {
  CampaignParams widened;
  widened.wcert_table = Table();
  widened.widened_wcert_tables = WidenedTables();
  CampaignParams offset = widened;
  offset.widen_separation = false;
  for (const long i : {51163L, 67087L, 72243L, 97215L, 98440L, 98679L}) {
    const EncounterRow kept = Fly(MakeEncounter(widened, i));
    EXPECT_FALSE(kept.violation) << "encounter " << i << ": " << kept.min_separation << " m";
    EXPECT_LE(kept.activation_error_ratio, 1.0) << "encounter " << i;
    EXPECT_TRUE(Fly(MakeEncounter(offset, i)).SideFlipViolation()) << "encounter " << i;
  }
  // A slow overtake (a 44 m/s helicopter, 21 m/s of closing) is below the widened set's braking
  // speed, so its set is the disk offset: widened, eq. 6 braked it into a 38 s chase the drag
  // lost (7.8 m); this way it passes at 69 m.
  const EncounterRow overtake = Fly(MakeEncounter(widened, 7243));
  EXPECT_FALSE(overtake.violation) << overtake.min_separation << " m";
}

// Encounter 373555 of the seed-1 million, the logic's one loss in its first 418,876 (v6): a
// 53 m/s helicopter closes at 41.5 m/s from 51 deg off the quadrotor's course. Eq. 6's heading
// runs the quadrotor ahead of it, nearly along its track; the closed form's vehicle could
// outrun it, the drag-limited one cannot (its top air speed at full thrust is 51 m/s), and the
// helicopter passed at 10.3 m, 28 s after the nominal closest approach, beyond the WCERT
// search's horizon. The drag-limited prediction sees it (eq. 6's heading passes at 9.6 m in
// the point mass) and flies a heading away from the helicopter's path instead.
TEST(CampaignTest, TheDragLimitedHeadingKeepsTheFormerChase) {
  CampaignParams p;
  p.wcert_table = Table();
  p.widened_wcert_tables = WidenedTables();
  p.Validate();
  FlightDetails details;
  const EncounterRow kept = Fly(MakeEncounter(p, 373555), details);
  EXPECT_FALSE(kept.violation) << kept.min_separation << " m";
  EXPECT_GT(kept.min_separation, 10.0 * p.min_separation);
  EXPECT_TRUE(kept.heading_replaced);
  ASSERT_FALSE(details.activations.empty());
  EXPECT_GT(std::abs(std::remainder(details.activations.front().heading - details.activations.front().closed_form_heading,
                                    2.0 * std::numbers::pi)),
            0.5);  // rad: a different maneuver, not a nudge
  p.drag_limited_heading = false;
  const EncounterRow lost = Fly(MakeEncounter(p, 373555));
  EXPECT_TRUE(lost.violation) << lost.min_separation << " m";
  EXPECT_FALSE(lost.NoiseViolation());  // the logic's
  EXPECT_FALSE(lost.heading_replaced);
}

// On the shipped tables, a widened set's reaction time is never below what any table of its
// r_min or a smaller one says at that node: the searched values mostly rise with r_min, but two
// nodes fall (at the top air speed, by 2-3 search steps), and the lookup takes the largest.
TEST(CampaignTest, AWidenedSetsReactionTimeCoversEveryTableBelowIt) {
  std::vector<std::shared_ptr<const safety::WcertTable>> tables = WidenedTables();
  ASSERT_GE(tables.size(), 2u);
  std::sort(tables.begin(), tables.end(), [](const auto& a, const auto& b) { return a->r_min < b->r_min; });
  safety::SafetyParams p;
  p.compensate_drag = true;
  p.widen_separation = true;
  p.wcert_table = Table();
  p.widened_wcert_tables = WidenedTables();
  const safety::WcertGrid& g = Table()->grid;
  int falls = 0;
  for (std::size_t n = 0; n < tables.size(); ++n) {
    const double inflation = tables[n]->r_min - p.min_separation;
    for (int i = 0; i < g.a_count(); ++i) {
      p.max_acceleration = g.a(i);
      for (int j = 0; j < g.v_count(); ++j) {
        // Below the widened set's braking speed the set is the disk offset, with no widened table.
        const bool braking = g.v(j) * g.v(j) <= 2.0 * g.a(i) * tables[n]->r_min;
        EXPECT_EQ(p.WidenedReactionTimeFor(g.v(j), 0.0, inflation).has_value(), !braking);
        if (braking) continue;
        for (int k = 0; k < g.s_count(); ++k) {
          const double wcert = p.WidenedReactionTimeFor(g.v(j), g.s(k), inflation).value().wcert;
          EXPECT_GE(wcert, Table()->At(i, j, k));
          for (std::size_t m = 0; m <= n; ++m) EXPECT_GE(wcert, tables[m]->At(i, j, k)) << tables[m]->r_min;
          const double below = n == 0 ? Table()->At(i, j, k) : tables[n - 1]->At(i, j, k);
          falls += tables[n]->At(i, j, k) < below - 1e-9 ? 1 : 0;
        }
      }
    }
  }
  EXPECT_GT(falls, 0);  // what makes the largest-below rule more than a formality
  EXPECT_LE(falls, 10);
}

// The paper's maneuver with the paper's table (at rest) on the same encounters: the violations
// are crossing and overtaking encounters in which the uncompensated cruise drag (9 m/s^2 at
// 28 m/s) eats a maneuver with a forward component, beyond what an at-rest WCERT covers. The
// drag-limited heading check (SafetyParams::drag_limited_heading) sees that drag, and with it
// the same maneuver and table lose fewer of them (2 and 0 of these 100).
TEST(CampaignTest, ThePapersManeuverAndTableDoNotCoverCruise) {
  CampaignParams paper = Params();
  paper.compensate_drag = false;
  paper.wcert_table = PaperTable();
  paper.widened_wcert_tables.clear();  // those are for the drag-compensating maneuver
  paper.out_of_trim_tables.clear();
  paper.drag_limited_heading = false;
  paper.Validate();
  CampaignParams checked = paper;
  checked.drag_limited_heading = true;
  const CampaignParams ours = Params();
  const long with_paper = Violations(paper, 100), with_ours = Violations(ours, 100);
  const long with_check = Violations(checked, 100);
  EXPECT_GT(with_paper, 0);
  EXPECT_LT(with_check, with_paper);
  EXPECT_EQ(with_ours, 0);
}

// The shipped table is what this code computes: two (a_max, v) columns over every air speed,
// recomputed. Never below it; a different build may differ in the last bits of a distance on
// r_min and so move a node by one search step (dt), which a shipped value may stand above.
TEST(CampaignTest, TheShippedTablesAreWhatTheCodeComputes) {
  std::vector<std::shared_ptr<const safety::WcertTable>> tables = {Table(), NmacTable()};
  // The smallest and the largest widened table (the others lie between them, node by node).
  const auto [smallest, largest] = std::minmax_element(
      WidenedTables().begin(), WidenedTables().end(), [](const auto& a, const auto& b) { return a->r_min < b->r_min; });
  tables.push_back(*smallest);
  tables.push_back(*largest);
  for (const auto& table : tables) {
    const safety::WcertTable& shipped = *table;
    SCOPED_TRACE("r_min " + std::to_string(shipped.r_min));
    ASSERT_TRUE(shipped.compensate_drag);
    ASSERT_GE(shipped.grid.s_max, 38.3);  // 28.3 m/s of cruise and 10 m/s of wind
    for (const auto& [i, j] : {std::pair<int, int>{0, 5}, std::pair<int, int>{shipped.grid.a_count() - 1, 9}}) {
      safety::WcertGrid g = shipped.grid;
      g.a_min = g.a_max = shipped.grid.a(i);
      g.v_min = g.v_max = shipped.grid.v(j);
      const safety::WcertTable t = wcert::ComputeWcertTable(
          shipped.configuration, g, shipped.dt, shipped.delay, 2, {}, wcert::WcertMethod::kFast,
          {shipped.directions, shipped.boundary_points, shipped.compensate_drag, shipped.max_wcert, shipped.r_min});
      // One-sided: a shipped value below what the code computes is a reaction time too short. One
      // search step above is tolerated (a table left conservative), no more.
      for (int k = 0; k < g.s_count(); ++k) {
        EXPECT_GE(shipped.At(i, j, k), t.At(0, 0, k) - 1e-9)
            << "a " << g.a_min << " v " << g.v_min << " air speed " << g.s(k);
        EXPECT_LE(shipped.At(i, j, k), t.At(0, 0, k) + shipped.dt + 1e-9)
            << "a " << g.a_min << " v " << g.v_min << " air speed " << g.s(k);
      }
    }
  }
  EXPECT_EQ(NmacTable()->r_min, sim::kNearMidAirCollision.horizontal);
}

// The same for the out-of-trim tables: the smallest start acceleration's (the one most sets
// out of trim take) and the 8 m/s^2 one's at the slowest closing speed (where a start out of
// trim needs the most: docs/wcert.md), one (a_max, v) column each.
TEST(CampaignTest, TheShippedOutOfTrimTablesAreWhatTheCodeComputes) {
  const auto& tables = OutOfTrimTables();
  ASSERT_GE(tables.size(), 2u);
  EXPECT_EQ(tables.front()->start_acceleration, 0.5);
  const auto braking =
      std::find_if(tables.begin(), tables.end(), [](const auto& t) { return t->start_acceleration == 8.0; });
  ASSERT_NE(braking, tables.end());
  for (const auto& [table, i, j] :
       {std::tuple{tables.front(), 0, 5}, std::tuple{*braking, (*braking)->grid.a_count() - 1, 0}}) {
    const safety::WcertTable& shipped = *table;
    SCOPED_TRACE("start acceleration " + std::to_string(shipped.start_acceleration));
    ASSERT_TRUE(shipped.compensate_drag);
    ASSERT_EQ(shipped.r_min, Table()->r_min);
    ASSERT_GE(shipped.grid.s_max, 38.3);
    safety::WcertGrid g = shipped.grid;
    g.a_min = g.a_max = shipped.grid.a(i);
    g.v_min = g.v_max = shipped.grid.v(j);
    wcert::WcertCoverage coverage{shipped.directions, shipped.boundary_points, shipped.compensate_drag,
                                  shipped.max_wcert, shipped.r_min, shipped.start_acceleration};
    const safety::WcertTable t = wcert::ComputeWcertTable(shipped.configuration, g, shipped.dt, shipped.delay, 2, {},
                                                          wcert::WcertMethod::kFast, coverage);
    for (int k = 0; k < g.s_count(); ++k) {
      EXPECT_GE(shipped.At(i, j, k), t.At(0, 0, k) - 1e-9)
          << "a " << g.a_min << " v " << g.v_min << " air speed " << g.s(k);
      EXPECT_LE(shipped.At(i, j, k), t.At(0, 0, k) + shipped.dt + 1e-9)
          << "a " << g.a_min << " v " << g.v_min << " air speed " << g.s(k);
    }
  }
}

// r_min at ASTM F3442's NMAC distance, with its own table and misses up to 400 m: on these 60
// encounters nothing comes within 152.4 m, where a third of them unmitigated do, and without the
// reaction times (the kinematic boundary alone) the same encounters do lose it. Not a guarantee:
// the 2,000-encounter campaign at this scale loses 0.5 % (docs/campaigns.md says which and why).
TEST(CampaignTest, AtTheNmacDistanceTheReactionTimesAreWhatKeepIt) {
  CampaignParams p;
  p.min_separation = sim::kNearMidAirCollision.horizontal;
  p.wcert_table = NmacTable();
  p.miss_distance = {-400.0, 400.0};
  p.fly_unmitigated = true;
  p.Validate();
  constexpr long kEncounters = 60;
  std::atomic<long> next{0}, violations{0}, activations{0}, unmitigated{0};
  auto work = [&] {
    for (long i; (i = next.fetch_add(1)) < kEncounters;) {
      const EncounterRow row = Fly(MakeEncounter(p, i));
      violations += row.violation ? 1 : 0;
      activations += row.activations > 0 ? 1 : 0;
      unmitigated += row.unmitigated_near_mid_air_collision;
      EXPECT_EQ(row.near_mid_air_collision, row.violation) << "encounter " << i;  // one altitude: the same event
    }
  };
  std::thread other(work);
  work();
  other.join();
  EXPECT_EQ(violations.load(), 0);
  EXPECT_GT(unmitigated.load(), kEncounters / 5);
  EXPECT_GT(activations.load(), unmitigated.load());
  p.kinematic = true;
  p.wcert_table.reset();
  p.fly_unmitigated = false;
  EXPECT_GT(Violations(p, kEncounters), 0);
}

// Past the grid's 145 m/s of closing speed the out-of-grid policy flies the edge's value plus
// one search step (WcertTable::Bound): the search itself at 175 m/s, for the smallest a_max
// (where a column rises most) and the paper's, over every air speed, needs no more.
TEST(CampaignTest, TheTablesPlateauHoldsBeyondItsGrid) {
  const safety::WcertTable& shipped = *Table();
  ASSERT_EQ(shipped.grid.v(shipped.grid.v_count() - 1), 145.0);
  for (const double a : {5.0, 14.0}) {
    safety::WcertGrid g = shipped.grid;
    g.a_min = g.a_max = a;
    g.v_min = g.v_max = 175.0;
    const safety::WcertTable t =
        wcert::ComputeWcertTable(shipped.configuration, g, shipped.dt, shipped.delay, 2, {}, wcert::WcertMethod::kFast,
                                 {shipped.directions, shipped.boundary_points, shipped.compensate_drag, shipped.max_wcert});
    for (int k = 0; k < g.s_count(); ++k) {
      const safety::WcertBound b = shipped.Bound(a, 175.0, g.s(k));
      EXPECT_TRUE(b.outside);
      EXPECT_GE(b.wcert, t.At(0, 0, k) - 1e-9) << "a " << a << " air speed " << g.s(k);
    }
  }
}

TEST(CampaignTest, SummaryFigures) {
  std::vector<EncounterRow> rows(4);
  for (int i = 0; i < 4; ++i) {
    rows[static_cast<std::size_t>(i)].draw.index = i;
    rows[static_cast<std::size_t>(i)].min_separation = 10.0 * (i + 1);
  }
  rows[0].violation = true;
  rows[1].activations = 1;  // used the safety mode, arrived 4 s late
  rows[1].flight_time = 30.0;
  rows[1].baseline_flight_time = 26.0;
  rows[1].navigation_delay = 4.0;
  rows[2].activations = 2;  // used it and did not arrive within the run: no delay to count
  rows[2].flight_time = -1.0;
  rows[2].baseline_flight_time = 26.0;
  const Summary s = Summarize(rows);
  EXPECT_EQ(s.encounters, 4);
  EXPECT_EQ(s.violations, 1);
  EXPECT_DOUBLE_EQ(s.violation_rate, 0.25);
  EXPECT_EQ(s.with_activation, 2);
  EXPECT_DOUBLE_EQ(s.mean_navigation_delay, 4.0 / 3.0);  // rows 0, 1, 3
  EXPECT_DOUBLE_EQ(s.mean_navigation_delay_active, 4.0);
  EXPECT_EQ(s.not_arrived, 1);
  EXPECT_DOUBLE_EQ(s.min_separation_min, 10.0);
  EXPECT_THROW(Summarize({}), std::invalid_argument);
}

// Flown unmitigated too, a row keeps its mitigated flight as it was and adds the same draw
// without avoidance: in the paper's geometry (both at one altitude, the quadrotor on its leg, the
// helicopter straight), its closest approach is the drawn miss distance.
TEST(CampaignTest, TheUnmitigatedFlightIsTheSameDrawWithoutAvoidance) {
  CampaignParams p = Params();
  p.wind_speed = {0.0, 0.0};  // a wind acting from t = 0 pushes the quadrotor off its line by metres
  CampaignParams both = p;
  both.fly_unmitigated = true;
  int avoided = 0;
  for (long i = 0; i < 6; ++i) {
    SCOPED_TRACE("encounter " + std::to_string(i));
    const EncounterRow alone = Fly(MakeEncounter(p, i)), row = Fly(MakeEncounter(both, i));
    EXPECT_EQ(alone.unmitigated_near_mid_air_collision, -1);
    EXPECT_EQ(alone.unmitigated_min_separation, -1.0);
    // Every column but the unmitigated ones is the mitigated flight's: unchanged.
    std::stringstream a(FormatRow(alone)), b(FormatRow(row));
    for (const RowField& f : RowFields()) {
      std::string x, y;
      std::getline(a, x, ',');
      std::getline(b, y, ',');
      if (f.name.substr(0, 12) != "unmitigated_") {
        EXPECT_EQ(x, y) << f.name;
      }
    }
    ASSERT_GE(row.unmitigated_near_mid_air_collision, 0);
    // Unmitigated and without wind, the quadrotor holds its line to millimetres (2.4 mm over
    // these six), and 10 ms samples at up to 100 m/s of closing land within 0.5 m of the closest
    // point, which at these misses (24 m and more) hides at most sqrt(24^2 + 0.5^2) - 24 = 5 mm.
    EXPECT_NEAR(row.unmitigated_min_separation, std::abs(row.draw.miss_distance), 0.01);
    EXPECT_EQ(row.unmitigated_near_mid_air_collision == 1,
              row.unmitigated_min_separation < sim::kNearMidAirCollision.horizontal);
    EXPECT_EQ(row.unmitigated_well_clear_lost, 1);  // every miss within 100 m
    EXPECT_TRUE(row.well_clear_lost);
    if (row.activations > 0) ++avoided;
  }
  EXPECT_GT(avoided, 0);
}

TEST(CampaignTest, SummaryPairsTheUnmitigatedFlights) {
  std::vector<EncounterRow> rows(10);
  for (int i = 0; i < 10; ++i) {
    EncounterRow& r = rows[static_cast<std::size_t>(i)];
    r.draw.index = i;
    r.min_separation = 30.0;
    r.near_mid_air_collision = i < 2;  // two NMACs with avoidance, eight lost well clear
    r.well_clear_lost = i < 8;
    if (i < 6) {  // six also flown unmitigated: four NMACs, all six lost well clear
      r.unmitigated_near_mid_air_collision = i < 4 ? 1 : 0;
      r.unmitigated_well_clear_lost = 1;
      r.unmitigated_min_separation = 100.0;
    }
  }
  const Summary s = Summarize(rows);
  EXPECT_EQ(s.near_mid_air_collisions, 2);
  EXPECT_EQ(s.well_clear_losses, 8);
  EXPECT_DOUBLE_EQ(s.near_mid_air_collision_rate.upper, ClopperPearson(2, 10).upper);
  EXPECT_EQ(s.unmitigated_encounters, 6);
  EXPECT_EQ(s.unmitigated_near_mid_air_collisions, 4);
  EXPECT_EQ(s.unmitigated_well_clear_losses, 6);
  // The ratios pair the rows flown both ways: 2 of 6 over 4 of 6, and 6 of 6 over 6 of 6.
  const Ratio nmac = RateRatio(2, 6, 4, 6), well_clear = RateRatio(6, 6, 6, 6);
  EXPECT_DOUBLE_EQ(s.near_mid_air_collision_risk_ratio.ratio, 0.5);
  EXPECT_DOUBLE_EQ(s.near_mid_air_collision_risk_ratio.lower, nmac.lower);
  EXPECT_DOUBLE_EQ(s.near_mid_air_collision_risk_ratio.upper, nmac.upper);
  EXPECT_DOUBLE_EQ(s.well_clear_risk_ratio.ratio, 1.0);
  EXPECT_DOUBLE_EQ(s.well_clear_risk_ratio.upper, well_clear.upper);
  rows.resize(6);
  for (EncounterRow& r : rows) r.unmitigated_near_mid_air_collision = r.unmitigated_well_clear_lost = -1;
  EXPECT_EQ(Summarize(rows).unmitigated_encounters, 0);
}

TEST(CampaignTest, ParametersAreChecked) {
  CampaignParams p = Params();
  p.quad_speed = {10.0, 5.0};
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = Params();
  p.helicopter_speed = {10.0, 140.0};  // beyond the table's 115 m/s of closing speed: flown by its policy
  EXPECT_NO_THROW(p.Validate());
  p.max_acceleration = {5.0, 16.0};  // beyond the table's 15 m/s^2: a setting it cannot serve
  try {
    p.Validate();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the WCERT table covers"), std::string::npos) << e.what();
  }
  p = Params();
  p.wcert_table.reset();
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = Params();
  p.min_separation = 152.4;  // the table is for 20 m
  try {
    p.Validate();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the WCERT table is for r_min 20"), std::string::npos) << e.what();
  }
  p.kinematic = true;
  p.wcert_table.reset();
  EXPECT_NO_THROW(p.Validate());
  p.min_separation = 0.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = Params(ModelKind::kRotorcraft);
  p.rotorcraft.reset();
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  EXPECT_THROW(ParseModel("glider"), std::invalid_argument);
  // Widened tables that do not fit name themselves.
  auto refused = [](const CampaignParams& q, const std::string& what) {
    try {
      q.Validate();
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  p = Params();
  p.widened_wcert_tables.push_back(Table());
  refused(p, "widened_wcert_tables[" + std::to_string(WidenedTables().size()) + "] is for r_min 20 m, not above");
  p = Params();
  p.compensate_drag = false;
  p.wcert_table = PaperTable();
  refused(p, "widened_wcert_tables[0] was computed for the drag-compensating maneuver");
  p = Params();
  p.widened_wcert_tables[1] = nullptr;
  refused(p, "widened_wcert_tables[1] is empty");
  // And out-of-trim tables.
  p = Params();
  p.out_of_trim_tables.push_back(Table());
  refused(p, "out_of_trim_tables[" + std::to_string(OutOfTrimTables().size()) + "] starts in trim");
  p = Params();
  p.out_of_trim_tables[0] = nullptr;
  refused(p, "out_of_trim_tables[0] is empty");
  p = Params();
  p.compensate_drag = false;
  p.wcert_table = PaperTable();
  p.widened_wcert_tables.clear();
  refused(p, "out_of_trim_tables[0] was computed for the drag-compensating maneuver, not the paper's one");
  auto narrow = std::make_shared<safety::WcertTable>(*OutOfTrimTables()[0]);
  narrow->grid.a_max = 10.0;
  p = Params();
  p.out_of_trim_tables[0] = narrow;
  refused(p, "out_of_trim_tables[0] covers a_max [5, 10] m/s^2, not [5, 15]");
}

}  // namespace
}  // namespace heliguard::campaign
