// The pixel-column reduction: bounded output, spikes kept, lattice anchored to absolute time; the
// plots' self-drawn axes: ticks, labels and positions follow the ranges shown.
#include <QTest>
#include <cmath>
#include <vector>

#include "ui/plot/axis_layer.hpp"
#include "ui/plot/history.hpp"
#include "ui/plot/reduce.hpp"
#include "ui/plot/time_axis.hpp"
#include "ui/plot/time_plot.hpp"
#include "ui/plot/trace_layer.hpp"

using sd::ui::reduceToColumns;
using sd::ui::YRange;

class PlotReduceTest : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void boundedAndKeepsSpikes() {
    // One hour at 207 Hz of a slow sine with one single-sample spike.
    const std::size_t n = 3600 * 207;
    std::vector<double> t(n);
    std::vector<float> y(n);
    for (std::size_t i = 0; i < n; ++i) {
      t[i] = static_cast<double>(i) / 207.0;
      y[i] = static_cast<float>(std::sin(t[i] / 100.0));
    }
    y[n / 3] = 50.0f;
    QList<QPointF> out;
    YRange r;
    reduceToColumns(t.data(), y.data(), n, 0.0, t.back(), 1000, out, r);
    // At most 4 points per column plus the edge samples (lattice columns may split one pixel in two).
    QVERIFY(out.size() <= 4 * 1002);
    QVERIFY(out.size() > 1000);
    QCOMPARE(r.max, 50.0);
    bool spike = false;
    for (const QPointF& p : out) spike = spike || p.y() == 50.0;
    QVERIFY(spike);
    // Time order is kept (a line through the points must not zig-zag back).
    for (qsizetype i = 1; i < out.size(); ++i) QVERIFY(out[i].x() >= out[i - 1].x());
  }

  void latticeAnchoredWhilePanning() {
    // Panning by exactly one column width must give the same points for the columns both views
    // share: no shimmer. 20,000 samples over 100 s into 200 columns of 0.5 s.
    const std::size_t n = 20000;
    std::vector<double> t(n);
    std::vector<float> y(n);
    for (std::size_t i = 0; i < n; ++i) {
      t[i] = 0.005 * static_cast<double>(i + 1);
      y[i] = static_cast<float>(std::sin(0.37 * static_cast<double>(i)) * std::cos(0.011 * static_cast<double>(i)));
    }
    QList<QPointF> a, b;
    YRange ra, rb;
    reduceToColumns(t.data(), y.data(), n, 10.0, 60.0, 100, a, ra);
    reduceToColumns(t.data(), y.data(), n, 10.5, 60.5, 100, b, rb);
    auto inside = [](const QList<QPointF>& pts, double lo, double hi) {
      QList<QPointF> r;
      for (const QPointF& p : pts)
        if (p.x() >= lo && p.x() < hi) r.append(p);
      return r;
    };
    const QList<QPointF> sa = inside(a, 11.0, 59.0), sb = inside(b, 11.0, 59.0);
    QVERIFY(sa.size() > 100);
    QCOMPARE(sa, sb);
  }

  void pyramidGivesTheSameResult() {
    // Random-ish data with NaN stretches (sigma channels are NaN without aiding), many zoom levels
    // and offsets: the pyramid path must reproduce the sample-by-sample reduction exactly
    // (tests/ui/test_plot_pyramid.cpp checks both against a brute-force reduction).
    const std::size_t n = 100003;
    std::vector<double> t(n);
    std::vector<float> y(n);
    unsigned state = 7u;
    for (std::size_t i = 0; i < n; ++i) {
      state = state * 1664525u + 1013904223u;
      t[i] = 0.0048 * static_cast<double>(i);
      y[i] = static_cast<float>(state >> 8) / 16777216.0f;
      if ((i / 1000) % 7 == 3) y[i] = std::nanf("");
    }
    sd::ui::MinMaxPyramid pyramid;
    pyramid.update(y.data(), n);
    QCOMPARE(pyramid.levels(), 4);  // 16, 256, 4096, 65536 samples a block
    for (double span : {480.0, 100.0, 17.3}) {
      for (double t0 : {0.0, 3.1, 123.4}) {
        QList<QPointF> plain, fast;
        YRange rp, rf;
        reduceToColumns(t.data(), y.data(), n, t0, t0 + span, 300, plain, rp);
        reduceToColumns(t.data(), y.data(), n, t0, t0 + span, 300, fast, rf, &pyramid);
        QCOMPARE(fast, plain);
        QCOMPARE(rf.min, rp.min);
        QCOMPARE(rf.max, rp.max);
      }
    }
  }

  void nanSkippedAndFewPointsRaw() {
    std::vector<double> t{0, 1, 2, 3};
    std::vector<float> y{1.0f, std::nanf(""), 3.0f, 4.0f};
    QList<QPointF> out;
    YRange r;
    reduceToColumns(t.data(), y.data(), t.size(), 0.0, 3.0, 100, out, r);
    QCOMPARE(out.size(), 3);
    QCOMPARE(r.min, 1.0);
    QCOMPARE(r.max, 4.0);
  }

  // compactColumns (what TimePlot paints for solid pens): per pixel column the same vertical span
  // [lowest, highest pixel] as the polyline's points, as one vertical segment (<= 2 points a column,
  // same x), in column order; single-point columns unchanged. Exact: it only selects coordinates.
  void compactKeepsColumnSpans() {
    QPolygonF line;
    unsigned state = 12345u;
    auto rnd = [&] { state = state * 1664525u + 1013904223u; return static_cast<double>(state >> 8) / 16777216.0; };
    double x = 66.3;
    for (int k = 0; k < 5000; ++k) {
      x += rnd() < 0.2 ? 1.0 : 0.27;  // 1 to 4 points a pixel column, and single-point columns
      line.append(QPointF(x, 20.0 + 100.0 * rnd()));
    }
    const QPolygonF orig = line;
    sd::ui::compactColumns(line);
    auto spans = [](const QPolygonF& l) {
      std::vector<std::pair<double, std::pair<double, double>>> s;  // column, (lo, hi)
      for (const QPointF& p : l) {
        const double c = std::floor(p.x());
        if (s.empty() || s.back().first != c) s.push_back({c, {p.y(), p.y()}});
        auto& [lo, hi] = s.back().second;
        lo = std::min(lo, p.y());
        hi = std::max(hi, p.y());
      }
      return s;
    };
    const auto a = spans(orig), b = spans(line);
    QCOMPARE(b.size(), a.size());
    for (std::size_t c = 0; c < a.size(); ++c) {
      QCOMPARE(b[c].first, a[c].first);
      QCOMPARE(b[c].second.first, a[c].second.first);
      QCOMPARE(b[c].second.second, a[c].second.second);
    }
    QVERIFY(line.size() <= 2 * static_cast<qsizetype>(a.size()));
    QVERIFY(line.size() < orig.size());
    for (qsizetype k = 1; k < line.size(); ++k)
      if (std::floor(line[k].x()) == std::floor(line[k - 1].x())) QCOMPARE(line[k].x(), line[k - 1].x());
  }

  // History columns grow without moving (no copy, no reallocation spike): the data pointer of a
  // column is the same after 2^21 appends (past the doublings at 2^19 and 2^20 that a vector would
  // copy at), every value is intact, the memory held follows the size (pages written, not a
  // doubled capacity), a copy is independent, and reset empties it.
  void historyColumnsNeverMove() {
    sd::ui::History h(1);
    float v = 0.0f;
    h.append(0.0, {&v, 1});
    const float* first = h.channel(0).data();
    const double* first_t = h.time().data();
    constexpr std::size_t n = std::size_t{1} << 21;
    for (std::size_t i = 1; i < n; ++i) {
      v = static_cast<float>(i);
      h.append(static_cast<double>(i) / 207.0, {&v, 1});
    }
    QCOMPARE(h.size(), n);
    if (h.channel(0).mapped()) {
      QCOMPARE(h.channel(0).data(), first);
      QCOMPARE(h.time().data(), first_t);
      // 12 bytes a sample for the columns plus ~1.07 for the pyramid; a doubling vector would hold
      // up to 24: within 1 % of the size-based figure.
      const double per_sample = static_cast<double>(h.bytes()) / static_cast<double>(n);
      QVERIFY2(per_sample < 12.0 * 1.01 + 1.2, qPrintable(QString::number(per_sample)));
    }
    for (std::size_t i = 0; i < n; i += 4099) {
      QCOMPARE(h.channel(0)[i], static_cast<float>(i));
      QCOMPARE(h.time()[i], static_cast<double>(i) / 207.0);
    }
    const sd::ui::History copy = h;
    h.reset(1);
    QVERIFY(h.empty());
    QCOMPARE(copy.size(), n);
    QCOMPARE(copy.channel(0).back(), static_cast<float>(n - 1));
    v = 7.0f;
    h.append(1.0, {&v, 1});
    QCOMPARE(h.channel(0).back(), 7.0f);
  }

  // Issue 16: a trace is never drawn across a link gap, and the yaw plot speaks the CSV's and the PDF's
  // convention (0..360 deg) in its labels and readout, while its (unwrapped) trace runs on through
  // north: a heading jittering about north is one line, not two bands at 0 and 360.
  void gapsCutTheTraceAndHeadingReadsLikeACompass() {
    sd::ui::History h(1);
    for (int i = 0; i <= 2000; ++i) {
      const double t = i * 0.01;
      if (t > 8.0 && t < 10.0) continue;  // 2 s without a sample: the link was lost
      const float yaw = static_cast<float>(300.0 + 6.0 * t);  // unwrapped: through north at t = 10 s
      h.append(t, {&yaw, 1});
    }
    const sd::ui::Intervals gaps{{8.0, 10.0}}, none;
    sd::ui::TimeAxis axis;
    axis.setExtent(0.0, 20.0);
    sd::ui::TimePlot plot(&axis, QStringLiteral("yaw [deg]"), QStringLiteral("deg"));
    plot.addSeries({QStringLiteral("yaw"), &h, 0, Qt::blue});
    plot.resize(800, 300);
    plot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    plot.refresh();
    QCOMPARE(plot.lastPieceCount(), 1);  // no gaps given: one line
    plot.setGaps(&gaps);
    plot.setValueModulus(360.0);
    axis.setRange(0.0, 19.0);
    plot.refresh();
    QCOMPARE(plot.lastPieceCount(), 2);  // cut at the gap, not at north
    const auto& values = plot.axes().valueTicks();
    QVERIFY(values.back() > 360.0);  // the ticks past north...
    const double step = values[1] - values[0];
    QVERIFY2(std::abs(360.0 / step - std::round(360.0 / step)) < 1e-9, qPrintable(QString::number(step)));
    for (std::size_t k = 0; k < values.size(); ++k) {
      const double label = std::fmod(values[k], 360.0);  // ...read as a compass does
      QCOMPARE(plot.axes().yTicks()[k].label.text(), QString::asprintf("%.4g", label));
    }
    plot.setCursorTime(15.0, true);  // 390 deg unwrapped: 30 deg
    QVERIFY2(plot.readoutText().contains(QStringLiteral("yaw 30.00")), qPrintable(plot.readoutText()));
    plot.setGaps(&none);
    axis.setRange(0.0, 20.0);
    plot.refresh();
    QCOMPARE(plot.lastPieceCount(), 1);
    // Turning more than a full circle in view (300 -> 720 deg over 70 s): drawn wrapped into [0, 360),
    // cut at each of the two wraps, the axis on 0..360.
    for (int i = 2001; i <= 7000; ++i) {
      const float yaw = static_cast<float>(300.0 + 6.0 * i * 0.01);
      h.append(i * 0.01, {&yaw, 1});
    }
    axis.setExtent(0.0, 70.0);
    axis.setRange(0.0, 70.0);
    plot.refresh();
    QCOMPARE(plot.lastPieceCount(), 3);
    QVERIFY(plot.yRange().first < 0.0 + 1e-9 && plot.yRange().first > -30.0 && plot.yRange().second < 390.0);
  }

  // A TimePlot's axes (drawn by AxisLayer, not Qt Charts): the value range holds the data with the
  // 6 % padding; the value ticks are every multiple of a 1/2/5 x 10^k step inside it (3 to 8 of
  // them), labelled %.4g, at the pixel the trace mapping gives that value; the time ticks likewise
  // (%.6g, about 6 intervals) and they follow a zoom; a log plot ticks the decades, labelled %g.
  void axesFollowTheRanges() {
    sd::ui::History h(2);
    for (int i = 0; i <= 2000; ++i) {
      const float v[2] = {static_cast<float>(3.0 * std::sin(i / 100.0)),
                          static_cast<float>(std::pow(10.0, -2.0 + 4.0 * i / 2000.0))};
      h.append(i * 0.01, v);
    }
    sd::ui::TimeAxis axis;
    axis.setExtent(0.0, 20.0);
    sd::ui::TimePlot plot(&axis, QStringLiteral("angle [deg]"), QStringLiteral("deg"));
    plot.addSeries({QStringLiteral("a"), &h, 0, Qt::red});
    sd::ui::TimePlot logp(&axis, QStringLiteral("statistic"), QString(), true);
    logp.addSeries({QStringLiteral("s"), &h, 1, Qt::blue});
    for (sd::ui::TimePlot* p : {&plot, &logp}) {
      p->resize(800, 300);
      p->show();
      QVERIFY(QTest::qWaitForWindowExposed(p));
      p->refresh();
    }
    const QRectF area = plot.chart()->plotArea();
    const auto [lo, hi] = plot.yRange();
    const double data_lo = -3.0, data_hi = 3.0;  // the sine's extremes (sampled to 1e-4)
    QVERIFY(lo <= data_lo && hi >= data_hi);
    QVERIFY(hi - lo <= (data_hi - data_lo) * 1.13);
    const auto& values = plot.axes().valueTicks();
    QVERIFY(values.size() >= 3 && values.size() <= 8);
    const double step = values[1] - values[0];
    const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    QVERIFY(std::abs(mant - 1.0) < 1e-9 || std::abs(mant - 2.0) < 1e-9 || std::abs(mant - 5.0) < 1e-9);
    QVERIFY(values.front() - step < lo && values.back() + step > hi);
    for (std::size_t k = 0; k < values.size(); ++k) {
      QVERIFY(values[k] >= lo && values[k] <= hi);
      QVERIFY(std::abs(values[k] / step - std::round(values[k] / step)) < 1e-9);  // anchored at 0
      const auto& tick = plot.axes().yTicks()[k];
      QCOMPARE(tick.label.text(), QString::asprintf("%.4g", values[k]));
      QVERIFY(std::abs(tick.pos - (area.bottom() - (values[k] - lo) / (hi - lo) * area.height())) < 1e-9);
    }
    auto checkTime = [&](double t0, double t1, double step_s) {
      const auto& xs = plot.axes().xTicks();
      QCOMPARE(static_cast<double>(xs.size()), std::floor(t1 / step_s + 1e-9) - std::ceil(t0 / step_s - 1e-9) + 1.0);
      for (const auto& tick : xs) {
        const double t = t0 + (tick.pos - area.left()) / area.width() * (t1 - t0);
        QVERIFY(std::abs(t / step_s - std::round(t / step_s)) < 1e-6);
        QCOMPARE(tick.label.text(), QString::asprintf("%.6g", std::round(t / step_s) * step_s));
      }
    };
    checkTime(0.0, 20.0, 2.0);  // 20 s / 6 = 3.3: step 2
    axis.setRange(5.0, 6.0);
    plot.refresh();
    checkTime(5.0, 6.0, 0.2);   // 1 s / 6 = 0.17: step 0.2
    QCOMPARE(plot.axes().xTitle(), QStringLiteral("time [s]"));
    // Log: data 0.01 .. 100 shown over [0.01 / 1.5, 100 x 1.5]: the five decades, labelled %g.
    const auto [llo, lhi] = logp.yRange();
    QVERIFY(std::abs(llo - 0.01 / 1.5) < 1e-6 && std::abs(lhi - 150.0) < 1e-3);
    const auto& decades = logp.axes().valueTicks();
    QCOMPARE(decades.size(), std::size_t{5});
    const char* const labels[] = {"0.01", "0.1", "1", "10", "100"};
    const QRectF larea = logp.chart()->plotArea();
    for (std::size_t k = 0; k < decades.size(); ++k) {
      QCOMPARE(logp.axes().yTicks()[k].label.text(), QString::fromLatin1(labels[k]));
      const double expect = larea.bottom() - (std::log10(decades[k]) - std::log10(llo)) /
                                                 (std::log10(lhi) - std::log10(llo)) * larea.height();
      QVERIFY(std::abs(logp.axes().yTicks()[k].pos - expect) < 1e-6);
    }
  }

  // Stamps from a clock (a ROS or EuRoC log: seconds since 1970) are labelled from the first sample,
  // on round steps of that elapsed time; "%.6g" of 1.6e9 s was "1.6e+09" on every tick.
  void clockStampsAreLabelledFromTheFirstSample() {
    const double t_first = 1600000000.25;
    sd::ui::History h(1);
    for (int i = 0; i <= 2000; ++i) {
      const float v[1] = {static_cast<float>(i % 7)};
      h.append(t_first + i * 0.01, v);
    }
    sd::ui::TimeAxis axis;
    axis.setExtent(t_first, t_first + 20.0);
    QCOMPARE(axis.labelOrigin(), t_first);
    sd::ui::TimePlot plot(&axis, QStringLiteral("v"), QString());
    plot.addSeries({QStringLiteral("a"), &h, 0, Qt::red});
    plot.resize(800, 300);
    plot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    plot.refresh();
    const auto& xs = plot.axes().xTicks();
    QCOMPARE(xs.size(), std::size_t{11});  // 0, 2, ..., 20 s after the first sample
    const QRectF area = plot.chart()->plotArea();
    for (std::size_t k = 0; k < xs.size(); ++k) {
      QCOMPARE(xs[k].label.text(), QString::number(2 * static_cast<int>(k)));
      const double t = t_first + (xs[k].pos - area.left()) / area.width() * 20.0;
      QVERIFY(std::abs(t - (t_first + 2.0 * static_cast<double>(k))) < 1e-6);
    }
    QCOMPARE(plot.axes().xTitle(), QStringLiteral("time since the first sample [s]"));
    sd::ui::TimeAxis run_clock;  // a run's own clock (a day in) keeps its stamps
    run_clock.setExtent(86000.0, 86400.0);
    QCOMPARE(run_clock.labelOrigin(), 0.0);
  }
};

QTEST_MAIN(PlotReduceTest)
#include "test_plot_reduce.moc"
