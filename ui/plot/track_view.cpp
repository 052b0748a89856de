#include "ui/plot/track_view.hpp"

#include <QGraphicsLayout>
#include <QScatterSeries>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "ui/plot/error_ellipse.hpp"
#include "ui/plot/trace_layer.hpp"

namespace sd::ui {

namespace {
constexpr double kLeft = 60, kRight = 14, kTop = 10, kBottom = 38;

double niceStep(double span) {
  const double raw = span / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}
}  // namespace

TrackView::TrackView(const History* history, int north, int east, QWidget* parent)
    : QChartView(parent), history_(history), north_(north), east_(east) {
  auto* c = new QChart;
  c->setAnimationOptions(QChart::NoAnimation);
  c->legend()->hide();
  c->layout()->setContentsMargins(0, 0, 0, 0);
  QChart* old_chart = chart();
  setChart(c);
  // QChartView(parent) made a default chart; setChart only releases it (Qt: "the previous chart must be
  // deleted"), which LeakSanitizer reported once per plot of every window.
  delete old_chart;
  setRenderHint(QPainter::Antialiasing, false);
  setMinimumSize(220, 200);
  track_ = new TraceLayer(c);
  track_->resize(2);  // the track, the error ellipse
  track_->setZValue(50);  // above the grid
  start_ = new QScatterSeries;
  cursor_ = new QScatterSeries;
  start_->setMarkerSize(8);
  cursor_->setMarkerSize(9);
  x_ = new QValueAxis;
  y_ = new QValueAxis;
  for (QValueAxis* a : {x_, y_}) {
    a->setTickType(QValueAxis::TicksDynamic);
    a->setLabelFormat(QStringLiteral("%.4g"));
  }
  c->addAxis(x_, Qt::AlignBottom);
  c->addAxis(y_, Qt::AlignLeft);
  for (QXYSeries* s : {static_cast<QXYSeries*>(start_), static_cast<QXYSeries*>(cursor_)}) {
    c->addSeries(s);
    s->attachAxis(x_);
    s->attachAxis(y_);
  }
  setDark(false);
}

void TrackView::setDark(bool dark) {
  chart()->setTheme(dark ? QChart::ChartThemeDark : QChart::ChartThemeLight);
  chart()->legend()->hide();
  chart()->setBackgroundRoundness(0);
  const QColor fg = dark ? QColor(220, 220, 220) : QColor(30, 30, 30);
  for (QValueAxis* a : {x_, y_}) {
    QFont f = a->labelsFont();
    f.setPointSizeF(8.0);
    a->setLabelsFont(f);
    a->setTitleFont(f);
    a->setLabelsColor(fg);
    a->setTitleBrush(fg);
  }
  x_->setTitleText(QStringLiteral("East [m]"));
  y_->setTitleText(QStringLiteral("North [m]"));
  QPen p(dark ? QColor(100, 180, 255) : QColor(20, 90, 200), 1.0);
  p.setCosmetic(true);
  track_->setPen(0, p);
  QPen ep(QColor(220, 60, 50), 1.0);
  ep.setCosmetic(true);
  track_->setPen(1, ep);
  track_->update();
  start_->setColor(QColor(40, 170, 70));
  start_->setBorderColor(Qt::transparent);
  cursor_->setColor(QColor(220, 60, 50));
  cursor_->setBorderColor(Qt::transparent);
}

void TrackView::setUncertainty(int sigma_north, int sigma_east, int corr_ne) {
  sigma_n_ = sigma_north;
  sigma_e_ = sigma_east;
  corr_ = corr_ne;
}

void TrackView::resizeEvent(QResizeEvent* e) {
  QChartView::resizeEvent(e);
  chart()->setPlotArea(QRectF(kLeft, kTop, std::max(10.0, width() - kLeft - kRight),
                              std::max(10.0, height() - kTop - kBottom)));
  refresh();
}

void TrackView::thin(std::size_t from, double min_step_m) {
  const auto& n = history_->channel(north_);
  const auto& e = history_->channel(east_);
  for (std::size_t i = from; i < history_->size(); ++i) {
    const double ni = n[i], ei = e[i];
    if (thinned_.isEmpty() || std::abs(ni - last_n_) > min_step_m || std::abs(ei - last_e_) > min_step_m) {
      thinned_.append(QPointF(ei, ni));
      last_n_ = ni;
      last_e_ = ei;
    }
  }
}

void TrackView::refresh() {
  const QRectF area = chart()->plotArea();
  const auto& n = history_->channel(north_);
  const auto& e = history_->channel(east_);
  const std::size_t count = history_->size();
  if (generation_ != history_->generation() || count < scanned_) {
    generation_ = history_->generation();
    scanned_ = 0;
    n0_ = n1_ = e0_ = e1_ = 0.0;
    thinned_.clear();
  }
  const std::size_t from = scanned_;
  for (std::size_t i = from; i < count; ++i) {
    n0_ = std::min(n0_, static_cast<double>(n[i]));
    n1_ = std::max(n1_, static_cast<double>(n[i]));
    e0_ = std::min(e0_, static_cast<double>(e[i]));
    e1_ = std::max(e1_, static_cast<double>(e[i]));
  }
  scanned_ = count;
  // Equal scale: the larger of the two metres-per-pixel figures for both axes, centred on the data.
  const double m_per_px = std::max({(n1_ - n0_) * 1.1 / area.height(), (e1_ - e0_) * 1.1 / area.width(),
                                    2.0 / std::min(area.width(), area.height())});
  const double nc = 0.5 * (n0_ + n1_), ec = 0.5 * (e0_ + e1_);
  double step = niceStep(std::min(area.width(), area.height()) * m_per_px);
  // A label ("-1500" at 8 pt) needs ~45 px: on a narrow view Qt Charts would elide them ("-1...").
  while (step / m_per_px < 45.0) {
    const double p = std::pow(10.0, std::floor(std::log10(step) + 1e-9)), m = step / p;
    step = (m < 1.5 ? 2.0 : m < 3.5 ? 5.0 : 10.0) * p;
  }
  // Step before range when it grows, after when it shrinks: never a transient flood of tick labels.
  const bool grow = step > x_->tickInterval();
  for (QValueAxis* a : {x_, y_}) {
    a->setTickAnchor(0.0);
    if (grow) a->setTickInterval(step);
  }
  x_->setRange(ec - 0.5 * area.width() * m_per_px, ec + 0.5 * area.width() * m_per_px);
  y_->setRange(nc - 0.5 * area.height() * m_per_px, nc + 0.5 * area.height() * m_per_px);
  if (!grow)
    for (QValueAxis* a : {x_, y_}) a->setTickInterval(step);
  // Half-pixel thinning; the kept points stay valid while the scale is within 2x of theirs (at most
  // twice as dense as needed), else thin again from the start.
  const double min_step = 0.5 * m_per_px;
  if (thinned_.isEmpty() || min_step < thin_step_m_ || min_step > 2.0 * thin_step_m_) {
    thinned_.clear();
    thin_step_m_ = min_step;
    thin(0, min_step);
  } else {
    thin(from, thin_step_m_);
  }
  // To pixels, plus the newest sample (always drawn, so the line reaches the cursor dot).
  QPolygonF& line = track_->line(0);
  line.clear();
  px_area_ = area;
  px_x0_ = x_->min();
  px_y0_ = y_->min();
  px_scale_ = 1.0 / m_per_px;
  for (const QPointF& p : thinned_) line.append(toPixels(p.x(), p.y()));
  if (count > 0 && !(thinned_.back() == QPointF(e[count - 1], n[count - 1])))
    line.append(toPixels(e[count - 1], n[count - 1]));
  track_->setArea(area);
  track_->update();
  last_points_ = static_cast<int>(line.size());
  start_->replace(count ? QList<QPointF>{QPointF(e[0], n[0])} : QList<QPointF>{});
  setCursorTime(cursor_t_, cursor_visible_);
}

void TrackView::setCursorTime(double t_s, bool visible) {
  cursor_t_ = t_s;
  cursor_visible_ = visible;
  if (history_->empty()) {
    cursor_->clear();
    ellipse_m_.clear();
    track_->line(1).clear();
    return;
  }
  const std::size_t i = visible ? history_->nearest(t_s) : history_->size() - 1;
  const double n = history_->channel(north_)[i], e = history_->channel(east_)[i];
  cursor_->replace({QPointF(e, n)});
  ellipse_m_.clear();
  if (sigma_n_ >= 0 && sigma_e_ >= 0 && corr_ >= 0)
    ellipse_m_ = errorEllipse(n, e, history_->channel(sigma_n_)[i], history_->channel(sigma_e_)[i],
                              history_->channel(corr_)[i]);
  QPolygonF& line = track_->line(1);
  line.clear();
  for (const QPointF& p : ellipse_m_) line.append(toPixels(p.x(), p.y()));
  track_->update();
}

QPointF TrackView::toPixels(double east_m, double north_m) const {
  return QPointF(px_area_.left() + (east_m - px_x0_) * px_scale_, px_area_.bottom() - (north_m - px_y0_) * px_scale_);
}

}  // namespace sd::ui
