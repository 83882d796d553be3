// Value functions: multilinear queries (exact on multilinear data), periodic wrapping, NaN
// outside, and the file format's round trip and its refusals.
#include <heliguard/reach/hj/games.h>
#include <heliguard/reach/hj/value_function.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

namespace {

namespace hj = heliguard::reach::hj;
namespace fs = std::filesystem;

hj::Grid PlaneGrid() { return hj::Grid({{-2.0, 3.0, 11, false}, {0.0, 2.0 * std::numbers::pi, 16, true}}); }

// A linear function of x and a constant in the periodic angle: the interpolant and the central
// differences reproduce it exactly (to rounding), anywhere in the box.
TEST(HjValueFunctionTest, InterpolationIsExactOnLinearData) {
  const hj::Grid grid = PlaneGrid();
  const hj::ValueFunction v(grid, hj::Sample(grid, [](const double* x) { return 2.0 * x[0] - 1.0; }), 1.5, "plane",
                            "none");
  for (const double x0 : {-2.0, -1.37, 0.0, 2.49, 3.0}) {
    for (const double angle : {0.0, 1.0, 6.2, 7.5, -3.0}) {
      const double x[2] = {x0, angle};
      double g[2];
      EXPECT_NEAR(v.GradientAt(x, g), 2.0 * x0 - 1.0, 1e-12);
      EXPECT_NEAR(g[0], 2.0, 1e-12);
      EXPECT_NEAR(g[1], 0.0, 1e-12);
    }
  }
  const double outside[2] = {3.01, 0.0};
  double g[2];
  EXPECT_TRUE(std::isnan(v.ValueAt(outside)));
  EXPECT_TRUE(std::isnan(v.GradientAt(outside, g)));
  EXPECT_TRUE(std::isnan(g[0]));
}

// On the periodic axis the interpolant between the last node and the first wraps: halfway
// between them it is the mean of their values.
TEST(HjValueFunctionTest, PeriodicAxesWrap) {
  const hj::Grid grid = PlaneGrid();
  const hj::ValueFunction v(grid, hj::Sample(grid, [](const double* x) { return std::sin(x[1]); }), 0.0, "sine", "");
  const double last = grid.Coordinate(1, 15), step = grid.spacing(1);
  const double x[2] = {0.0, last + 0.5 * step};
  EXPECT_NEAR(v.ValueAt(x), 0.5 * (std::sin(last) + std::sin(0.0)), 1e-12);
  const double turned[2] = {0.0, last + 0.5 * step - 4.0 * std::numbers::pi};
  EXPECT_NEAR(v.ValueAt(turned), v.ValueAt(x), 1e-12);
}

class HjValueFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("heliguard_hj_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  void Write(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  // The error Load gives for `bytes`, or "loaded".
  std::string LoadError(const std::string& bytes) {
    const fs::path p = dir_ / "bad.hjv";
    Write(p, bytes);
    try {
      hj::ValueFunction::Load(p);
    } catch (const hj::ValueFunctionError& e) {
      return e.what();
    }
    return "loaded";
  }

  fs::path dir_;
};

TEST_F(HjValueFileTest, SaveAndLoadKeepEveryBit) {
  const hj::Grid grid({{-6.0, 20.0, 9, false}, {-10.0, 10.0, 7, false}, {0.0, 2.0 * std::numbers::pi, 8, true}});
  const hj::ValueFunction v(grid, hj::DiskTarget(grid, 5.0), 2.8, "air3d, capture radius 5 m",
                            "eno2-rk2-global-cfl0.75");
  const fs::path p = dir_ / "air3d.hjv";
  v.Save(p);
  EXPECT_FALSE(fs::exists(dir_ / "air3d.hjv.tmp"));
  const hj::ValueFunction back = hj::ValueFunction::Load(p);
  EXPECT_TRUE(back.grid() == v.grid());
  EXPECT_EQ(back.values(), v.values());
  EXPECT_EQ(back.horizon(), 2.8);
  EXPECT_EQ(back.description(), v.description());
  EXPECT_EQ(back.scheme(), v.scheme());
}

TEST_F(HjValueFileTest, DamagedFilesAreRefusedByWhatIsWrong) {
  const hj::Grid grid = PlaneGrid();
  const hj::ValueFunction v(grid, hj::Sample(grid, [](const double* x) { return x[0]; }), 1.0, "plane", "none");
  const fs::path p = dir_ / "plane.hjv";
  v.Save(p);
  const std::string good = Read(p);
  const std::size_t data = good.find("data:\n") + 6;

  EXPECT_NE(LoadError(good.substr(0, good.size() - 3)).find("truncated"), std::string::npos);
  EXPECT_NE(LoadError(good + "x").find("bytes after its data"), std::string::npos);
  std::string edited = good;
  edited[data + 17] = static_cast<char>(edited[data + 17] ^ 0x01);
  EXPECT_NE(LoadError(edited).find("checksum"), std::string::npos);
  EXPECT_NE(LoadError("something else\n").find("not a value-function file"), std::string::npos);
  std::string nodes = good;
  nodes.replace(nodes.find("nodes: 176"), 10, "nodes: 175");
  EXPECT_NE(LoadError(nodes).find("not the axes' product"), std::string::npos);
  std::string axis = good;
  axis.replace(axis.find(" periodic"), 9, " circular");
  EXPECT_NE(LoadError(axis).find("neither bounded nor periodic"), std::string::npos);
  std::string horizon = good;
  horizon.replace(horizon.find("horizon: 1"), 10, "horizon: x");
  EXPECT_NE(LoadError(horizon).find("horizon \"x\" is not a finite number"), std::string::npos);
  EXPECT_NE(LoadError(good.substr(0, data - 6)).find("ends inside its header"), std::string::npos);
  try {
    hj::ValueFunction::Load(dir_ / "missing.hjv");
    ADD_FAILURE() << "a missing file loaded";
  } catch (const hj::ValueFunctionError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(HjValueFunctionTest, BadValuesAreRefused) {
  const hj::Grid grid = PlaneGrid();
  EXPECT_THROW(hj::ValueFunction(grid, std::vector<double>(3), 0.0, "", ""), std::invalid_argument);
  std::vector<double> values(grid.size());
  values[4] = std::nan("");
  EXPECT_THROW(hj::ValueFunction(grid, values, 0.0, "", ""), std::invalid_argument);
  values[4] = 0.0;
  EXPECT_THROW(hj::ValueFunction(grid, values, 0.0, "two\nlines", ""), std::invalid_argument);
}

}  // namespace
