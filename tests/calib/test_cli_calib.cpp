#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "app/cli/commands.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::runCli;
const std::string kLla = "34.246048,108.909664,380";
}  // namespace

TEST(CliDetect, WritesOneFlagRowPerSample) {
  const auto out = test::scratchPath("flags.csv");
  const auto r = runCli({"detect", test::testData("lasergyro_150_290_10hz.txt"), "--detector-window", "10",
                         "--multiplier", "5", "--output", out});
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(test::readFile(out));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "time_s,statistic,threshold,stationary");
  int rows = 0, still = 0;
  while (std::getline(lines, line)) {
    ++rows;
    still += line.back() == '1';
  }
  EXPECT_EQ(rows, 1400);
  EXPECT_GT(still, 400);  // 180-220 s and 240-250 s are quiet: >= 50 s of 140 s
  EXPECT_LT(still, 1000);
  EXPECT_NE(r.out.find("segment      "), std::string::npos) << r.out;
  for (const char* d : {"glrt", "seed"}) {
    const auto g = runCli({"detect", test::testData("lasergyro_150_290_10hz.txt"), "--detector", d});
    EXPECT_EQ(g.code, 0) << g.err;
    EXPECT_NE(g.out.find(std::string("detector     ") + d), std::string::npos) << g.out;
  }
}

TEST(CliDetect, BadInputs) {
  auto r = runCli({"detect", test::testData("lasergyro_150_290_10hz.txt"), "--detector", "magic"});
  EXPECT_EQ(r.code, cli::kExitUsage);
  EXPECT_NE(r.err.find("--detector: expected variance, glrt or seed, got 'magic'"), std::string::npos) << r.err;
  r = runCli({"detect", test::testData("lasergyro_150_290_10hz.txt"), "--rest", "5"});
  EXPECT_EQ(r.code, cli::kExitUsage);
  EXPECT_NE(r.err.find("--rest: expected T0:T1"), std::string::npos) << r.err;
  r = runCli({"detect", test::scratchPath("missing.txt")});
  EXPECT_EQ(r.code, cli::kExitInput);
  EXPECT_NE(r.err.find("missing.txt: cannot open: No such file or directory"), std::string::npos) << r.err;
  r = runCli({"detect", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("examples:"), std::string::npos);
}

TEST(CliAlign, PsinsExcerptTextAndJson) {
  auto r = runCli({"align", test::testData("lasergyro_600_900_10hz.txt"), "--init-lla", kLla, "--window", "600:900"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("roll         0.363"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pitch        0.921"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("heading      90.74"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gyrocompass accepted"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("error budget"), std::string::npos) << r.out;
  r = runCli({"align", test::testData("lasergyro_600_900_10hz.txt"), "--init-lla", kLla, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"roll_deg\": 0.363", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"gyrocompass_used\": true"), std::string::npos) << r.out;
}

TEST(CliAlign, RefusalKeepsUserHeadingAndBadInputs) {
  // The disturbed 160-180 s stretch: gyrocompass refused, user heading 45 kept.
  auto r = runCli({"align", test::testData("lasergyro_150_290_10hz.txt"), "--init-lla", kLla, "--window",
                   "160:180", "--init-rpy", "0,0,45"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("heading      45.0000 deg   (user)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gyrocompass refused"), std::string::npos) << r.out;
  r = runCli({"align", test::testData("lasergyro_600_900_10hz.txt"), "--init-lla", kLla, "--window", "10:20"});
  EXPECT_EQ(r.code, cli::kExitInput);
  EXPECT_NE(r.err.find("fewer than 2 samples inside"), std::string::npos) << r.err;
  r = runCli({"align", test::testData("lasergyro_600_900_10hz.txt"), "--init-lla", kLla, "--window", "1:2", "--auto"});
  EXPECT_EQ(r.code, cli::kExitUsage);
  r = runCli({"align", test::testData("lasergyro_600_900_10hz.txt")});
  EXPECT_NE(r.err.find("missing required option --init-lla"), std::string::npos) << r.err;
  r = runCli({"align", "--help"});
  EXPECT_NE(r.out.find("examples:"), std::string::npos);
}

TEST(CliDetect, BiasCaptureSamplesAndAbort) {
  // 182-220 s of the excerpt is quiet (detector segment): a 200-sample (20 s at 10 Hz) capture completes there.
  auto r = runCli({"detect", test::testData("lasergyro_150_290_10hz.txt"), "--detector-window", "10",
                   "--multiplier", "5", "--capture", "200", "--capture-from", "185"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("capture      200 samples, 185."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("deg/s"), std::string::npos);
  // 60 s from 185 s runs into the disturbance after 220 s: aborted with the motion time.
  r = runCli({"detect", test::testData("lasergyro_150_290_10hz.txt"), "--detector-window", "10", "--multiplier",
              "5", "--capture", "60s", "--capture-from", "185"});
  EXPECT_EQ(r.code, cli::kExitInput);
  EXPECT_NE(r.err.find("capture aborted"), std::string::npos) << r.err;
  r = runCli({"detect", test::testData("lasergyro_150_290_10hz.txt"), "--capture", "1.5"});
  EXPECT_EQ(r.code, cli::kExitUsage);
}

TEST(CliAllan, WritesCurveAndRefusesShortInput) {
  // 20,000 samples of a still level unit with white noise at 100 Hz (200 s: the under-10-min warning).
  std::string text;
  unsigned state = 12345u;
  auto uniform = [&] {  // tiny LCG: deterministic, enough for a smoke test of the command
    state = state * 1103515245u + 12345u;
    return (static_cast<double>((state >> 8) & 0xffff) / 65536.0) - 0.5;
  };
  char line[200];
  for (int k = 1; k <= 20000; ++k) {
    std::snprintf(line, sizeof line, "%.2f %.9e %.9e %.9e %.9e %.9e %.9e\n", k * 0.01, 1e-5 * uniform(),
                  1e-5 * uniform(), 1e-5 * uniform(), 1e-4 * uniform(), 1e-4 * uniform(), -0.0980665 + 1e-4 * uniform());
    text += line;
  }
  const auto in = test::writeFile("allan_in.txt", text);
  const auto out = test::scratchPath("allan.csv");
  auto r = runCli({"allan", in, "--output", out});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: record is 200.0 s"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("N [deg/sqrt(h)]"), std::string::npos) << r.out;
  const std::string csv = test::readFile(out);
  EXPECT_EQ(csv.rfind("tau_s,m,terms,adev_gyro_x_rad_s", 0), 0u);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 30);  // 10 points a decade over 0.01 .. 50 s
  r = runCli({"allan", test::testData("lasergyro_150_290_10hz.txt")});
  EXPECT_EQ(r.code, cli::kExitInput);
  EXPECT_NE(r.err.find("needs at least 10000 samples, got 1400"), std::string::npos) << r.err;
  r = runCli({"allan", in, "--terms", "N,X"});
  EXPECT_EQ(r.code, cli::kExitUsage);
  EXPECT_NE(r.err.find("--terms: expected a list of Q, N, B, K, R, got 'X'"), std::string::npos) << r.err;
  r = runCli({"allan", "--help"});
  EXPECT_NE(r.out.find("examples:"), std::string::npos);
}

TEST(CliAlign, AutoWindowOnExcerpt) {
  // The 600-900 s excerpt at 10 Hz: the automatic window lies inside it and gives the same heading to
  // within the predicted sigma (0.4 deg).
  const auto r = runCli({"align", test::testData("lasergyro_600_900_10hz.txt"), "--init-lla", kLla, "--auto",
                         "--detector-window", "10", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"source\": \"auto\""), std::string::npos) << r.out;
  const auto at = r.out.find("\"heading_deg\": ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(std::stod(r.out.substr(at + 15)), 90.74, 0.4) << r.out;
}
