// KML and GPX tracks (core/io/export_track.hpp): decimation, escaping, coordinates parsed back.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <regex>
#include <sstream>

#include "core/io/export_track.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {

// A 20 s spiral at 200 Hz around the seed's sample point.
std::vector<TrackPoint> spiral() {
  std::vector<TrackPoint> p;
  for (int k = 0; k <= 4000; ++k) {
    const double t = 0.005 * k;
    p.push_back({t, 40.752169 + 1e-5 * t * std::cos(t), -89.672332 + 1e-5 * t * std::sin(t), 250.0 + 0.01 * t});
  }
  return p;
}

std::string unescape(std::string s) {
  const std::pair<const char*, const char*> entities[] = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}};  // &amp; last
  for (const auto& [from, to] : entities) {
    for (std::size_t i; (i = s.find(from)) != std::string::npos;) s.replace(i, std::strlen(from), to);
  }
  return s;
}

}  // namespace

TEST(ExportTrack, DecimatesToTheInterval) {
  const auto p = spiral();
  const auto keep = decimateTrack(p, 0.1);
  ASSERT_EQ(keep.size(), 201u);  // 0, 0.1, ..., 20.0 s
  EXPECT_EQ(keep.front(), 0u);
  EXPECT_EQ(keep.back(), p.size() - 1);
  for (std::size_t i = 1; i < keep.size(); ++i) {
    // Exactly 20 samples of 5 ms apart (times are k * 0.005, so the steps are 0.1 s up to rounding).
    EXPECT_EQ(keep[i] - keep[i - 1], 20u);
    EXPECT_NEAR(p[keep[i]].time_s - p[keep[i - 1]].time_s, 0.1, 1e-12);
  }
}

TEST(ExportTrack, XmlEscaping) {
  EXPECT_EQ(xmlEscape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  EXPECT_EQ(xmlEscape(std::string("bell\x07tab\tok", 11)), "belltab\tok");  // XML 1.0 forbids \x07
}

TEST(ExportTrack, KmlCoordinatesReadBackToThePrintedPrecision) {
  const auto p = spiral();
  const std::vector<ExportAnnotation> ann = {{5.0, 5.0, "turn <1> & \"more\""}, {7.0, 9.0, "range"}};
  const std::string path = test::scratchPath("track.kml");
  std::string error;
  ASSERT_TRUE(writeKml(path, p, ann, {"cart & co", 0.1}, error)) << error;
  const std::string kml = test::readFile(path);
  EXPECT_NE(kml.find("<name>cart &amp; co</name>"), std::string::npos);

  // The LineString: lon,lat,h per line, 9 and 3 decimals -> within half a unit of the last digit.
  const auto a = kml.find("<coordinates>\n"), b = kml.find("</coordinates>");
  ASSERT_NE(a, std::string::npos);
  std::istringstream lines(kml.substr(a + 14, b - a - 14));
  const auto keep = decimateTrack(p, 0.1);
  std::size_t k = 0;
  for (std::string line; std::getline(lines, line); ++k) {
    ASSERT_LT(k, keep.size());
    double lon = 0, lat = 0, h = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &lon, &lat, &h), 3) << line;
    const TrackPoint& want = p[keep[k]];
    EXPECT_NEAR(lat, want.lat_deg, 0.5e-9 + 1e-13);
    EXPECT_NEAR(lon, want.lon_deg, 0.5e-9 + 1e-13);
    EXPECT_NEAR(h, want.height_m, 0.5e-3 + 1e-12);
  }
  EXPECT_EQ(k, keep.size());

  // Placemarks: the escaped name comes back, at the sample of the marker's time (5.0 s = sample 1000).
  const std::regex placemark("<Placemark>\\n<name>([^<]*)</name>\\n<description>[^<]*</description>\\n"
                             "<Point><coordinates>([^<]*)</coordinates>");
  std::vector<std::pair<std::string, std::string>> found;
  for (std::sregex_iterator it(kml.begin(), kml.end(), placemark), end; it != end; ++it) {
    found.push_back({unescape((*it)[1]), (*it)[2]});
  }
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].first, "turn <1> & \"more\"");
  double lon = 0, lat = 0, h = 0;
  ASSERT_EQ(std::sscanf(found[0].second.c_str(), "%lf,%lf,%lf", &lon, &lat, &h), 3);
  EXPECT_NEAR(lat, p[1000].lat_deg, 0.5e-9 + 1e-13);
  EXPECT_NEAR(lon, p[1000].lon_deg, 0.5e-9 + 1e-13);
  EXPECT_EQ(found[1].first, "range");
}

TEST(ExportTrack, GpxPointsAndWaypointsReadBack) {
  const auto p = spiral();
  const std::vector<ExportAnnotation> ann = {{12.345, 12.345, "a<b"}};
  const std::string path = test::scratchPath("track.gpx");
  std::string error;
  ASSERT_TRUE(writeGpx(path, p, ann, {}, error)) << error;
  const std::string gpx = test::readFile(path);
  EXPECT_NE(gpx.find("xmlns=\"http://www.topografix.com/GPX/1/1\""), std::string::npos);
  EXPECT_LT(gpx.find("<wpt"), gpx.find("<trk>"));  // GPX 1.1 element order
  const std::regex trkpt("<trkpt lat=\"([^\"]+)\" lon=\"([^\"]+)\"><ele>([^<]+)</ele></trkpt>");
  const auto keep = decimateTrack(p, 0.1);
  std::size_t k = 0;
  for (std::sregex_iterator it(gpx.begin(), gpx.end(), trkpt), end; it != end; ++it, ++k) {
    ASSERT_LT(k, keep.size());
    EXPECT_NEAR(std::stod((*it)[1]), p[keep[k]].lat_deg, 0.5e-9 + 1e-13);
    EXPECT_NEAR(std::stod((*it)[2]), p[keep[k]].lon_deg, 0.5e-9 + 1e-13);
    EXPECT_NEAR(std::stod((*it)[3]), p[keep[k]].height_m, 0.5e-3 + 1e-12);
  }
  EXPECT_EQ(k, keep.size());
  const std::regex wpt("<wpt lat=\"([^\"]+)\" lon=\"([^\"]+)\"><ele>[^<]+</ele><name>([^<]*)</name>");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(gpx, m, wpt));
  EXPECT_EQ(unescape(m[3]), "a<b");
  EXPECT_NEAR(std::stod(m[1]), p[2469].lat_deg, 0.5e-9 + 1e-13);  // 12.345 s is sample 2469
}

TEST(ExportTrack, BadOutputsAreErrors) {
  std::string error;
  EXPECT_FALSE(writeKml(test::scratchPath("empty.kml"), {}, {}, {}, error));
  EXPECT_NE(error.find("no track points"), std::string::npos) << error;
  EXPECT_FALSE(writeGpx("/nonexistent-dir/t.gpx", spiral(), {}, {}, error));
  EXPECT_NE(error.find("/nonexistent-dir/t.gpx: cannot open for writing"), std::string::npos) << error;
}

TEST(ExportTrack, AGapBreaksTheTrackInKmlAndGpx) {
  // The spiral with 18 s missing after t = 8 s (the samples of 8..10 s stand for those after a replug).
  auto p = spiral();
  std::vector<TrackPoint> g;
  for (const TrackPoint& q : p) {
    if (q.time_s > 8.0 && q.time_s <= 10.0) continue;
    g.push_back(q);
    if (q.time_s > 10.0 && g[g.size() - 2].time_s <= 8.0) g.back().break_before = true;
  }
  // Both ends of the gap are kept, whatever the decimation grid says.
  const auto keep = decimateTrack(g, 0.7);
  std::size_t brk = 0;
  while (!g[brk].break_before) ++brk;
  EXPECT_NE(std::find(keep.begin(), keep.end(), brk), keep.end());
  EXPECT_NE(std::find(keep.begin(), keep.end(), brk - 1), keep.end());

  std::string error;
  const std::string kml = test::scratchPath("gap.kml"), gpx = test::scratchPath("gap.gpx");
  ASSERT_TRUE(writeKml(kml, g, {}, {}, error)) << error;
  ASSERT_TRUE(writeGpx(gpx, g, {}, {}, error)) << error;
  const auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
    return n;
  };
  const std::string k = test::readFile(kml), x = test::readFile(gpx);
  EXPECT_EQ(count(k, "<MultiGeometry>"), 1u);
  EXPECT_EQ(count(k, "<LineString>"), 2u);
  EXPECT_EQ(count(x, "<trkseg>"), 2u);
  // The second stretch starts at the first point after the gap.
  char first_after[96];
  std::snprintf(first_after, sizeof first_after, "<trkseg>\n<trkpt lat=\"%.9f\"", g[brk].lat_deg);
  EXPECT_NE(x.find(first_after), std::string::npos);
  // Without a gap: one line, as before.
  ASSERT_TRUE(writeKml(kml, p, {}, {}, error)) << error;
  EXPECT_EQ(count(test::readFile(kml), "<MultiGeometry>"), 0u);
}
