// --axes on the commands that read samples: the map reaches the data, a reflection is refused.

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "app/cli/commands.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/run_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::runCli;

// A z-up sensor lying flat, turning at +10 deg/s about its z (counter-clockwise seen from above).
std::string zUpFile() {
  std::string s = "time [s],gx [deg/s],gy [deg/s],gz [deg/s],ax [g],ay [g],az [g]\n";
  for (int k = 1; k <= 50; ++k) {
    char line[128];
    std::snprintf(line, sizeof line, "%.3f,0.5,0.25,10,0.1,0.05,1\n", k * 0.01);
    s += line;
  }
  return s;
}
}  // namespace

TEST(CliAxes, ConvertRotatesRatesAndAccelerationsAlike) {
  const auto input = test::writeFile("axes_zup.csv", zUpFile());
  const auto output = test::scratchPath("axes_frd.csv");
  const auto r = runCli({"convert", input, "--axes", "x,-y,-z", "--output", output});
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(test::readFile(output));
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  double t, g[3], a[3];
  ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, &g[0], &g[1], &g[2], &a[0], &a[1], &a[2]), 7)
      << row;
  const double deg = 3.14159265358979323846 / 180.0, g0 = 9.80665;
  EXPECT_NEAR(g[0], 0.5 * deg, 1e-9);
  EXPECT_NEAR(g[1], -0.25 * deg, 1e-9);
  EXPECT_NEAR(g[2], -10.0 * deg, 1e-9);  // a left turn is a negative yaw rate in forward-right-down
  EXPECT_NEAR(a[0], 0.1 * g0, 1e-6);
  EXPECT_NEAR(a[1], -0.05 * g0, 1e-6);
  EXPECT_NEAR(a[2], -g0, 1e-6);  // level FRD: specific force points up, -g on z
}

TEST(CliAxes, EveryReadingCommandRefusesAReflectionNamingTheSpec) {
  const auto input = test::writeFile("axes_refl.csv", zUpFile());
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"process", input, "--init-lla", "45,7,0"}, {"convert", input, "--output", "-"},
        {"detect", input}, {"allan", input}, {"export", input, "--init-lla", "45,7,0", "--csv", "-"}}) {
    auto argv = cmd;
    argv.insert(argv.end(), {"--axes", "x,y,-z"});
    const auto r = runCli(argv);
    EXPECT_EQ(r.code, cli::kExitUsage) << cmd[0] << ": " << r.err;
    EXPECT_NE(r.err.find("--axes 'x,y,-z'"), std::string::npos) << cmd[0] << ": " << r.err;
    EXPECT_NE(r.err.find("reflection"), std::string::npos) << cmd[0] << ": " << r.err;
  }
  const auto r = runCli({"detect", input, "--axes", "x,-q,-z"});
  EXPECT_EQ(r.code, cli::kExitUsage);
  EXPECT_NE(r.err.find("'q'"), std::string::npos) << r.err;
}

// A run folder's samples are in body axes already (the recorder applied the map): --axes on one is
// refused, as the window greys the field for it, instead of turning the samples a second time.
TEST(CliAxes, ARunFolderIsNotMappedAgain) {
  const std::string run = test::writeSimulatedRun("axes_run");
  for (const char* command : {"process", "detect", "convert"}) {
    std::vector<std::string> argv = {command, run, "--axes", "x,-y,-z"};
    if (std::string(command) == "convert") argv.insert(argv.end(), {"--output", test::scratchPath("axes_run.csv")});
    const auto r = runCli(argv);
    EXPECT_EQ(r.code, 1) << command << ": " << r.err;
    EXPECT_NE(r.err.find(run + ": a run folder's samples are in body axes already"), std::string::npos)
        << command << ": " << r.err;
  }
  EXPECT_EQ(runCli({"detect", run}).code, 0);  // without --axes it reads
}
