// The track view's error ellipse: the 1-sigma ellipse {x : x^T P^-1 x = 1} of the north/east errors.
// What must hold: every vertex lies on it, its extent is +-sigma on each axis whatever the correlation,
// at its northernmost point the east offset is rho sigma_e (the regression of east on north), and the
// view draws it at the cursor's sample, or not at all without a positive sigma.
#include <QTest>
#include <array>
#include <cmath>
#include <limits>

#include "ui/plot/error_ellipse.hpp"
#include "ui/plot/history.hpp"
#include "ui/plot/track_view.hpp"

using sd::ui::errorEllipse;
using sd::ui::History;
using sd::ui::TrackView;

namespace {
enum { kN, kE, kSigN, kSigE, kCorr, kChannels };

QRectF extent(const QPolygonF& p) {
  double e0 = 1e300, e1 = -1e300, n0 = 1e300, n1 = -1e300;
  for (const QPointF& q : p) {
    e0 = std::min(e0, q.x());
    e1 = std::max(e1, q.x());
    n0 = std::min(n0, q.y());
    n1 = std::max(n1, q.y());
  }
  return QRectF(QPointF(e0, n0), QPointF(e1, n1));
}
}  // namespace

class TestTrackView : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void ellipseIsTheOneSigmaContour() {
    const double n = 3.0, e = -2.0, sn = 0.4, se = 1.5, rho = 0.9;
    const QPolygonF p = errorEllipse(n, e, sn, se, rho, 720);
    QCOMPARE(p.size(), 721);
    QCOMPARE(p.front(), p.back());  // closed
    const double det = 1.0 - rho * rho;
    double north_max = -1e300, east_at_north_max = 0.0;
    for (const QPointF& q : p) {
      const double zn = (q.y() - n) / sn, ze = (q.x() - e) / se;
      QVERIFY(std::abs((zn * zn - 2.0 * rho * zn * ze + ze * ze) / det - 1.0) < 1e-9);
      if (q.y() > north_max) {
        north_max = q.y();
        east_at_north_max = q.x();
      }
    }
    // Sampled every 0.5 deg: the extent is within 1 - cos(0.25 deg) of the exact +-sigma.
    const QRectF r = extent(p);
    const double tol = 1e-4;
    QVERIFY(std::abs(r.top() - (n - sn)) < tol * sn && std::abs(r.bottom() - (n + sn)) < tol * sn);
    QVERIFY(std::abs(r.left() - (e - se)) < tol * se && std::abs(r.right() - (e + se)) < tol * se);
    QVERIFY(std::abs(east_at_north_max - (e + rho * se)) < 1e-9);
  }

  void noEllipseWithoutASigma() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    QVERIFY(errorEllipse(0, 0, nan, 1.0, 0.0).isEmpty());
    QVERIFY(errorEllipse(0, 0, 1.0, 0.0, 0.0).isEmpty());
    QCOMPARE(errorEllipse(0, 0, 1.0, 1.0, nan).size(), 49);  // correlation unknown: a circle
  }

  void viewDrawsItAtTheCursor() {
    History h(kChannels);
    for (int k = 0; k < 100; ++k) {
      const float s = 0.01f * static_cast<float>(k);
      const std::array<float, kChannels> v{static_cast<float>(k), -static_cast<float>(k), s, 2.0f * s, 0.5f};
      h.append(0.1 * k, v);
    }
    TrackView view(&h, kN, kE);
    view.resize(400, 300);
    view.refresh();
    QVERIFY(view.ellipse().isEmpty());  // no uncertainty channels given
    view.setUncertainty(kSigN, kSigE, kCorr);
    view.refresh();
    QRectF r = extent(view.ellipse());  // following: the newest sample, sigma 0.99 / 1.98 m
    QVERIFY(std::abs(r.center().y() - 99.0) < 0.01 && std::abs(r.height() - 2 * 0.99) < 0.01);
    QVERIFY(std::abs(r.center().x() + 99.0) < 0.01 && std::abs(r.width() - 2 * 1.98) < 0.02);
    view.setCursorTime(5.0, true);  // sample 50
    r = extent(view.ellipse());
    QVERIFY(std::abs(r.center().y() - 50.0) < 0.01 && std::abs(r.height() - 2 * 0.5) < 0.01);
  }
};

QTEST_MAIN(TestTrackView)
#include "test_track_view.moc"
