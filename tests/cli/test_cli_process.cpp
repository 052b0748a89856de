#include <gtest/gtest.h>

#include <sstream>

#include "app/cli/commands.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::runCli;

// Two seconds of a level IMU at rest at 45 deg N (earth rate ignored: tiny) as increments.
std::string stationaryFile() {
  std::string s = "# time_s dtheta_x dtheta_y dtheta_z dvel_x dvel_y dvel_z\n";
  for (int k = 1; k <= 400; ++k) {
    char line[128];
    std::snprintf(line, sizeof line, "%.3f 0 0 0 0 0 %.12e\n", k * 0.005, -9.806199203 * 0.005);
    s += line;
  }
  return s;
}
}  // namespace

TEST(CliProcess, WritesHeaderInitialRowAndOneRowPerSample) {
  const auto input = test::writeFile("cli_stationary.txt", stationaryFile());
  const auto output = test::scratchPath("cli_out.csv");
  const auto r = runCli({"process", input, "--format", "increments", "--init-lla", "45,7,0", "--init-vel", "0,0,0",
                         "--init-rpy", "0,0,90", "--output", output});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = test::readFile(output);
  std::istringstream lines(csv);
  std::string header, first, line;
  std::getline(lines, header);
  EXPECT_EQ(header, "time_s,lat_deg,lon_deg,height_m,vel_n_m_s,vel_e_m_s,vel_d_m_s,roll_deg,pitch_deg,yaw_deg");
  std::getline(lines, first);
  EXPECT_EQ(first.substr(0, 48), "0.000000000,45.000000000000,7.000000000000,0.000");
  int rows = 1;
  while (std::getline(lines, line)) ++rows;
  EXPECT_EQ(rows, 401);
  EXPECT_NE(r.out.find("samples      400 over 2.000 s"), std::string::npos) << r.out;
}

TEST(CliProcess, UsageErrorsNameTheOption) {
  const auto input = test::writeFile("cli_in.txt", stationaryFile());
  auto r = runCli({"process", input});
  EXPECT_EQ(r.code, cli::kExitUsage);
  EXPECT_NE(r.err.find("missing required option --init-lla"), std::string::npos) << r.err;
  r = runCli({"process", input, "--init-lla", "45,7"});
  EXPECT_EQ(r.code, cli::kExitUsage);
  EXPECT_NE(r.err.find("--init-lla needs 3 comma-separated numbers, got 2"), std::string::npos) << r.err;
  r = runCli({"process", input, "--init-lla", "45,7,abc"});
  EXPECT_NE(r.err.find("--init-lla: 'abc' is not a finite number"), std::string::npos) << r.err;
  r = runCli({"process", input, "--init-lla", "95,7,0"});
  EXPECT_NE(r.err.find("latitude must be within [-90, 90] deg"), std::string::npos) << r.err;
  r = runCli({"process", input, "--init-lla", "45,7,0", "--bogus"});
  EXPECT_NE(r.err.find("unknown option --bogus"), std::string::npos) << r.err;
  r = runCli({"process", "--init-lla", "45,7,0"});
  EXPECT_NE(r.err.find("expected exactly one INPUT file"), std::string::npos) << r.err;
  r = runCli({"nosuch"});
  EXPECT_EQ(r.code, cli::kExitUsage);
}

TEST(CliProcess, BadInputIsReportedAndMissingFileFails) {
  const auto input = test::writeFile("cli_bad.txt", "0.005 0 0 0 0 0 -0.049\n0.010 0 0 0 0 0 -0.049\n0.015 0 0 0 0 zz -0.049\n");
  auto r = runCli({"process", input, "--format", "increments", "--init-lla", "45,7,0"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.err.find(input + ":3: column 6: not a number: 'zz'"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("rejected     1 input lines"), std::string::npos) << r.out;
  r = runCli({"process", input, "--format", "increments", "--init-lla", "45,7,0", "--on-error", "stop"});
  EXPECT_EQ(r.code, cli::kExitInput);
  r = runCli({"process", test::scratchPath("nope.txt"), "--init-lla", "45,7,0"});
  EXPECT_EQ(r.code, cli::kExitInput);
  EXPECT_NE(r.err.find("nope.txt: cannot open: No such file or directory"), std::string::npos) << r.err;
}

TEST(CliProcess, VersionAndHelp) {
  auto r = runCli({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("strapdown ", 0), 0u);
  r = runCli({"process", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("examples:"), std::string::npos);
}
