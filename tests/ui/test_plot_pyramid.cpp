// The pixel-column reduction against a brute-force one, on random data with spikes, NaN stretches
// and irregular sampling (jitter and gaps, which the column-end search must survive): every
// column's min and max (values and times, exactly), first and last sample are in the reduced
// polyline, nothing else is, for the whole range and zoomed/panned ranges, with and without the
// min/max pyramid; the pyramid's blocks equal brute-force min/max, built at once or on append; the
// column cache changes nothing while streaming, panning, zooming or after a new generation.
#include <QTest>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "ui/plot/history.hpp"
#include "ui/plot/reduce.hpp"

using sd::ui::BlockSummary;
using sd::ui::MinMaxPyramid;
using sd::ui::reduceToColumns;
using sd::ui::YRange;

namespace {

struct Series {
  std::vector<double> t;
  std::vector<float> y;
};

// n samples at ~207 Hz with +-20 % jitter, a few multi-second gaps, uniform noise, single-sample
// spikes of +-50 (1 in 500) and NaN stretches (1 in 20,000 starts one of 1..3000 samples).
Series randomSeries(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Series s;
  s.t.resize(n);
  s.y.resize(n);
  double t = 12.345;
  std::size_t nan_left = 0;
  for (std::size_t i = 0; i < n; ++i) {
    t += (0.8 + 0.4 * u(rng)) / 207.0;
    if (u(rng) < 1e-4) t += 5.0 * u(rng);
    s.t[i] = t;
    double v = u(rng) - 0.5 + std::sin(t / 30.0);
    if (u(rng) < 2e-3) v += u(rng) < 0.5 ? 50.0 : -50.0;
    if (nan_left == 0 && u(rng) < 5e-5) nan_left = 1 + static_cast<std::size_t>(3000 * u(rng));
    if (nan_left > 0) {
      --nan_left;
      v = std::nan("");
    }
    s.y[i] = static_cast<float>(v);
  }
  return s;
}

// The reduction spelled out sample by sample: the samples in [t0, t1] plus one either side; with
// more than 4 a column, columns on the absolute lattice k w (a column starts at its first sample
// and ends at the lattice line after it), each contributing first, min, max, last (first
// occurrences, NaN skipped), in time order without repeats.
QList<QPointF> bruteForce(const Series& s, double t0, double t1, int columns) {
  const std::size_t n = s.t.size();
  std::size_t i0 = 0, i1 = n;
  while (i0 < n && s.t[i0] < t0) ++i0;
  while (i1 > 0 && s.t[i1 - 1] > t1) --i1;
  if (i0 > 0) --i0;
  if (i1 < n) ++i1;
  QList<QPointF> out;
  auto pt = [&](std::size_t i) { return QPointF(s.t[i], static_cast<double>(s.y[i])); };
  if (i1 - i0 <= 4 * static_cast<std::size_t>(columns)) {
    for (std::size_t i = i0; i < i1; ++i)
      if (!std::isnan(s.y[i])) out.append(pt(i));
    return out;
  }
  const double w = (t1 - t0) / columns;
  std::size_t i = i0;
  while (i < i1) {
    const double end_t = (std::floor(s.t[i] / w) + 1.0) * w;
    std::size_t j = i + 1;
    while (j < i1 && s.t[j] < end_t) ++j;
    std::vector<std::size_t> valid;
    for (std::size_t k = i; k < j; ++k)
      if (!std::isnan(s.y[k])) valid.push_back(k);
    i = j;
    if (valid.empty()) continue;
    std::size_t lo = valid.front(), hi = valid.front();
    for (std::size_t k : valid) {
      if (s.y[k] < s.y[lo]) lo = k;
      if (s.y[k] > s.y[hi]) hi = k;
    }
    std::vector<std::size_t> keep{valid.front(), std::min(lo, hi), std::max(lo, hi), valid.back()};
    std::size_t prev = n;
    for (std::size_t k : keep) {
      if (k != prev) out.append(pt(k));
      prev = k;
    }
  }
  return out;
}

}  // namespace

class PlotPyramidTest : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void reductionEqualsBruteForce() {
    const Series s = randomSeries(200003, 11u);
    MinMaxPyramid pyramid;
    pyramid.update(s.y.data(), s.y.size());
    QVERIFY(pyramid.levels() >= 4);
    const double a = s.t.front(), b = s.t.back();
    std::mt19937 rng(5u);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    struct View {
      double t0, t1;
      int columns;
    };
    // Whole range at several widths, then random zooms (spans from 0.05 s to most of the run) and pans.
    std::vector<View> views{{a, b, 1}, {a, b, 450}, {a, b, 1600}, {a - 10.0, b + 10.0, 333}};
    for (int k = 0; k < 40; ++k) {
      const double span = (b - a) * std::pow(10.0, -4.5 * u(rng));
      const double t0 = a - 0.05 * (b - a) + u(rng) * (b - a);
      views.push_back({t0, t0 + span, 50 + static_cast<int>(1500 * u(rng))});
    }
    int reduced_views = 0;
    for (const View& v : views) {
      const QList<QPointF> expected = bruteForce(s, v.t0, v.t1, v.columns);
      QList<QPointF> plain, fast;
      YRange rp, rf;
      reduceToColumns(s.t.data(), s.y.data(), s.t.size(), v.t0, v.t1, v.columns, plain, rp);
      reduceToColumns(s.t.data(), s.y.data(), s.t.size(), v.t0, v.t1, v.columns, fast, rf, &pyramid);
      QCOMPARE(plain, expected);
      QCOMPARE(fast, expected);
      QCOMPARE(rf.valid, rp.valid);
      QCOMPARE(rf.min, rp.min);
      QCOMPARE(rf.max, rp.max);
      // Bounded: at most 4 points a column, plus the edge samples and lattice columns split by the
      // view's edges (one either side).
      QVERIFY(expected.size() <= 4 * (v.columns + 2) + 2);
      const auto in_view = std::upper_bound(s.t.begin(), s.t.end(), v.t1) - std::lower_bound(s.t.begin(), s.t.end(), v.t0);
      if (in_view > 4 * v.columns + 2) ++reduced_views;
    }
    // The views really exercise the reduction, not only the few-samples path (and vice versa).
    QVERIFY(reduced_views > 10);
    QVERIFY(reduced_views < static_cast<int>(views.size()));
  }

  void spikesSurviveWholeHour() {
    // Every spike of a 1-hour record is visible at 1 px a column whatever the zoom: the column
    // holding it reports it as its max (or min), so the plotted polyline reaches it exactly.
    const Series s = randomSeries(3600 * 207, 3u);
    MinMaxPyramid pyramid;
    pyramid.update(s.y.data(), s.y.size());
    QList<QPointF> out;
    YRange r;
    reduceToColumns(s.t.data(), s.y.data(), s.t.size(), s.t.front(), s.t.back(), 800, out, r, &pyramid);
    int spikes = 0;
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      if (!(std::abs(s.y[i]) > 20.0f)) continue;
      ++spikes;
      // A spike beats its column's noise (|noise + sine| < 1.5): it is that column's extreme.
      if (!out.contains(QPointF(s.t[i], static_cast<double>(s.y[i])))) {
        // Two spikes in one column: only the larger of each sign has to be drawn.
        bool beaten = false;
        for (std::size_t k = (i > 3000 ? i - 3000 : 0); k < std::min(s.y.size(), i + 3000); ++k)
          if (k != i && std::abs(s.t[k] - s.t[i]) < (s.t.back() - s.t.front()) / 800 &&
              (s.y[i] > 0 ? s.y[k] >= s.y[i] : s.y[k] <= s.y[i]))
            beaten = true;
        QVERIFY2(beaten, qPrintable(QStringLiteral("spike at %1 s lost").arg(s.t[i])));
      }
    }
    QVERIFY(spikes > 1000);
    QVERIFY(out.size() <= 4 * 802 + 2);
  }

  void cachedColumnsEqualFreshOnes() {
    // A stream growing in uneven batches, viewed whole at a stepped column width (as TimePlot does):
    // with the column cache the output is exactly the fresh reduction's, and the cache holds most
    // of the view's columns (it is really used). Then random pans and zooms of the whole run, with
    // integer column counts (compared with the brute force too) and stepped widths.
    const Series s = randomSeries(200003, 21u);
    MinMaxPyramid pyramid;
    sd::ui::ColumnCache cache;
    std::mt19937 rng(8u);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::size_t n = 20000;
    int frames = 0;
    while (n < s.t.size()) {
      pyramid.update(s.y.data(), n);
      const double t0 = s.t.front(), t1 = s.t[n - 1];
      const double w = sd::ui::latticeWidth(t0, t1, 777);
      QList<QPointF> fresh, cached;
      YRange rf, rc;
      sd::ui::reduceOnLattice(s.t.data(), s.y.data(), n, t0, t1, w, (t1 - t0) / w, fresh, rf, &pyramid);
      sd::ui::reduceOnLattice(s.t.data(), s.y.data(), n, t0, t1, w, (t1 - t0) / w, cached, rc, &pyramid, &cache, 1);
      QCOMPARE(cached, fresh);
      QCOMPARE(rc.min, rf.min);
      QCOMPARE(rc.max, rf.max);
      if (++frames > 3) QVERIFY(cache.columns() > 700);
      n += 7 + static_cast<std::size_t>(u(rng) * (u(rng) < 0.1 ? 20000 : 300));
    }
    n = s.t.size();
    pyramid.update(s.y.data(), n);
    const double a = s.t.front(), b = s.t.back();
    double t0 = a + 0.3 * (b - a), span = 60.0;
    int columns = 400;
    sd::ui::ColumnCache cache2;  // one cache per width rule (a cache holds one width)
    for (int k = 0; k < 80; ++k) {
      // Mostly small pans either way at a fixed zoom (the cache's case: view edges cut columns kept
      // whole earlier), sometimes a zoom (new width) or a jump.
      const double r = u(rng);
      if (r < 0.1) {
        span = (b - a) * std::pow(10.0, -2.5 * u(rng));
        columns = 100 + static_cast<int>(1400 * u(rng));
      } else if (r < 0.15) {
        t0 = a + u(rng) * (b - a);
      } else {
        t0 += (u(rng) - 0.5) * 0.1 * span;
      }
      for (const bool stepped : {false, true}) {
        const double w = stepped ? sd::ui::latticeWidth(t0, t0 + span, columns) : span / columns;
        const double cols = stepped ? span / w : static_cast<double>(columns);
        QList<QPointF> fresh, cached;
        YRange rf, rc;
        sd::ui::reduceOnLattice(s.t.data(), s.y.data(), n, t0, t0 + span, w, cols, fresh, rf, &pyramid);
        sd::ui::reduceOnLattice(s.t.data(), s.y.data(), n, t0, t0 + span, w, cols, cached, rc, &pyramid,
                                stepped ? &cache : &cache2, 1);
        QCOMPARE(cached, fresh);
        QCOMPARE(rc.valid, rf.valid);
        QCOMPARE(rc.min, rf.min);
        QCOMPARE(rc.max, rf.max);
        if (!stepped) QCOMPARE(cached, bruteForce(s, t0, t0 + span, columns));
      }
    }
    // New values on the same time column under a new generation (a re-run), same view: nothing
    // stale is drawn (with the old generation every column would come from the cache).
    Series other = s;
    for (float& v : other.y) v = -2.0f * v;
    MinMaxPyramid other_pyramid;
    other_pyramid.update(other.y.data(), other.y.size());
    const double w = sd::ui::latticeWidth(a, b, 900);
    QList<QPointF> before, fresh, cached;
    YRange r0, rf, rc;
    sd::ui::reduceOnLattice(s.t.data(), s.y.data(), n, a, b, w, (b - a) / w, before, r0, &pyramid, &cache, 1);
    sd::ui::reduceOnLattice(other.t.data(), other.y.data(), n, a, b, w, (b - a) / w, fresh, rf, &other_pyramid);
    sd::ui::reduceOnLattice(other.t.data(), other.y.data(), n, a, b, w, (b - a) / w, cached, rc, &other_pyramid,
                            &cache, 2);
    QCOMPARE(cached, fresh);
    QVERIFY(cached != before);
  }

  void latticeWidthSteps() {
    // Never wider than a pixel column, at most 2^(1/16) finer; constant while a span grows a little.
    std::mt19937 rng(4u);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double step = std::exp2(1.0 / 16.0);
    for (int k = 0; k < 1000; ++k) {
      const double span = std::pow(10.0, 6.0 * u(rng) - 2.0);
      const int columns = 1 + static_cast<int>(2000 * u(rng));
      const double w = sd::ui::latticeWidth(5.0, 5.0 + span, columns);
      QVERIFY(w <= span / columns);
      QVERIFY(w > span / columns / step * (1.0 - 1e-12));
    }
    // An hour streaming at 30 frames a second: the width changes about every 4.4 % of growth.
    int changes = 0;
    double last = sd::ui::latticeWidth(0.0, 3600.0, 1534);
    for (double t1 = 3600.0; t1 < 3760.0; t1 += 1.0 / 30.0) {
      const double w = sd::ui::latticeWidth(0.0, t1, 1534);
      if (w != last) ++changes;
      last = w;
    }
    QVERIFY(changes <= 1);
  }

  void pyramidBlocksAreBruteForceMinMax() {
    const Series s = randomSeries(70001, 9u);
    MinMaxPyramid at_once;
    at_once.update(s.y.data(), s.y.size());
    // Built on append, as History does: the same blocks.
    sd::ui::History h(1);
    for (std::size_t i = 0; i < s.y.size(); ++i) h.append(s.t[i], {&s.y[i], 1});
    const MinMaxPyramid& incremental = h.pyramid(0);
    QCOMPARE(incremental.levels(), at_once.levels());
    std::size_t size = 1;
    for (int l = 1; l <= at_once.levels(); ++l) {
      size *= MinMaxPyramid::kFanout;
      QCOMPARE(at_once.level(l).size(), s.y.size() / size);
      QCOMPARE(incremental.level(l).size(), at_once.level(l).size());
      for (std::size_t b = 0; b < at_once.level(l).size(); ++b) {
        BlockSummary e;
        for (std::size_t k = b * size; k < (b + 1) * size; ++k) {
          if (std::isnan(s.y[k])) continue;
          if (e.imin == BlockSummary::kNone) {
            e = {s.y[k], s.y[k], static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k)};
          }
          if (s.y[k] < e.min) { e.min = s.y[k]; e.imin = static_cast<std::uint32_t>(k); }
          if (s.y[k] > e.max) { e.max = s.y[k]; e.imax = static_cast<std::uint32_t>(k); }
        }
        for (const BlockSummary* got : {&at_once.level(l)[b], &incremental.level(l)[b]}) {
          QCOMPARE(got->imin, e.imin);
          QCOMPARE(got->imax, e.imax);
          if (e.imin != BlockSummary::kNone) {
            QCOMPARE(got->min, e.min);
            QCOMPARE(got->max, e.max);
          }
        }
      }
    }
  }
};

QTEST_GUILESS_MAIN(PlotPyramidTest)
#include "test_plot_pyramid.moc"
