#include <gtest/gtest.h>

#include <sstream>

#include "app/cli/commands.hpp"
#include "core/io/csv_writer.hpp"
#include "tests/io/dmu_test_stream.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::runCli;
using test::lines;
// A still, level GyroView log (Crossbow +1 g on z), 207 Hz.
std::string gyroviewLog(int rows, const std::string& extra_row = "") {
  std::string s = "h1\nh2\nh3\nh4\nh5\nh6\nh7\nh8\n";
  for (int k = 0; k < rows; ++k) {
    char line[128];
    std::snprintf(line, sizeof line, "%.6f 0.5 0 -0.5 0 0 1.0 25.0 %d\n", k / 207.0, 60000 - 6115 * k % 65536);
    s += line;
    if (k == 2) s += extra_row;
  }
  return s;
}
}  // namespace

TEST(CliConvert, GyroViewToTheSampleTable) {
  const auto input = test::writeFile("conv_gv.txt", gyroviewLog(10));
  const auto output = test::scratchPath("conv_gv.csv");
  const auto r = runCli({"convert", input, "--output", output});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto l = lines(test::readFile(output));
  ASSERT_EQ(l.size(), 11u);
  EXPECT_EQ(l[0], kSampleCsvHeader);
  // 0.5 deg/s = 0.00872664625997 rad/s; +1 g Crossbow = -9.80665 m/s^2; flags 16 = rates from the source.
  EXPECT_EQ(l[1], "0.000000000,0.00872664625997,0,-0.00872664625997,0,0,-9.80665,25.000,16");
  EXPECT_EQ(r.out, "converted    10 samples over 0.048 s, 0 rejected, 0 warnings\n");
}

TEST(CliConvert, DmuBytesWithRanges) {
  const auto bytes = test::testStream(0, 5);
  const auto input = test::writeFile("conv.dmu", std::string(bytes.begin(), bytes.end()));
  const auto output = test::scratchPath("conv_dmu.csv");
  const auto r = runCli({"convert", input, "--format", "dmu", "--rate-range", "200", "--accel-range", "4", "--output", output});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto l = lines(test::readFile(output));
  ASSERT_EQ(l.size(), 6u);
  // Packet 0: x rate 100 counts x 200 x 1.5 / 32768 deg/s = 0.0159783... rad/s; z accel 10923 counts at 4 g
  // = 2.0000610 g -> -19.6139 m/s^2; flags 48 = rates + raw counts.
  double t, gx, gy, gz, ax, ay, az, temp;
  unsigned flags;
  ASSERT_EQ(std::sscanf(l[1].c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%u", &t, &gx, &gy, &gz, &ax, &ay, &az, &temp,
                        &flags),
            9);
  EXPECT_NEAR(gx, 100 * 200 * 1.5 / 32768.0 * units::kRadPerDeg, 1e-12);
  EXPECT_NEAR(az, -10923 * 4 * 1.5 / 32768.0 * 9.80665, 1e-9);
  EXPECT_NEAR(temp, 31.12, 5e-3);
  EXPECT_EQ(flags, 48u);
}

TEST(CliConvert, BadInputIsReportedAndPoliciesApply) {
  const auto input = test::writeFile("conv_bad.txt", gyroviewLog(6, "0.0150 0 0 0 zz 0 1 25 1\n"));
  const auto output = test::scratchPath("conv_bad.csv");
  auto r = runCli({"convert", input, "--output", output});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "strapdown convert: " + input + ":12: column 5: not a number: 'zz'\n");
  EXPECT_EQ(r.out, "converted    6 samples over 0.029 s, 1 rejected, 0 warnings\n");
  const std::string whole = test::readFile(output);
  r = runCli({"convert", input, "--output", output, "--on-error", "stop"});
  EXPECT_EQ(r.code, cli::kExitInput);
  // A failed command leaves no half file: the first run's output (header + 6 rows) is still there whole,
  // not the three rows read before the bad line (docs/cli.md, "Outputs").
  EXPECT_EQ(test::readFile(output), whole);
  EXPECT_EQ(lines(whole).size(), 7u);
}

TEST(CliConvert, UsageAndInputErrors) {
  const auto input = test::writeFile("conv_u.txt", gyroviewLog(4));
  auto r = runCli({"convert", input});
  EXPECT_EQ(r.code, cli::kExitUsage);
  EXPECT_NE(r.err.find("missing required option --output"), std::string::npos) << r.err;
  r = runCli({"convert", input, "--output", "x", "--to", "xml"});
  EXPECT_EQ(r.code, cli::kExitUsage);
  EXPECT_NE(r.err.find("--to: expected csv, gyroview, increments or dmu, got 'xml'"), std::string::npos) << r.err;
  r = runCli({"convert", input, "--output", "x", "--accel-sign", "up"});
  EXPECT_NE(r.err.find("--accel-sign: expected default, negated or specific-force, got 'up'"), std::string::npos);
  r = runCli({"convert", input, "--output", "x", "--rate-range", "-5"});
  EXPECT_NE(r.err.find("--rate-range: must be positive"), std::string::npos) << r.err;
  r = runCli({"convert", input, "--output", "x", "--format", "xml"});
  EXPECT_EQ(r.code, cli::kExitUsage);
  const auto unsure = test::writeFile("conv_unsure.txt", "1 2 3\n");
  r = runCli({"convert", unsure, "--output", test::scratchPath("u.csv")});
  EXPECT_EQ(r.code, cli::kExitInput);
  EXPECT_NE(r.err.find(unsure + ": cannot tell the format"), std::string::npos) << r.err;
  r = runCli({"convert", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("examples:"), std::string::npos);
  EXPECT_NE(r.out.find("--rate-range DEG_S"), std::string::npos);
}

TEST(CliConvert, ProcessReadsTheNewFormats) {
  const auto input = test::writeFile("proc_gv.txt", gyroviewLog(207));
  const auto r = runCli({"process", input, "--init-lla", "40,-89.6,200", "--g", "9.8"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("samples      207 over 1.000 s"), std::string::npos) << r.out;
  const auto bytes = test::testStream(0, 50);
  const auto dmu = test::writeFile("proc.dmu", std::string(bytes.begin(), bytes.end()));
  const auto r2 = runCli({"process", dmu, "--init-lla", "40,-89.6,200"});
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_NE(r2.out.find("samples      50 over"), std::string::npos) << r2.out;
}
