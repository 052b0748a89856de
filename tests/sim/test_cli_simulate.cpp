// strapdown simulate: files written, processed back to truth, determinism, and every usage error.

#include <gtest/gtest.h>

#include <sstream>

#include "app/cli/commands.hpp"
#include "core/io/sample_writer.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::runCli;

using test::lines;
}  // namespace

TEST(CliSimulate, SeedPushWritesSamplesAndTruthThatProcessBackToTheStart) {
  const auto samples = test::scratchPath("push.txt"), truth = test::scratchPath("push_truth.csv");
  auto r = runCli({"simulate", "--scenario", "seed_push", "--imu", "ideal", "--format", "increments",
                   "--output", samples, "--truth", truth, "--init-lla", "45,7,300"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("samples      6003 at 207 Hz over 29.000 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--init-lla 45.000000000,7.000000000,300.000 --init-rpy 0.000000,0.000000,0.000000"),
            std::string::npos)
      << r.out;
  const auto t = lines(test::readFile(truth));
  ASSERT_EQ(t.size(), 1u + 1u + 6003u);  // header, t = 0, one per sample
  EXPECT_EQ(
      t[0],
      "time_s,lat_deg,lon_deg,height_m,vel_n_m_s,vel_e_m_s,vel_d_m_s,roll_deg,pitch_deg,yaw_deg,stationary");
  EXPECT_EQ(t[1].substr(0, 48), "0.000000000,45.000000000000,7.000000000000,300.0");
  EXPECT_EQ(t[1].substr(t[1].size() - 2), ",1");              // at rest at the start
  EXPECT_EQ(t[2070 + 207].substr(t[2277].size() - 2), ",0");  // moving at 11 s
  const auto s = lines(test::readFile(samples));
  EXPECT_NE(s[2].find("strapdown simulate: scenario seed_push, imu ideal, seed 1"), std::string::npos)
      << s[2];

  // The file through `strapdown process` comes back to the start within a millimetre (17-digit text).
  const auto solution = test::scratchPath("push_solution.csv");
  r = runCli({"process", samples, "--format", "increments", "--init-lla", "45,7,300", "--output", solution});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto sol = lines(test::readFile(solution));
  ASSERT_EQ(sol.size(), t.size());
  double time_s, lat_deg, lon_deg, h_m;
  ASSERT_EQ(std::sscanf(sol.back().c_str(), "%lf,%lf,%lf,%lf", &time_s, &lat_deg, &lon_deg, &h_m), 4);
  EXPECT_NEAR(time_s, 29.0, 1e-9);
  // 1 mm is 9.0e-9 deg of latitude and 1.27e-8 deg of longitude at 45 deg.
  EXPECT_NEAR(lat_deg, 45.0, 9.0e-9);
  EXPECT_NEAR(lon_deg, 7.0, 1.27e-8);
  EXPECT_NEAR(h_m, 300.0, 1e-3);
}

TEST(CliSimulate, SameSeedSameFileOtherSeedOtherFile) {
  const auto a = test::scratchPath("a.txt"), b = test::scratchPath("b.txt"), c = test::scratchPath("c.txt");
  for (const auto& [path, seed] : {std::pair{a, "5"}, std::pair{b, "5"}, std::pair{c, "6"}}) {
    const auto r = runCli({"simulate", "--scenario", "static", "--duration", "2", "--imu", "imu300cc",
                           "--seed", seed, "--output", path});
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(test::readFile(a), test::readFile(b));
  EXPECT_NE(test::readFile(a), test::readFile(c));
  EXPECT_EQ(lines(test::readFile(a)).size(), 4u + 414u);  // 4 comment lines, 2 s at 207 Hz
}

TEST(CliSimulate, UsageErrorsNameTheOption) {
  const auto out = test::scratchPath("u.txt");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--output", out}, "missing required option --scenario"},
      {{"--scenario", "static"}, "missing required option --output"},
      {{"--scenario", "figure8", "--output", out},
       "--scenario: unknown scenario 'figure8' (expected one of static, seed_push, yaw360, pitch360, "
       "rectangle, mixed, robot, multi_position)"},
      {{"--scenario", "static", "--imu", "fog", "--output", out},
       "--imu: expected one of ideal, imu300cc, adis16488, got 'fog'"},
      {{"--scenario", "static", "--rate", "0", "--output", out}, "--rate: expected 1 to 100000 Hz"},
      {{"--scenario", "static", "--rate", "fast", "--output", out}, "--rate: 'fast' is not a finite number"},
      {{"--scenario", "static", "--seed", "-3", "--output", out},
       "--seed: expected a whole number >= 0, got -3"},
      {{"--scenario", "static", "--seed", "1.5", "--output", out}, "--seed: '1.5' is not a whole number"},
      {{"--scenario", "static", "--laps", "3", "--output", out},
       "--laps applies only to --scenario rectangle"},
      {{"--scenario", "rectangle", "--laps", "0", "--output", out}, "--laps: expected 1 to 1000, got 0"},
      {{"--scenario", "seed_push", "--duration", "5", "--output", out},
       "--duration applies only to --scenario static"},
      {{"--scenario", "static", "--duration", "0.1", "--output", out}, "--duration: expected 1 to 86400 s"},
      {{"--scenario", "static", "--init-lla", "45,7", "--output", out},
       "--init-lla needs 3 comma-separated numbers, got 2"},
      {{"--scenario", "static", "--init-lla", "45,7,0", "--lat", "3", "--output", out},
       "give either --init-lla or --lat/--lon/--height, not both"},
      {{"--scenario", "static", "--lat", "90", "--output", out}, "latitude must be within (-89, 89) deg"},
      {{"--scenario", "static", "--format", "tiff", "--output", out}, "got 'tiff'"},
      {{"--scenario", "static", "--gravity", "moon", "--output", out},
       "--gravity: expected wgs84 or seed, got 'moon'"},
      {{"--scenario", "static", "--output", out, "extra"}, "unexpected argument 'extra'"},
      {{"--scenario", "static", "--output", out, "--bogus"}, "unknown option --bogus"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv = {"simulate"};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto r = runCli(argv);
    EXPECT_EQ(r.code, cli::kExitUsage) << c.message;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  const auto r = runCli({"simulate", "--scenario", "static", "--format", "tiff", "--output", out});
  EXPECT_NE(r.err.find("--format: expected one of "), std::string::npos) << r.err;
}

TEST(CliSimulate, UnwritableFilesFailWithTheirPath) {
  const std::string nowhere = test::scratchPath("no/such/dir/x.txt");
  auto r = runCli({"simulate", "--scenario", "static", "--duration", "1", "--output", nowhere});
  EXPECT_EQ(r.code, cli::kExitInput);
  EXPECT_NE(r.err.find("--output " + nowhere + ": no such directory"), std::string::npos) << r.err;
  r = runCli({"simulate", "--scenario", "static", "--duration", "1", "--output", test::scratchPath("ok.txt"),
              "--truth", nowhere});
  EXPECT_EQ(r.code, cli::kExitInput);
  EXPECT_NE(r.err.find("--truth " + nowhere + ": no such directory"), std::string::npos) << r.err;
}

TEST(CliSimulate, HelpHasExamples) {
  const auto r = runCli({"simulate", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("examples:"), std::string::npos);
  // The format list comes from openWriter's registry, so it grows as core/io gains writers.
  EXPECT_NE(r.out.find("samples file format: "), std::string::npos) << r.out;
  for (const auto& f : writerFormatNames()) EXPECT_NE(r.out.find(f), std::string::npos) << f;
}
