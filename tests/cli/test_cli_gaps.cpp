// A file with a gap (its time stamps jump 18 s, no flag): `strapdown process` and `strapdown export`
// treat it as the live pipeline treats an unplug (docs/live.md, Gaps), and every export shows it.

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <regex>
#include <sstream>

#include "tests/cli_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
constexpr double kRate = 207.0;

// A level still unit (imu300cc-sized white noise, no earth rate) for 30 s of samples, with 18 s
// missing after t = 12 s: increments text "t dtheta_xyz dvel_xyz".
std::string stillFileWithJump(const std::string& name) {
  const std::string path = test::scratchPath(name);
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  const double dt = 1.0 / kRate;
  for (int k = 1; k <= static_cast<int>(30 * kRate); ++k) {
    double t = k * dt;
    if (t > 12.0) t += 18.0;
    const double g[3] = {0.0094 * n01(rng), 0.0094 * n01(rng), 0.0094 * n01(rng)};
    const double a[3] = {0.036 * n01(rng), 0.036 * n01(rng), -9.80 + 0.036 * n01(rng)};
    std::fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, g[0] * dt, g[1] * dt, g[2] * dt, a[0] * dt,
                 a[1] * dt, a[2] * dt);
  }
  std::fclose(f);
  return path;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}
}  // namespace

TEST(CliGaps, ProcessReportsTheGapAndAStillUnitEndsWhereItStood) {
  const std::string in = stillFileWithJump("jump.txt");
  const auto r = test::runCli({"process", in, "--init-lla", "45,7,250", "--aiding", "zupt"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(gaps\s+1, ([0-9.]+) s)"))) << r.out;
  EXPECT_NEAR(std::stod(m[1]), 18.0, 2.0 / kRate);
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(horizontal ([0-9.]+) m)"))) << r.out;
  // 30 s of ZUPT-held rest: millimetres; the gap must add nothing (one step made it ~100 m).
  EXPECT_LT(std::stod(m[1]), 0.05) << r.out;
}

TEST(CliGaps, EveryExportShowsTheGap) {
  const std::string in = stillFileWithJump("jump_export.txt");
  const std::string csv = test::scratchPath("jump.csv"), json = test::scratchPath("jump.json"),
                    kml = test::scratchPath("jump.kml"), gpx = test::scratchPath("jump.gpx");
  const auto r = test::runCli({"export", in, "--init-lla", "45,7,250", "--aiding", "zupt", "--csv", csv, "--json", json,
                               "--kml", kml, "--gpx", gpx});
  ASSERT_EQ(r.code, 0) << r.err;
  // CSV: the gap_s column is 0 everywhere but on the first sample after the gap.
  std::istringstream lines(test::readFile(csv));
  int gap_col = -1;
  std::size_t rows = 0, marked = 0;
  double marked_time = 0.0, marked_gap = 0.0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (gap_col < 0) {
      for (std::size_t i = 0; i < f.size(); ++i) if (f[i] == "gap_s") gap_col = static_cast<int>(i);
      ASSERT_GE(gap_col, 0) << line;
      continue;
    }
    ++rows;
    const double gap = std::stod(f[static_cast<std::size_t>(gap_col)]);
    if (gap != 0.0) ++marked, marked_time = std::stod(f[0]), marked_gap = gap;
  }
  EXPECT_EQ(rows, static_cast<std::size_t>(30 * kRate));
  EXPECT_EQ(marked, 1u);
  EXPECT_NEAR(marked_gap, 18.0, 2.0 / kRate);
  EXPECT_NEAR(marked_time, 12.0 + 18.0 + 1.0 / kRate, 1.5 / kRate);
  // JSON: one gap, 18 s long, ending where the samples resume.
  const std::string j = test::readFile(json);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(j, m, std::regex(R"("gaps": \[\{"start_s": ([0-9.e+-]+), "end_s": ([0-9.e+-]+), "length_s": ([0-9.e+-]+)\}\])")))
      << j;
  EXPECT_NEAR(std::stod(m[3]), 18.0, 2.0 / kRate);
  EXPECT_NEAR(std::stod(m[2]), 30.0, 2.0 / kRate);
  // KML and GPX: the track breaks once.
  const std::string k = test::readFile(kml), g = test::readFile(gpx);
  EXPECT_EQ(count(k, "<LineString>"), 2u);
  EXPECT_EQ(count(g, "<trkseg>"), 2u);
}
