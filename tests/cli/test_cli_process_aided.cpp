#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "app/cli/commands.hpp"
#include "core/io/sample_writer.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/scenarios.hpp"
#include "core/sim/simulate.hpp"
#include "core/sim/vibration.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::runCli;

// The seed's push-and-return on an imu300cc-grade unit, written as an increments file.
std::string seedPushFile() {
  std::string error;
  const auto scenario = sim::makeScenario("seed_push", {}, error);
  sim::Simulator simulator(*scenario, *sim::imuPreset("imu300cc"), 3);
  const sim::Vibration vibration(sim::cartVibration(), 3);
  const std::string path = test::scratchPath("cli_seed_push.txt");
  auto w = openWriter(path, WriterOptions{}, error);
  sim::SimSample s;
  while (simulator.next(s)) {
    vibration.apply(s.imu, s.truth.nav.vel_n_m_s.norm());
    w->write(s.imu);
  }
  w->close();
  return path;
}

std::vector<std::string> lastRow(const std::string& csv, std::string& header) {
  std::istringstream in(csv);
  std::string line, last;
  std::getline(in, header);
  while (std::getline(in, line)) last = line;
  std::vector<std::string> f;
  std::stringstream ss(last);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}
}  // namespace

TEST(CliProcessAided, ZuptSmoothedReturnsToStartAndWritesSigmas) {
  const std::string input = seedPushFile();
  const std::string output = test::scratchPath("cli_seed_push.csv");
  // The seed's default place (sim scenario origin) and attitude.
  const auto r = runCli({"process", input, "--init-lla", "40.752169,-89.672332,250", "--aiding", "zupt", "--smooth",
                         "--output", output});
  ASSERT_EQ(r.code, 0) << r.err;
  std::string header;
  const auto f = lastRow(test::readFile(output), header);
  EXPECT_EQ(header,
            "time_s,lat_deg,lon_deg,height_m,vel_n_m_s,vel_e_m_s,vel_d_m_s,roll_deg,pitch_deg,yaw_deg,stationary,zupt,"
            "statistic,threshold,sigma_n_m,sigma_e_m,sigma_d_m,sigma_yaw_deg,corr_ne");
  ASSERT_EQ(f.size(), 19u);
  // Back at the start: 1 deg of latitude is 111 km, so 5 cm is 4.5e-7 deg.
  EXPECT_NEAR(std::stod(f[1]), 40.752169, 4.5e-7);
  EXPECT_NEAR(std::stod(f[2]), -89.672332, 6e-7);
  EXPECT_EQ(f[10], "1");                    // at rest at the end
  EXPECT_GT(std::stod(f[14]), 0.0);          // sigma north is a real number
  EXPECT_LT(std::stod(f[14]), 0.1);
  EXPECT_NE(r.out.find("(smoothed)"), std::string::npos) << r.out;
  // The north-east correlation: a number in [-1, 1], and at the last epoch the smoother's covariance
  // is the forward filter's (P^s_N = P_N), so the forward run's last row must agree, up to what one
  // 20 ms epoch at rest changes (the forward row shows the last full epoch, the smoother ends on the
  // final partial one): 3.6e-6 here.
  const double corr = std::stod(f[18]);
  EXPECT_LE(std::abs(corr), 1.0);
  const std::string forward_out = test::scratchPath("cli_seed_push_forward.csv");
  const auto rf = runCli({"process", input, "--init-lla", "40.752169,-89.672332,250", "--aiding", "zupt", "--output",
                          forward_out});
  ASSERT_EQ(rf.code, 0) << rf.err;
  const auto ff = lastRow(test::readFile(forward_out), header);
  ASSERT_EQ(ff.size(), 19u);
  EXPECT_NEAR(std::stod(ff[18]), corr, 1e-4);
  EXPECT_NE(ff[18], "0");
}

TEST(CliProcessAided, BadAidingOptionsAreUsageErrors) {
  const std::string input = test::writeFile("cli_aided_in.txt", "0.005 0 0 0 0 0 -0.049\n0.010 0 0 0 0 0 -0.049\n");
  auto r = runCli({"process", input, "--init-lla", "45,7,0", "--aiding", "gps"});
  EXPECT_EQ(r.code, cli::kExitUsage);
  EXPECT_NE(r.err.find("--aiding: expected none, zupt or zupt+nhc, got 'gps'"), std::string::npos) << r.err;
  r = runCli({"process", input, "--init-lla", "45,7,0", "--smooth"});
  EXPECT_NE(r.err.find("--smooth needs --aiding zupt or zupt+nhc"), std::string::npos) << r.err;
  r = runCli({"process", input, "--init-lla", "45,7,0", "--aiding", "zupt", "--imu", "xsens"});
  EXPECT_NE(r.err.find("--imu: unknown preset 'xsens'"), std::string::npos) << r.err;
}
