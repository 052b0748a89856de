// The pixel-column reduction: bounded output, spikes kept, lattice anchored to absolute time.
#include <QTest>
#include <cmath>
#include <vector>

#include "ui/plot/reduce.hpp"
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
};

QTEST_GUILESS_MAIN(PlotReduceTest)
#include "test_plot_reduce.moc"
