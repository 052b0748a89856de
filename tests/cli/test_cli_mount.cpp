// --mount-rpy on `process` and `export`, and `simulate --mount-rpy/--sensor-frame`: a unit simulated at
// 2 deg pitch and 5 deg yaw on the cart, processed through the command line as a user would.

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "core/nav/units.hpp"
#include "core/sim/presets.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;
using test::runCli;

namespace {
// Two laps of the rectangle (116 s, 60 m) with wheel vibration, the unit mounted 0, 2, 5 deg.
const std::string& mountedRun() {
  static const std::string path = [] {
    const std::string p = test::scratchPath("cli_mounted_rectangle.txt");
    const auto r = runCli({"simulate", "--scenario", "rectangle", "--laps", "2", "--vibration", "cart", "--seed", "4",
                           "--mount-rpy", "0,2,5", "--output", p});
    EXPECT_EQ(r.code, 0) << r.err;
    return p;
  }();
  return path;
}

const std::vector<std::string> kStart = {"--format", "increments", "--init-lla", "40.752169,-89.672332,250"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// "mount        roll R  pitch P +- SP  yaw Y +- SY deg (estimated, 1-sigma)" from the summary.
bool parseEstimate(const std::string& out, double& pitch, double& sp, double& yaw, double& sy) {
  const auto at = out.find("mount        roll");
  if (at == std::string::npos) return false;
  double roll = 0.0;
  return std::sscanf(out.c_str() + at, "mount        roll %lf  pitch %lf +- %lf  yaw %lf +- %lf", &roll, &pitch, &sp,
                     &yaw, &sy) == 5;
}
}  // namespace

TEST(CliMount, AutoEstimatesPitchAndYawWithTheirSigma) {
  const auto r = runCli(with({"process", mountedRun(), "--aiding", "zupt+nhc", "--mount-rpy", "auto"}, kStart));
  ASSERT_EQ(r.code, 0) << r.err;
  double pitch = 0, sp = 0, yaw = 0, sy = 0;
  ASSERT_TRUE(parseEstimate(r.out, pitch, sp, yaw, sy)) << r.out;
  std::printf("2 laps, mounted 0,2,5: estimated pitch %.3f +- %.3f, yaw %.3f +- %.3f deg\n", pitch, sp, yaw, sy);
  // Within 3 sigma of the axis the accelerometers integrate along: the mount plus the triad's own
  // misalignment (x leaning M_zx towards z reads as pitch, M_yx towards y as -yaw; docs/aiding.md),
  // and the sigma a real figure (the prior is 10 deg).
  const Eigen::Matrix3d m = sim::imuPreset("imu300cc")->accel.misalignment;
  EXPECT_NEAR(pitch, 2.0 + units::radToDeg(m(2, 0)), 3.0 * sp);
  EXPECT_NEAR(yaw, 5.0 - units::radToDeg(m(1, 0)), 3.0 * sy);
  EXPECT_LT(sp, 1.0);
  EXPECT_LT(sy, 1.0);
}

TEST(CliMount, GivenMountShowsInTheExportHeaderAndSummary) {
  const std::string csv = test::scratchPath("cli_mounted_export.csv");
  const auto r = runCli(with({"export", mountedRun(), "--aiding", "zupt+nhc", "--mount-rpy", "0,2,5", "--csv", csv}, kStart));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(test::readFile(csv).find("# settings.mount_rpy_deg = 0, 2, 5 (the IMU's attitude on the vehicle"),
            std::string::npos);
  EXPECT_NE(r.out.find("mount        roll 0.000  pitch 2.000  yaw 5.000 deg"), std::string::npos) << r.out;
}

TEST(CliMount, BadValuesAreUsageErrors) {
  auto code = [&](const std::vector<std::string>& extra) {
    return runCli(with(with({"process", mountedRun()}, kStart), extra));
  };
  const auto auto_without_nhc = code({"--aiding", "zupt", "--mount-rpy", "auto"});
  EXPECT_EQ(auto_without_nhc.code, 2);
  EXPECT_NE(auto_without_nhc.err.find("--mount-rpy auto needs --aiding zupt+nhc"), std::string::npos);
  EXPECT_EQ(code({"--mount-rpy", "1,2"}).code, 2);
  EXPECT_EQ(code({"--mount-rpy", "1,2,abc"}).code, 2);
  EXPECT_EQ(code({"--mount-rpy", "0,400,0"}).code, 2);
  EXPECT_EQ(runCli({"simulate", "--scenario", "static", "--sensor-frame", "up", "--output", test::scratchPath("x.txt")}).code, 2);
}

TEST(CliMount, ZUpSimulationReadsPlusOneGOnZ) {
  const std::string p = test::scratchPath("cli_zup_static.csv");
  const auto r = runCli({"simulate", "--scenario", "static", "--duration", "2", "--imu", "ideal", "--sensor-frame", "z-up",
                         "--format", "csv", "--output", p});
  ASSERT_EQ(r.code, 0) << r.err;
  // The z specific force of the last row: +g, where a forward-right-down unit reads -g.
  const auto rows = test::lines(test::readFile(p));
  ASSERT_GT(rows.size(), 2u);
  std::size_t header = 0;
  while (header < rows.size() && rows[header].rfind('#', 0) == 0) ++header;
  std::vector<std::string> names, values;
  for (auto* v : {&names, &values}) {
    std::stringstream ss(v == &names ? rows[header] : rows.back());
    for (std::string f; std::getline(ss, f, ',');) v->push_back(f);
  }
  std::size_t az = 0;
  while (az < names.size() && names[az].rfind("accel_z", 0) != 0) ++az;
  ASSERT_LT(az, values.size()) << rows[header];
  EXPECT_NEAR(std::stod(values[az]), 9.80, 0.01) << names[az];
}

TEST(CliMount, ZUpSensorWithAxesMapProcessesExactlyAsForwardRightDown) {
  // Negating two axes is exact in floating point, so a z-up recording read with --axes x,-y,-z and the
  // same unit recorded forward-right-down give the same solution to the last bit (mounted 0,2,5 here,
  // to exercise both rotations; an ideal unit, pure INS, so every difference would show).
  auto solve = [](const std::string& frame, const std::vector<std::string>& axes) {
    const std::string in = test::scratchPath("cli_axes_" + frame + ".txt");
    const std::string out = test::scratchPath("cli_axes_" + frame + ".csv");
    const auto sim = runCli({"simulate", "--scenario", "seed_push", "--imu", "ideal", "--mount-rpy", "0,2,5",
                             "--sensor-frame", frame, "--output", in});
    EXPECT_EQ(sim.code, 0) << sim.err;
    const auto r = runCli(with(with({"process", in, "--mount-rpy", "0,2,5", "--output", out}, kStart), axes));
    EXPECT_EQ(r.code, 0) << r.err;
    return test::readFile(out);
  };
  const std::string frd = solve("frd", {});
  const std::string zup = solve("z-up", {"--axes", "x,-y,-z"});
  ASSERT_GT(frd.size(), 1000u);
  EXPECT_EQ(frd, zup);
}
