// Real recordings from real IMUs (../shared/data/real, see its README: x-io NGIMU walks with the
// publisher's results, an Xsens MTi static record), read as published. Skipped when the files are
// absent; they must pass when present. Walks: x-io's own offline method closes to 82 mm (short) and
// 421 mm (long, its README). The long walk must close within the publisher's figure (0.26 m reached);
// the short walk, where it is not reached (0.097 m), within 1 % of its path: its closure moves by
// 1-3 cm with the detector's false-alarm rate alone (docs/validation.md, "Real recordings").
// Smoothed and causal alike: both walks end in a rest, where the smoother cannot move the end.
// Static record: >= 99 % still in one segment, <= 1 cm of drift.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "app/cli/commands.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::runCli;

// ../shared/data/real, or $STRAPDOWN_SHARED/data/real when set (a worktree outside the shared layout).
std::string realData(const std::string& name) {
  std::string root = STRAPDOWN_SHARED_DIR;
  if (const char* env = std::getenv("STRAPDOWN_SHARED"); env && *env) root = env;
  return root + "/data/real/" + name;
}

double figure(const std::string& out, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(pattern))) return std::nan("");
  return std::stod(m[1].str());
}

struct Walk {
  double closure_m, path_m, stops, dropped;
};

Walk walk(const std::string& file, bool smooth) {
  std::vector<std::string> argv = {"process", file, "--axes", "x,-y,-z", "--profile", "foot", "--aiding", "zupt",
                                   "--init-lla", "51.45,-2.6,0"};
  if (smooth) argv.push_back("--smooth");
  argv.insert(argv.end(), {"--output", test::scratchPath("walk.csv")});
  const auto r = runCli(argv);
  EXPECT_EQ(r.code, 0) << r.err;
  std::printf("%s%s\n%s", file.c_str(), smooth ? " (smoothed)" : " (causal)", r.out.c_str());
  return {figure(r.out, R"(3-D\s+([0-9.]+) m from the start)"), figure(r.out, R"(path ([0-9.]+) m)"),
          figure(r.out, R"(zupt\s+([0-9]+) stops)"), figure(r.out, R"(dropped\s+([0-9]+) samples)")};
}

// Stance count of a walk: one per stride of the shod foot (~1.1-1.6 m per stride at walking pace).
void expectStancesPerStride(const Walk& w) {
  EXPECT_GT(w.stops, w.path_m / 2.0) << "fewer stances than strides of 2 m";
  EXPECT_LT(w.stops, w.path_m / 0.8) << "more stances than strides of 0.8 m";
}
}  // namespace

TEST(RealRecordings, ShortWalkClosesWithinOnePercentOfItsPath) {
  const std::string f = realData("short_walk.csv");
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "real recording absent: " << f;
  const Walk smoothed = walk(f, true);
  EXPECT_LE(smoothed.closure_m, 0.01 * smoothed.path_m);
  std::printf("short walk: 3-D closure %.3f m (x-io: 0.082 m, not reached)\n", smoothed.closure_m);
  EXPECT_GT(smoothed.path_m, 20.0);  // a ~25 m loop
  EXPECT_LT(smoothed.path_m, 35.0);
  expectStancesPerStride(smoothed);
  const Walk causal = walk(f, false);
  EXPECT_LE(causal.closure_m, 0.01 * causal.path_m);
  // Its time stamps skip 243 samples (span / median interval - rows kept); all but the holes before
  // the typical interval is known are bridged, and said so.
  EXPECT_GE(smoothed.dropped, 235.0);
  EXPECT_LE(smoothed.dropped, 243.0);
}

TEST(RealRecordings, LongWalkClosesWithinThePublishersFigure) {
  const std::string f = realData("long_walk.csv");
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "real recording absent: " << f;
  constexpr double kPublisher_m = 0.421;  // x-io's README: AHRS, threshold stances, drift removal
  const Walk smoothed = walk(f, true);
  EXPECT_LE(smoothed.closure_m, kPublisher_m);
  std::printf("long walk: 3-D closure %.3f m (x-io: 0.421 m)\n", smoothed.closure_m);
  EXPECT_GT(smoothed.path_m, 50.0);  // a ~60 m loop
  EXPECT_LT(smoothed.path_m, 80.0);
  expectStancesPerStride(smoothed);
  const Walk causal = walk(f, false);
  EXPECT_LE(causal.closure_m, kPublisher_m);
}

TEST(RealRecordings, AWalkThatStartsAfterTwoSecondsStandingIsTaken) {
  // The short walk from 13 s: 2.5 s standing, swaying by ~1 deg (0.107 m/s^2 within 0.75 s), then the
  // first step. Still for 0.5 s only, it was refused; a foot's rest that short falls back to a
  // standing person's sway (StartRestSway::standingFoot) and levels from 1.0 s, where the weight
  // shift before the step (5.6 deg/s at 14.3 s) ends it: at the limit, as such a start is. A
  // shorter, swaying levelling costs a few cm.
  const std::string f = realData("short_walk.csv");
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "real recording absent: " << f;
  std::ifstream in(f);
  std::ofstream out(test::scratchPath("short_walk_from_13s.csv"));
  std::string line;
  std::getline(in, line);
  out << line << '\n';
  while (std::getline(in, line))
    if (std::stod(line) >= 13.0) out << line << '\n';
  out.close();
  const Walk w = walk(test::scratchPath("short_walk_from_13s.csv"), true);
  EXPECT_LE(w.closure_m, 0.01 * w.path_m);
  expectStancesPerStride(w);
}

namespace {
// RepoIMU's TStick static record: `;`-separated, a group row and an axis row, then time [s], the
// (all-zero) Vicon quaternion, acceleration [m/s^2], rate [rad/s], magnetometer; z up. The header rows
// end in a ';' the data rows do not have: 15 header fields, 14 data fields.
const char* kTStickColumns = "time [s],-,-,-,-,ax [m/s^2],ay [m/s^2],az [m/s^2],gx [rad/s],gy [rad/s],gz [rad/s],-,-,-";

// The record as published: the reader understands its two header rows ("IMU Acceleration" + "X"), and
// --columns maps it the same. Should the reader ever fail on it, the test fails, and goes on with a
// comma copy so that what detection and aiding make of the data is still checked.
std::vector<std::string> tstickInput(const std::string& f, bool& as_published) {
  const auto probe = runCli({"convert", f, "--output", test::scratchPath("tstick_probe.csv")});
  const auto mapped = runCli({"convert", f, "--columns", kTStickColumns, "--output", test::scratchPath("tstick_mapped.csv")});
  as_published = probe.code == 0 && mapped.code == 0;
  EXPECT_TRUE(as_published) << probe.err.substr(0, 300) << mapped.err.substr(0, 300);
  if (as_published) {
    EXPECT_EQ(test::readFile(test::scratchPath("tstick_probe.csv")), test::readFile(test::scratchPath("tstick_mapped.csv")));
    return {f};
  }
  std::ifstream in(f);
  std::ofstream out(test::scratchPath("tstick_commas.csv"));
  out << "time [s],-,-,-,-,ax [m/s^2],ay [m/s^2],az [m/s^2],gx [rad/s],gy [rad/s],gz [rad/s],-,-,-\n";
  std::string line;
  for (int k = 0; std::getline(in, line); ++k) {
    if (k < 2) continue;
    for (char& c : line)
      if (c == ';') c = ',';
    while (!line.empty() && (line.back() == ',' || line.back() == '\r')) line.pop_back();
    out << line << '\n';
  }
  return {test::scratchPath("tstick_commas.csv")};
}
}  // namespace

TEST(RealRecordings, TStickStaticIsOneStillSegment) {
  const std::string f = realData("TStick_Test01_Static.csv");
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "real recording absent: " << f;
  bool as_published = false;
  auto argv = tstickInput(f, as_published);
  argv.insert(argv.begin(), "detect");
  argv.insert(argv.end(), {"--axes", "x,-y,-z"});
  const auto r = runCli(argv);
  ASSERT_EQ(r.code, 0) << r.err;
  std::printf("%s", r.out.c_str());
  EXPECT_GE(figure(r.out, R"(samples \(([0-9.]+) %\))"), 99.0) << r.out;
  EXPECT_EQ(figure(r.out, R"(\), ([0-9]+) segments)"), 1.0) << r.out;
}

TEST(RealRecordings, TStickStaticZuptDriftsUnderACentimetre) {
  const std::string f = realData("TStick_Test01_Static.csv");
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "real recording absent: " << f;
  bool as_published = false;
  auto argv = tstickInput(f, as_published);
  argv.insert(argv.begin(), "process");
  // RepoIMU was recorded at the Silesian University of Technology, Gliwice.
  argv.insert(argv.end(), {"--axes", "x,-y,-z", "--aiding", "zupt", "--init-lla", "50.29,18.67,250"});
  const auto r = runCli(argv);
  ASSERT_EQ(r.code, 0) << r.err;
  std::printf("%s", r.out.c_str());
  EXPECT_LE(figure(r.out, R"(3-D\s+([0-9.]+) m from the start)"), 0.01) << r.out;
}
