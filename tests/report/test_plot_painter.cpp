// The report's pieces without a PDF: tick choice, the min/max reduction, the collector's summary, and
// annotations painted where their time says.

#include <gtest/gtest.h>

#include <QImage>
#include <QPainter>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/nav/geodesy.hpp"
#include "core/nav/units.hpp"
#include "report/pdf_report.hpp"
#include "report/plot_painter.hpp"
#include "report/report_builder.hpp"
#include "report/report_data.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/simulate.hpp"

using namespace sd;
using namespace sd::report;

TEST(PlotPainter, NiceTicksAreRoundAndCoverTheRange) {
  double step = 0.0;
  auto t = niceTicks(0.0, 29.0, 6, &step);
  EXPECT_DOUBLE_EQ(step, 5.0);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 25.0);
  t = niceTicks(-0.013, 0.021, 4, &step);
  EXPECT_DOUBLE_EQ(step, 0.01);
  EXPECT_NEAR(t.front(), -0.01, 1e-15);
  EXPECT_NEAR(t.back(), 0.02, 1e-15);
  EXPECT_TRUE(niceTicks(1.0, 1.0, 5).empty());
}

TEST(PlotPainter, MinMaxPerColumnKeepsTheEnvelope) {
  // 10 000 samples of a noisy sine over 100 columns: at most 4 points per column, and in every column
  // the kept points hold its true minimum and maximum (the drawn envelope is exact).
  const std::size_t n = 10000;
  std::vector<double> y(n);
  std::vector<long> col(n);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = std::sin(0.003 * static_cast<double>(i)) + 0.1 * std::sin(1.7 * static_cast<double>(i * i % 97));
    col[i] = static_cast<long>(i / 100);
  }
  y[4321] = std::nan("");  // a gap is kept so the line breaks there
  const auto keep = minMaxPerColumn(y, col);
  EXPECT_LE(keep.size(), 4u * 100u + 3u);
  EXPECT_NE(std::find(keep.begin(), keep.end(), 4321u), keep.end());
  for (long c = 0; c < 100; ++c) {
    double lo = INFINITY, hi = -INFINITY, klo = INFINITY, khi = -INFINITY;
    for (std::size_t i = static_cast<std::size_t>(c) * 100; i < static_cast<std::size_t>(c + 1) * 100; ++i) {
      if (std::isfinite(y[i])) lo = std::min(lo, y[i]), hi = std::max(hi, y[i]);
    }
    for (const std::size_t i : keep) {
      if (col[i] == c && std::isfinite(y[i])) klo = std::min(klo, y[i]), khi = std::max(khi, y[i]);
    }
    EXPECT_EQ(lo, klo) << "column " << c;
    EXPECT_EQ(hi, khi) << "column " << c;
  }
  EXPECT_TRUE(std::is_sorted(keep.begin(), keep.end()));
}

TEST(ReportCollector, SummaryHoldsDistanceAndFinalState) {
  // 1 m north in 100 steps and back: 2 m travelled, back at the start; yaw 90 deg.
  NavState start;
  start.lat_rad = units::degToRad(45.0);
  start.height_m = 100.0;
  start.setAttitude({0.0, 0.0, units::degToRad(90.0)});
  ReportCollector c(start);
  for (int k = 0; k <= 200; ++k) {
    PipelineOutput o;
    o.nav = start;
    o.nav.time_s = 0.01 * k;
    const double north_m = k <= 100 ? 0.01 * k : 0.01 * (200 - k);
    o.nav.lat_rad = geodeticFromNed({north_m, 0.0, 0.0}, start.position()).lat_rad;
    c.add(o);
  }
  EXPECT_NEAR(c.distance_m(), 2.0, 1e-6);  // geodetic round trip to the micrometre
  ReportData d;
  c.finish(d, false);
  ASSERT_EQ(d.series.time_s.size(), 201u);
  EXPECT_NEAR(d.series.north_m[100], 1.0, 1e-6);
  EXPECT_NEAR(d.series.yaw_deg.back(), 90.0, 1e-9);
  auto value = [&](const std::string& key) {
    for (const auto& kv : d.summary) {
      if (kv.key == key) return kv.value;
    }
    return std::string("(missing)");
  };
  EXPECT_EQ(value("distance travelled"), "2.000 m (horizontal path length)");
  EXPECT_EQ(value("duration"), "2.000 s");
  EXPECT_EQ(value("samples"), "201");
  EXPECT_NE(value("final attitude").find("yaw 90.000 deg"), std::string::npos) << value("final attitude");
  EXPECT_NE(value("final position 1-sigma").find("unaided"), std::string::npos);
}

TEST(PlotPainter, MarkersAreDrawnAtTheirTime) {
  // A figure painted twice, with a marker early and late: the annotation colour moves right with it.
  GuiAppScope gui;
  ASSERT_TRUE(gui.ok());
  ReportData d;
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.01 * k;
    d.series.time_s.push_back(t);
    d.series.vel_n_m_s.push_back(std::sin(t));
    d.series.vel_e_m_s.push_back(0.0);
    d.series.vel_d_m_s.push_back(0.0);
  }
  // The image column holding the most annotation-coloured pixels: the marker's vertical line.
  auto markerColumn = [&](double t_marker) {
    d.annotations = {{t_marker, t_marker, "m"}};
    QImage img(1200, 500, QImage::Format_RGB32);
    img.fill(Qt::white);
    {
      QPainter p(&img);
      paintFigure(p, QRectF(0, 0, 1200, 500), d, Figure::Velocity, 2.0);  // 2 px a point: 2 px lines
    }
    std::vector<int> count(static_cast<std::size_t>(img.width()), 0);
    for (int y = 0; y < img.height(); ++y) {
      for (int x = 0; x < img.width(); ++x) {
        const QRgb c = img.pixel(x, y);
        if (qRed(c) > 180 && qGreen(c) > 70 && qGreen(c) < 150 && qBlue(c) < 60) ++count[static_cast<std::size_t>(x)];
      }
    }
    const auto best = std::max_element(count.begin(), count.end());
    EXPECT_GT(*best, 100) << "no marker line at t = " << t_marker;
    return static_cast<double>(best - count.begin());
  };
  const double c2 = markerColumn(2.0), c5 = markerColumn(5.0), c8 = markerColumn(8.0);
  // The time axis is linear (5 s is midway between 2 and 8 s, to a pixel and a half) and spans most of
  // the 1200 px: 6 s of the 10 s are more than 500 px.
  EXPECT_NEAR(c5 - c2, c8 - c5, 1.5);
  EXPECT_GT(c8 - c2, 500.0);
}

TEST(ReportBuilder, ReportFromSamplesForTheWindow) {
  // The seed's push (1 m north and back, IMU300CC errors) with ZUPT: the report's distance is the
  // path's 2 m to within the aided solution's error (centimetres at the stops; 0.1 m is generous),
  // the rows are those inside the range and only the annotations that overlap it are kept.
  std::string error;
  const auto scenario = sim::makeScenario("seed_push", {}, error);
  ASSERT_TRUE(scenario) << error;
  const auto run = sim::simulate(*scenario, *sim::imuPreset("imu300cc"), 2003);
  std::vector<ImuSample> samples;
  for (const auto& s : run) samples.push_back(s.imu);
  PipelineOptions o;
  o.initial = sim::Simulator(*scenario, *sim::imuPreset("imu300cc"), 2003).initialTruth().nav;
  o.aiding = AidingMode::Zupt;
  // Rows to 20 s: the push out (10-12 s) and back (17-19 s) are both inside.
  const std::vector<ExportAnnotation> ann = {{10.0, 10.0, "push"}, {25.0, 26.0, "after the range"}};
  const ReportData d = reportFromSamples(samples, o, true, ann, "session", 0.0, 20.0);
  const auto inside = std::count_if(samples.begin(), samples.end(), [](const ImuSample& s) { return s.time_s <= 20.0; });
  ASSERT_EQ(d.series.time_s.size(), static_cast<std::size_t>(inside));
  ASSERT_EQ(d.annotations.size(), 1u);
  auto value = [&](const std::string& key) {
    for (const auto& kv : d.summary) {
      if (kv.key == key) return kv.value;
    }
    return std::string("(missing)");
  };
  double distance = 0.0;
  ASSERT_EQ(std::sscanf(value("distance travelled").c_str(), "%lf", &distance), 1) << value("distance travelled");
  EXPECT_NEAR(distance, 2.0, 0.1);
  EXPECT_NE(value("processing").find("aiding zupt (RTS smoothed)"), std::string::npos) << value("processing");
  EXPECT_EQ(d.subtitle, "session");
  EXPECT_FALSE(d.budget.empty());
  ASSERT_GE(d.sections.size(), 3u);
  GuiAppScope gui;
  QString qerror;
  EXPECT_TRUE(writePdfReport(d, QString::fromStdString(::testing::TempDir() + "session.pdf"), &qerror))
      << qerror.toStdString();
}

TEST(ReportCollector, AGapIsListedAndAddsNoDistance) {
  // 1 m north over 2 s, 4 s without samples, then a further 1 m: 2 m travelled, not the jump.
  NavState start;
  start.lat_rad = units::degToRad(45.0);
  ReportCollector c(start);
  for (int k = 0; k <= 200; ++k) {
    PipelineOutput o;
    o.nav = start;
    o.nav.time_s = 0.01 * k + (k > 100 ? 4.0 : 0.0);
    const double north_m = k <= 100 ? 0.01 * k : 5.0 + 0.01 * (k - 100);  // 4 m across the gap
    o.nav.lat_rad = geodeticFromNed({north_m, 0.0, 0.0}, start.position()).lat_rad;
    if (k == 101) o.gap_before_s = 4.0;
    c.add(o);
  }
  EXPECT_NEAR(c.distance_m(), 1.99, 1e-6);  // 199 steps of 1 cm; the 4 m across the gap is unknown path
  ReportData d;
  c.finish(d, false);
  ASSERT_EQ(d.series.gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(d.series.gaps[0].first, 1.0);
  EXPECT_DOUBLE_EQ(d.series.gaps[0].second, 5.01);
  bool listed = false;
  for (const auto& kv : d.summary) listed = listed || (kv.key == "link gaps" && kv.value.rfind("1, 4.010 s", 0) == 0);
  EXPECT_TRUE(listed);
}

TEST(PlotPainter, AGapIsShadedAndNoLineCrossesIt) {
  GuiAppScope gui;
  ASSERT_TRUE(gui.ok());
  ReportData d;
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.01 * k;
    if (t > 3.0 && t < 7.0) continue;
    d.series.time_s.push_back(t);
    d.series.vel_n_m_s.push_back(t < 5.0 ? 0.0 : 1.0);  // a jump across the gap: a line would be diagonal
    d.series.vel_e_m_s.push_back(0.5);
    d.series.vel_d_m_s.push_back(-0.5);
  }
  d.series.gaps = {{3.0, 7.0}};
  QImage img(1200, 500, QImage::Format_RGB32);
  img.fill(Qt::white);
  {
    QPainter p(&img);
    paintFigure(p, QRectF(0, 0, 1200, 500), d, Figure::Velocity, 2.0);
  }
  // Saturated (line-coloured) pixels per column, and grey ones.
  std::vector<int> lines(static_cast<std::size_t>(img.width()), 0), grey(lines.size(), 0);
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = QColor(img.pixel(x, y));
      if (c.hsvSaturation() > 120 && c.value() > 60) ++lines[static_cast<std::size_t>(x)];
      if (c.hsvSaturation() < 20 && c.value() > 150 && c.value() < 235) ++grey[static_cast<std::size_t>(x)];
    }
  }
  // The plot spans ~0..10 s over most of the 1200 px: columns near 5 s lie inside the gap, ~2 and
  // ~8.5 s outside. The legend sits in a corner, away from the middle.
  const auto at = [&](double frac) { return static_cast<std::size_t>(frac * img.width()); };
  int inside_lines = 0, inside_grey = 0, outside_lines = 0;
  for (std::size_t x = at(0.47); x < at(0.53); ++x) inside_lines += lines[x], inside_grey += grey[x];
  for (std::size_t x = at(0.2); x < at(0.26); ++x) outside_lines += lines[x];
  EXPECT_EQ(inside_lines, 0);
  EXPECT_GT(inside_grey, 100 * static_cast<int>(at(0.53) - at(0.47)));
  EXPECT_GT(outside_lines, 3 * static_cast<int>(at(0.26) - at(0.2)));
}
