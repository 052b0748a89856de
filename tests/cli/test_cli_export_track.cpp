// strapdown export --kml/--gpx on a simulated run folder: the track's coordinates are the solution's
// (the CSV of the same export) to the printed precision, one point per 0.1 s, annotations escaped.

#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "core/io/export_track.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/run_test_util.hpp"

using namespace sd;

namespace {
struct Row {
  double t, lat, lon, h;
};
std::vector<Row> readSolution(const std::string& path) {
  std::vector<Row> rows;
  std::istringstream in(test::readFile(path));
  for (std::string line; std::getline(in, line);) {
    Row r{};
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;  // comments, header
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &r.t, &r.lat, &r.lon, &r.h) == 4) rows.push_back(r);
  }
  return rows;
}
}  // namespace

TEST(CliExportTrack, KmlAndGpxFollowTheSolution) {
  const std::string run = test::writeSimulatedRun("track_run");
  const std::string csv = test::scratchPath("track_run.csv"), kml = test::scratchPath("track_run.kml"),
                    gpx = test::scratchPath("track_run.gpx");
  const auto r = test::runCli({"export", run, "--aiding", "zupt", "--from", "8", "--to", "20", "--columns",
                               "time_s,lat_deg,lon_deg,height_m", "--csv", csv, "--kml", kml, "--gpx", gpx});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = readSolution(csv);
  ASSERT_GT(rows.size(), 2000u);  // 12 s at 207 Hz

  // KML: the solution rows of the CSV at one point per 0.1 s (decimateTrack on the CSV's own times),
  // to the printed precision (9 decimals of a degree: 0.1 mm; heights 1 mm).
  std::vector<TrackPoint> solution;
  for (const Row& row : rows) solution.push_back({row.t, row.lat, row.lon, row.h});
  const auto keep = decimateTrack(solution, 0.1);
  const std::string text = test::readFile(kml);
  const auto a = text.find("<coordinates>\n"), b = text.find("</coordinates>");
  ASSERT_NE(a, std::string::npos);
  std::istringstream lines(text.substr(a + 14, b - a - 14));
  std::size_t points = 0;
  for (std::string line; std::getline(lines, line); ++points) {
    ASSERT_LT(points, keep.size()) << line;
    double lon = 0, lat = 0, h = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &lon, &lat, &h), 3) << line;
    const Row& want = rows[keep[points]];
    EXPECT_NEAR(lat, want.lat, 0.5e-9 + 1e-12) << "point " << points;
    EXPECT_NEAR(lon, want.lon, 0.5e-9 + 1e-12) << "point " << points;
    EXPECT_NEAR(h, want.h, 0.5e-3 + 1e-9) << "point " << points;
  }
  EXPECT_EQ(points, keep.size());
  EXPECT_NEAR(static_cast<double>(points), 12.0 / 0.1 + 1.0, 2.0);
  // The annotations inside 8..20 s, escaped.
  EXPECT_NE(text.find("<name>push &lt;north&gt; &amp; &quot;go&quot;</name>"), std::string::npos);
  EXPECT_NE(text.find("<name>push back</name>"), std::string::npos);

  const std::string g = test::readFile(gpx);
  const std::regex trkpt("<trkpt lat=\"([^\"]+)\" lon=\"([^\"]+)\">");
  std::size_t gpx_points = 0;
  for (std::sregex_iterator it(g.begin(), g.end(), trkpt), end; it != end; ++it) ++gpx_points;
  EXPECT_EQ(gpx_points, points);
  EXPECT_NE(g.find("<name>stop, wait</name>"), std::string::npos);
}

TEST(CliExportTrack, NeedsAnOutputAndAWritablePath) {
  const std::string run = test::writeSimulatedRun("track_run_bad");
  auto r = test::runCli({"export", run});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nothing to write"), std::string::npos) << r.err;
  r = test::runCli({"export", run, "--kml", "/nonexistent-dir/t.kml"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--kml /nonexistent-dir/t.kml: no such directory /nonexistent-dir"), std::string::npos) << r.err;
}
