// WCERT tables: WCMMD on every cell, conservative lookup, out-of-grid errors, file round trip,
// truncated and edited files rejected.
#include <heliguard/wcert/compute_table.h>

#include <heliguard/reach/avoid_set.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace heliguard::wcert {
namespace {

namespace fs = std::filesystem;

safety::WcertGrid Coarse() { return {5.0, 15.0, 5.0, 50.0, 100.0, 25.0}; }  // 3 x 3 nodes

// The closed-form WCMMD at (a, v) for r = 20 m, written out here rather than taken from the
// code: the apex y(th_c) of eq. 7 is v sqrt(2 r / a) when v^2 > 2 a r; when v^2 <= 2 a r the
// maneuver can brake to a stop short of the circle, th_c = pi/2, and the apex is r + v^2 / (2a).
double ClosedFormWcmmd(double a, double v) {
  const double r = 20.0;
  return v * v > 2.0 * a * r ? v * std::sqrt(2.0 * r / a) : r + v * v / (2.0 * a);
}

// The recomputed WCMMD on every cell of a computed table (what the maps plot): the closed-form
// WCMMD plus the distance covered during WCERT and the delay; and the delay configuration shares
// the drag configuration's WCERT.
TEST(WcertTableTest, WcmmdIsTheClosedFormPlusTheReactionOnEveryCell) {
  const safety::WcertTable t = ComputeWcertTable(safety::WcertConfiguration::kRotationalInertiaDragDelay, Coarse(), 0.05, 2.0, 2);
  ASSERT_EQ(t.wcert.size(), 9u);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double a = t.grid.a(i), v = t.grid.v(j);
      EXPECT_GT(t.At(i, j), 0.0);
      EXPECT_NEAR(t.Wcmmd(i, j), ClosedFormWcmmd(a, v) + v * (t.At(i, j) + 2.0), 1e-9);
    }
  }
  // The delay configuration has the drag configuration's WCERT.
  const safety::WcertTable drag = ComputeWcertTable(safety::WcertConfiguration::kRotationalInertiaDrag, Coarse(), 0.05, 2.0, 1);
  EXPECT_EQ(drag.wcert, t.wcert);
  EXPECT_EQ(drag.delay, 0.0);
}

// Slow encounters, where braking is possible (v^2 <= 2 a r: up to v = 20 m/s at a = 10, 24.5 m/s
// at a = 15), and the ones just past it: the WCMMD is the braking distance plus r there, never
// less than r (v sqrt(2 r / a) would give 15.4 m at a = 5, v = 5), and it is continuous where the
// regimes meet (both give 2 r at v^2 = 2 a r).
TEST(WcertTableTest, WcmmdInTheBrakingRegime) {
  safety::WcertTable t;
  t.grid = {5.0, 15.0, 5.0, 5.0, 25.0, 5.0};  // 3 x 5 nodes
  t.delay = 0.0;
  t.configuration = safety::WcertConfiguration::kRotationalInertiaDrag;
  for (int n = 0; n < 15; ++n) t.wcert.push_back(0.05 * n);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 5; ++j) {
      const double a = t.grid.a(i), v = t.grid.v(j);
      const double expected = ClosedFormWcmmd(a, v) + v * t.At(i, j);
      EXPECT_NEAR(t.Wcmmd(i, j), expected, 1e-9) << "a " << a << " v " << v;
      EXPECT_NEAR(t.Wcmmd(i, j), reach::AvoidSet(a, 20.0).Wcmmd(v) + v * t.At(i, j), 1e-9) << "a " << a << " v " << v;
      EXPECT_GE(t.Wcmmd(i, j), 20.0);
    }
  }
  EXPECT_NEAR(ClosedFormWcmmd(10.0, 20.0), 40.0, 1e-12);
  EXPECT_NEAR(ClosedFormWcmmd(10.0, 20.0 + 1e-9), 40.0, 1e-6);
}

safety::WcertTable Synthetic() {
  safety::WcertTable t;
  t.grid = Coarse();
  t.wcert = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  return t;
}

// A flight-condition table: the air speed is a third axis of the conservative lookup, and the
// file round-trips with what the nodes are the worst of.
TEST(WcertTableTest, TheAirSpeedAxisIsLookedUpConservativelyAndRoundTrips) {
  safety::WcertTable t;
  t.grid = {5.0, 15.0, 10.0, 50.0, 100.0, 50.0, 0.0, 20.0, 10.0};  // 2 x 2 x 3 nodes
  t.directions = 12;
  t.boundary_points = 3;
  t.compensate_drag = true;
  t.wcert = {0.1, 0.9, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0, 1.1, 1.2};
  EXPECT_EQ(t.At(0, 1, 2), 0.5);
  EXPECT_EQ(t.Lookup(5.0, 50.0, 0.0), 0.1);
  EXPECT_EQ(t.Lookup(5.0, 50.0, 5.0), 0.9);   // between air-speed nodes: the larger
  // The air speed is a bound: the 0.9 s at 10 m/s counts at 20 m/s too, above the 0.2 s there.
  EXPECT_EQ(t.Lookup(5.0, 50.0, 20.0), 0.9);
  EXPECT_EQ(t.Lookup(5.0, 100.0, 20.0), 0.5);
  EXPECT_EQ(t.Lookup(10.0, 75.0, 5.0), 1.1);  // the largest of the eight around it
  EXPECT_THROW(t.Lookup(5.0, 50.0, 20.5), std::out_of_range);
  EXPECT_THROW(t.Lookup(5.0, 50.0, -0.1), std::out_of_range);
  EXPECT_NE(t.Case().find("drag-compensating"), std::string::npos);

  const fs::path dir = fs::temp_directory_path() / ("heliguard_wcert_axis_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::create_directories(dir);
  t.Write(dir / "t.csv", dir / "t.json");
  const safety::WcertTable back = safety::WcertTable::Read(dir / "t.json");
  EXPECT_EQ(back.wcert, t.wcert);
  EXPECT_EQ(back.grid.s_count(), 3);
  EXPECT_EQ(back.directions, 12);
  EXPECT_EQ(back.boundary_points, 3);
  EXPECT_TRUE(back.compensate_drag);
  fs::remove_all(dir);
}

// Air speeds above 0 with one heading would not cover the air velocity's direction.
TEST(WcertTableTest, ACruiseGridNeedsHeadings) {
  safety::WcertGrid g = Coarse();
  g.s_max = 10.0;
  EXPECT_THROW(ComputeWcertTable(safety::WcertConfiguration::kRotationalInertiaDrag, g, 0.05, 0.0, 1), std::invalid_argument);
  g.s_min = -5.0;
  EXPECT_THROW(g.Validate(), std::invalid_argument);
}

TEST(WcertTableTest, AThrowingProgressCallbackStopsTheWorkersAndPropagates) {
  EXPECT_THROW(ComputeWcertTable(safety::WcertConfiguration::kRotationalInertia, Coarse(), 0.02, 0.0, 2,
                                 [](int, int) { throw std::runtime_error("stop"); }),
               std::runtime_error);
}

TEST(WcertTableTest, LookupIsConservativeAndRefusesToExtrapolate) {
  const safety::WcertTable t = Synthetic();
  EXPECT_EQ(t.Lookup(5.0, 50.0), 0.1);     // a node: its own value
  EXPECT_EQ(t.Lookup(7.5, 60.0), 0.5);     // between nodes: the largest of the four
  EXPECT_EQ(t.Lookup(10.0, 60.0), 0.5);    // on an a-node, between v nodes: the larger of two
  EXPECT_EQ(t.Lookup(10.0, 80.0), 0.6);
  EXPECT_EQ(t.Lookup(15.0, 100.0), 0.9);
  EXPECT_THROW(t.Lookup(4.9, 60.0), std::out_of_range);
  EXPECT_THROW(t.Lookup(10.0, 100.5), std::out_of_range);
  EXPECT_THROW(t.Lookup(NAN, 60.0), std::out_of_range);
}

// Outside the grid, what flies (WcertTable::Bound): the edge's value, grown by the table's own
// rise over its last step toward that edge when it rises there, per step beyond, and by one
// search step (dt = 0.05 s); inside, the lookup itself.
TEST(WcertTableTest, OutsideTheGridTheBoundExtendsTheEdgesRise) {
  const safety::WcertTable t = Synthetic();  // a 10: 0.4, 0.5, 0.6 at v 50, 75, 100
  ASSERT_EQ(t.dt, 0.05);
  const safety::WcertBound inside = t.Bound(10.0, 60.0);
  EXPECT_EQ(inside.wcert, 0.5);
  EXPECT_FALSE(inside.outside);
  const safety::WcertBound above = t.Bound(10.0, 125.0);  // one step beyond: 0.6 + 0.1, + dt
  EXPECT_NEAR(above.wcert, 0.75, 1e-12);
  EXPECT_TRUE(above.outside);
  EXPECT_NEAR(t.Bound(10.0, 112.5).wcert, 0.7, 1e-12);
  // Below v_min the table falls toward the edge (0.5 at 75, 0.4 at 50): the edge's value, + dt.
  const safety::WcertBound below = t.Bound(10.0, 20.0);
  EXPECT_NEAR(below.wcert, 0.45, 1e-12);
  EXPECT_TRUE(below.outside);
  EXPECT_EQ(t.Bound(10.0, NAN).wcert, t.max_wcert);
  EXPECT_TRUE(t.Bound(10.0, INFINITY).outside);
  EXPECT_THROW(t.Bound(16.0, 60.0), std::out_of_range);  // a_max is a setting, not data

  // The air-speed axis: values a-major, then v, then air speed (0, 10, 20 m/s).
  safety::WcertTable s;
  s.grid = {5.0, 15.0, 10.0, 50.0, 100.0, 50.0, 0.0, 20.0, 10.0};
  s.directions = 12;
  s.wcert = {0.1, 0.9, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0, 1.1, 1.2};
  // v 100 at a 5: 0.3, 0.4, 0.5 (bounds 0.3, 0.4, 0.5); 5 m/s beyond: 0.5 + 0.1 / 2, + dt.
  EXPECT_NEAR(s.Bound(5.0, 100.0, 25.0).wcert, 0.6, 1e-12);
  EXPECT_TRUE(s.Bound(5.0, 100.0, 25.0).outside);
  // v 50: the bound is 0.9 from 10 m/s on, no rise at the edge.
  EXPECT_NEAR(s.Bound(5.0, 50.0, 40.0).wcert, 0.95, 1e-12);
  // Beyond both: each axis's rise at the corner, added. In v the bound falls toward the edge
  // (0.9 at 50 m/s, 0.5 at 100): none; in air speed 0.1 per 10 m/s, for 10 m/s.
  EXPECT_NEAR(s.Bound(5.0, 150.0, 30.0).wcert, 0.5 + 0.1 + 0.05, 1e-12);
  EXPECT_FALSE(s.Bound(5.0, 100.0, 20.0).outside);
}

class TableFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("heliguard_wcert_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    Synthetic().Write(dir_ / "t.csv", dir_ / "t.json");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Read(const std::string& name) {
    std::ifstream in(dir_ / name);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  void WriteFile(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  void ExpectRejected(const std::string& reason) {
    try {
      safety::WcertTable::Read(dir_ / "t.json");
      ADD_FAILURE() << "accepted";
    } catch (const safety::WcertTableError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  }
  fs::path dir_;
};

TEST_F(TableFile, RoundTrips) {
  const safety::WcertTable t = safety::WcertTable::Read(dir_ / "t.json");
  EXPECT_EQ(t.wcert, Synthetic().wcert);
  EXPECT_EQ(t.grid.a_count(), 3);
}

TEST_F(TableFile, TruncatedCsvIsRejected) {
  const std::string csv = Read("t.csv");
  WriteFile("t.csv", csv.substr(0, csv.size() / 2));
  ExpectRejected("does not match its checksum");
}

TEST_F(TableFile, EditedValueIsRejected) {
  std::string csv = Read("t.csv");
  csv.replace(csv.find("0.5"), 3, "0.4");
  WriteFile("t.csv", csv);
  ExpectRejected("does not match its checksum");
}

TEST_F(TableFile, ExtraRowsAreRejected) {
  // Re-write with a consistent checksum but a row the grid does not have.
  safety::WcertTable t = Synthetic();
  t.Write(dir_ / "t.csv", dir_ / "t.json");
  std::string csv = Read("t.csv") + "20,50,0.1,1\n";
  WriteFile("t.csv", csv);
  std::string json = Read("t.json");
  // Recompute the checksum the way Write() does (FNV-1a 64 of the CSV text, from the tables' basis).
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : csv) h = (h ^ c) * 1099511628211ULL;
  const auto at = json.find("\"fnv1a64\": \"") + 12;
  json.replace(at, json.find('"', at) - at, std::to_string(h));
  WriteFile("t.json", json);
  ExpectRejected("rows beyond the grid");
}

TEST_F(TableFile, MissingMetadataFieldIsRejected) {
  std::string json = Read("t.json");
  json.replace(json.find("\"dt_s\""), 6, "\"dt__\"");
  WriteFile("t.json", json);
  ExpectRejected("missing or mistyped field");
}

}  // namespace
}  // namespace heliguard::wcert
