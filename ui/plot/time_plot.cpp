#include "ui/plot/time_plot.hpp"

#include <QGraphicsLayout>
#include <QGraphicsLineItem>
#include <QGraphicsPathItem>
#include <QFontMetricsF>
#include <QMouseEvent>
#include <QRubberBand>
#include <QValueAxis>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "ui/annotation_model.hpp"
#include "ui/plot/axis_layer.hpp"
#include "ui/plot/reduce.hpp"
#include "ui/plot/trace_layer.hpp"

namespace sd::ui {

namespace {
// Fixed margins around the plot area [px]: room for tick labels + title (left, bottom) and the
// readout line (top).
constexpr double kLeft = 66, kRight = 12, kTop = 20, kBottom = 38;

void styleAxis(QAbstractAxis* a, const QString& title) {
  QFont f = a->labelsFont();
  f.setPointSizeF(8.0);
  a->setLabelsFont(f);
  a->setTitleFont(f);
  a->setTitleText(title);
}
}  // namespace

// The chart's background, instead of Qt Charts' (a rectangle drawn with pen and brush goes through
// the span rasteriser, which in Qt 6.4 hands any fill of 96 rows or more to the global thread pool
// and waits for it: on two shared cores the hand-off (futex waits) cost more than the fill, ~7 % of
// a frame in perf). A solid brush takes QPainter's direct rectangle fill; a gradient (dark theme) is
// filled in bands of 64 rows, each under that threshold. Same pixels.
class BackgroundItem : public QGraphicsItem {
 public:
  explicit BackgroundItem(QGraphicsItem* parent) : QGraphicsItem(parent) { setAcceptedMouseButtons(Qt::NoButton); }
  void setBrush(const QBrush& brush) {
    brush_ = brush;
    update();
  }
  void setRect(const QRect& rect) {
    if (rect == rect_) return;
    prepareGeometryChange();
    rect_ = rect;
  }
  QRectF boundingRect() const override { return QRectF(rect_); }
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override {
    if (brush_.style() == Qt::SolidPattern) {
      p->fillRect(rect_, brush_.color());
      return;
    }
    // Bands must share one gradient: a gradient relative to the filled rectangle (Qt Charts' themes)
    // is made absolute over the whole background first.
    QBrush brush = brush_;
    if (const QGradient* g = brush_.gradient(); g && g->type() == QGradient::LinearGradient &&
                                                 g->coordinateMode() == QGradient::ObjectBoundingMode) {
      const auto* lin = static_cast<const QLinearGradient*>(g);
      const QRectF r(rect_);
      auto at = [&](QPointF u) { return QPointF(r.left() + u.x() * r.width(), r.top() + u.y() * r.height()); };
      QLinearGradient abs(at(lin->start()), at(lin->finalStop()));
      abs.setStops(lin->stops());
      abs.setSpread(lin->spread());
      brush = QBrush(abs);
    } else if (brush_.gradient()) {
      p->fillRect(rect_, brush_);  // any other gradient: one fill
      return;
    }
    for (int y = rect_.top(); y <= rect_.bottom(); y += 64)
      p->fillRect(QRect(rect_.left(), y, rect_.width(), std::min(64, rect_.bottom() + 1 - y)), brush);
  }

 private:
  QRect rect_;
  QBrush brush_;
};

// The readout line above the plot area: coloured squares and plain text, painted with drawText (a
// QGraphicsTextItem re-parses and lays out HTML on every change, i.e. every frame while streaming).
class ReadoutItem : public QGraphicsItem {
 public:
  struct Part {
    QColor color;  // valid: a square of this colour before the text
    QString text;
  };
  explicit ReadoutItem(QGraphicsItem* parent) : QGraphicsItem(parent) { setAcceptedMouseButtons(Qt::NoButton); }
  void setStyle(const QFont& font, const QColor& text) {
    font_ = font;
    text_ = text;
    update();
  }
  void setParts(std::vector<Part>&& parts, double width) {
    if (width != width_) prepareGeometryChange();
    width_ = width;
    if (parts.size() == parts_.size() &&
        std::equal(parts.begin(), parts.end(), parts_.begin(),
                   [](const Part& a, const Part& b) { return a.color == b.color && a.text == b.text; }))
      return;
    parts_ = std::move(parts);
    update();
  }
  QRectF boundingRect() const override { return QRectF(0, 0, width_, kTop); }
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override {
    p->save();
    p->setClipRect(boundingRect());
    p->setFont(font_);
    const QFontMetricsF fm(font_);
    const double base = 0.5 * (kTop + fm.ascent() - fm.descent());
    double x = 4;
    for (const Part& part : parts_) {
      if (part.color.isValid()) {
        const double side = std::round(0.7 * fm.ascent());
        p->fillRect(QRectF(x, base - side, side, side), part.color);
        x += side + 4;
      }
      p->setPen(text_);
      p->drawText(QPointF(x, base), part.text);
      x += fm.horizontalAdvance(part.text);
    }
    p->restore();
  }

 private:
  QFont font_;
  QColor text_;
  double width_ = 0;
  std::vector<Part> parts_;
};

TimePlot::TimePlot(TimeAxis* axis, const QString& y_title, const QString& unit, bool log_y, QWidget* parent)
    : QChartView(parent), axis_(axis), unit_(unit), log_y_(log_y) {
  auto* c = new QChart;
  c->setAnimationOptions(QChart::NoAnimation);
  c->legend()->hide();
  c->setBackgroundRoundness(0);
  c->layout()->setContentsMargins(0, 0, 0, 0);
  QChart* old_chart = chart();
  setChart(c);
  // QChartView(parent) made a default chart; setChart only releases it (Qt: "the previous chart must be
  // deleted"), which LeakSanitizer reported once per plot of every window.
  delete old_chart;
  setRenderHint(QPainter::Antialiasing, false);
  setRubberBand(QChartView::NoRubberBand);
  setMinimumSize(260, 140);
  setMouseTracking(true);
  // The chart's background covers the whole viewport: the viewport's own fill would paint every
  // pixel twice (3 % of a frame, measured).
  viewport()->setAutoFillBackground(false);
  viewport()->setAttribute(Qt::WA_OpaquePaintEvent);

  background_ = new BackgroundItem(c);
  background_->setZValue(-100);
  axes_ = new AxisLayer(c);
  axes_->setZValue(40);  // below the traces
  axes_->setMargins(kLeft, kBottom);
  axes_->setTitles(QStringLiteral("time [s]"), y_title);
  // Never shown and never given a range: it only carries the chart theme's fonts and pens.
  theme_axis_ = new QValueAxis;
  styleAxis(theme_axis_, y_title);
  c->addAxis(theme_axis_, Qt::AlignLeft);
  theme_axis_->setVisible(false);

  traces_ = new TraceLayer(c);
  traces_->setZValue(50);  // above the grid, below the overlays
  shade_ = new RectLayer(c);
  ranges_ = new RectLayer(c);
  gap_layer_ = new RectLayer(c);
  marks_ = new QGraphicsPathItem(c);
  cursor_line_ = new QGraphicsLineItem(c);
  cursor_line_->hide();
  readout_ = new ReadoutItem(c);
  readout_->setPos(kLeft - 4, 0);
  for (QGraphicsItem* i : {static_cast<QGraphicsItem*>(shade_), static_cast<QGraphicsItem*>(ranges_),
                           static_cast<QGraphicsItem*>(gap_layer_),
                           static_cast<QGraphicsItem*>(marks_), static_cast<QGraphicsItem*>(cursor_line_),
                           static_cast<QGraphicsItem*>(readout_)})
    i->setZValue(100);
  setDark(false);
}

void TimePlot::addSeries(const SeriesSpec& spec) {
  series_.push_back({spec, {}, {}});
  traces_->resize(series_.size());
  have_drawn_ = false;
  applyPens();
}

void TimePlot::setValueModulus(double m) {
  modulus_ = m;
  axes_->setLabelModulus(m);
  have_y_ = false;  // new ticks at the next refresh
}

void TimePlot::setDark(bool dark) {
  dark_ = dark;
  chart()->setTheme(dark ? QChart::ChartThemeDark : QChart::ChartThemeLight);
  background_->setBrush(chart()->backgroundBrush());
  chart()->setBackgroundVisible(false);
  chart()->legend()->hide();
  chart()->setBackgroundRoundness(0);
  const QColor fg = dark ? QColor(220, 220, 220) : QColor(30, 30, 30);
  styleAxis(theme_axis_, axes_->yTitle());
  theme_axis_->setVisible(false);
  axes_->setStyle(theme_axis_->labelsFont(), fg, theme_axis_->gridLinePen(), theme_axis_->linePen());
  readout_->setStyle(theme_axis_->labelsFont(), fg);
  shade_->setColor(dark ? QColor(90, 200, 120, 55) : QColor(40, 160, 80, 45));
  ranges_->setColor(dark ? QColor(240, 180, 60, 45) : QColor(230, 150, 20, 40));
  gap_layer_->setColor(dark ? QColor(200, 200, 200, 50) : QColor(90, 90, 90, 55));
  marks_->setPen(QPen(dark ? QColor(255, 190, 70) : QColor(200, 110, 0), 1.0));
  cursor_line_->setPen(QPen(dark ? QColor(200, 200, 200) : QColor(90, 90, 90), 1.0, Qt::DashLine));
  applyPens();
}

void TimePlot::applyPens() {
  for (std::size_t i = 0; i < series_.size(); ++i) {
    QPen p(series_[i].spec.color, 1.0);
    p.setCosmetic(true);
    if (series_[i].spec.dashed) p.setStyle(Qt::DashLine);
    traces_->setPen(i, p);
  }
  traces_->update();
}

void TimePlot::resizeEvent(QResizeEvent* e) {
  QChartView::resizeEvent(e);
  background_->setRect(QRect(0, 0, width(), height()));
  chart()->setPlotArea(QRectF(kLeft, kTop, std::max(10.0, width() - kLeft - kRight),
                              std::max(10.0, height() - kTop - kBottom)));
  refresh();
}

double TimePlot::timeAtX(double x) const {
  const QRectF a = chart()->plotArea();
  return axis_->start() + (x - a.left()) / a.width() * (axis_->end() - axis_->start());
}
double TimePlot::xAtTime(double t) const {
  const QRectF a = chart()->plotArea();
  return a.left() + (t - axis_->start()) / (axis_->end() - axis_->start()) * a.width();
}

void TimePlot::refresh() {
  const double t0 = axis_->start(), t1 = axis_->end();
  const QRectF area = chart()->plotArea();
  Key key{{}, t0, t1, area};
  key.revisions.reserve(series_.size());
  for (const auto& b : series_) key.revisions.push_back(b.spec.history->revision());
  if (have_drawn_ && key == drawn_) {
    placeOverlays();
    updateReadout();
    return;
  }
  drawn_ = std::move(key);
  have_drawn_ = true;
  // A column width in steps (latticeWidth): while it holds, the columns' caches make a frame reduce
  // only the columns with new data (streaming) or newly in view (panning).
  const double w = latticeWidth(t0, t1, std::max(1, static_cast<int>(area.width())));
  YRange yr;
  last_points_ = 0;
  for (auto& b : series_) {
    b.points.clear();
    const History& h = *b.spec.history;
    if (!h.empty())
      reduceOnLattice(h.time().data(), h.channel(b.spec.channel).data(), h.size(), t0, t1, w, (t1 - t0) / w,
                      b.points, yr, &h.pyramid(b.spec.channel), &b.columns, h.generation());
    last_points_ += static_cast<int>(b.points.size());
  }
  double lo = yr.valid ? yr.min : 0.0, hi = yr.valid ? yr.max : 1.0;
  // An angle that turns more than a full circle in view: the tape's labels would repeat, so it is drawn
  // wrapped into [0, m) instead, cut where it wraps (below).
  const bool was_wrapped = wrapped_;
  wrapped_ = modulus_ > 0.0 && yr.valid && hi - lo > modulus_;
  if (wrapped_ != was_wrapped) axes_->setLabelModulus(wrapped_ ? 0.0 : modulus_);  // wrapped: 0 .. 360 as they are
  if (wrapped_) {
    for (auto& b : series_)
      for (QPointF& p : b.points) p.setY(std::fmod(std::fmod(p.y(), modulus_) + modulus_, modulus_));
    lo = 0.0;
    hi = modulus_;
  }
  if (log_y_) {
    // At most six decades below the top: zeros (detector not yet running) must not stretch the axis.
    hi = std::max(hi, 1e-3);
    lo = std::max(lo, hi * 1e-6);
    hi = std::max(hi, lo * 10.0);
    y_lo_ = lo / 1.5;
    y_hi_ = hi * 1.5;
  } else {
    if (hi - lo < min_y_span_) {
      const double mid = 0.5 * (lo + hi);
      lo = mid - 0.5 * min_y_span_;
      hi = mid + 0.5 * min_y_span_;
    }
    // Hysteresis: keep the current y range while the data fits in it and fills at least 2/3 of it, so
    // panning does not rescale the traces every frame.
    const bool keep = have_y_ && lo >= y_lo_ && hi <= y_hi_ && (hi - lo) >= 0.66 * (y_hi_ - y_lo_) / 1.12;
    if (!keep) {
      const double pad = 0.06 * (hi - lo);
      y_lo_ = lo - pad;
      y_hi_ = hi + pad;
      y_step_ = niceStep(hi - lo + 2 * pad, 4);
      if (modulus_ > 0.0 && y_step_ >= 10.0) {
        // The step nearest the nice one that divides a 360 deg turn (1, 2, 5 and their tenths do).
        double best = 90.0;
        for (double c : {10.0, 15.0, 30.0, 45.0, 90.0, 180.0})
          if (std::abs(std::log(c / y_step_)) < std::abs(std::log(best / y_step_))) best = c;
        y_step_ = best;
      }
    }
  }
  have_y_ = true;
  const double origin = axis_->labelOrigin();
  if (origin != label_origin_) {
    label_origin_ = origin;
    axes_->setTitles(origin != 0.0 ? QStringLiteral("time since the first sample [s]") : QStringLiteral("time [s]"),
                     axes_->yTitle());
  }
  axes_->setRanges(area, t0, t1, y_lo_, y_hi_, y_step_, log_y_, origin);
  // The y range shown, for the pixel mapping below (log axes map log10 linearly).
  const double y_lo = log_y_ ? std::log10(y_lo_) : y_lo_, y_hi = log_y_ ? std::log10(y_hi_) : y_hi_;
  // Data to chart pixels, as Qt Charts maps its own series (XYDomain: linear in x and in y or log10 y).
  const double sx = area.width() / (t1 - t0), sy = area.height() / (y_hi - y_lo);
  traces_->setArea(area);
  last_pieces_ = 0;
  for (std::size_t i = 0; i < series_.size(); ++i) {
    QPolygonF& line = traces_->line(i);
    std::vector<qsizetype>& cuts = traces_->cuts(i);
    const QList<QPointF>& pts = series_[i].points;
    line.clear();
    cuts.clear();
    // One polyline per stretch between link gaps: nothing was measured there.
    std::size_t g = 0;
    QPolygonF part;
    for (qsizetype k = 0; k <= pts.size(); ++k) {
      bool cut = k == pts.size();
      if (!cut && k > 0 && gaps_) {
        while (g < gaps_->size() && (*gaps_)[g].second <= pts[k - 1].x()) ++g;
        cut = g < gaps_->size() && pts[k - 1].x() <= (*gaps_)[g].first && pts[k].x() >= (*gaps_)[g].second;
      }
      // Wrapped: where it wraps (a column's reduced points are in time order, so a wrap is a step).
      if (!cut && k > 0 && wrapped_) cut = std::abs(pts[k].y() - pts[k - 1].y()) > 0.5 * modulus_;
      if (cut && !part.isEmpty()) {
        // Dashed (1-sigma) lines keep their polyline: the dash pattern follows the path.
        if (!series_[i].spec.dashed) compactColumns(part);
        if (!line.isEmpty()) cuts.push_back(line.size());
        line += part;
        ++last_pieces_;
        part.clear();
      }
      if (k == pts.size()) break;
      const double v = log_y_ ? std::log10(std::max(pts[k].y(), 1e-9)) : pts[k].y();
      part.append(QPointF(area.left() + (pts[k].x() - t0) * sx, area.bottom() - (v - y_lo) * sy));
    }
  }
  traces_->update();
  placeOverlays();
  updateReadout();
}

void TimePlot::placeOverlays() {
  const QRectF a = chart()->plotArea();
  const double t0 = axis_->start(), t1 = axis_->end();
  auto rectFor = [&](double s0, double s1) {
    const double x0 = std::max(a.left(), xAtTime(s0)), x1 = std::min(a.right(), xAtTime(s1));
    return std::pair<double, double>(x0, std::max(x0 + 1.0, x1));
  };
  shade_->setArea(a);
  ranges_->setArea(a);
  std::vector<std::pair<double, double>> shade;
  if (stationary_) {
    // Intervals closer than a pixel merge into one rectangle: bounded work at any zoom.
    double open0 = 0, open1 = -1e300;
    const double px = (t1 - t0) / std::max(1.0, a.width());
    for (const auto& [s0, s1] : *stationary_) {
      if (s1 < t0 || s0 > t1) continue;
      if (s0 - open1 <= px) { open1 = std::max(open1, s1); continue; }
      if (open1 > open0) shade.push_back(rectFor(open0, open1));
      open0 = s0;
      open1 = s1;
    }
    if (open1 > open0) shade.push_back(rectFor(open0, open1));
  }
  shade_->setSpans(std::move(shade));
  gap_layer_->setArea(a);
  std::vector<std::pair<double, double>> gap_spans;
  if (gaps_) {
    for (const auto& [s0, s1] : *gaps_) {
      if (s1 >= t0 && s0 <= t1) gap_spans.push_back(rectFor(s0, s1));
    }
  }
  gap_layer_->setSpans(std::move(gap_spans));
  QPainterPath marks;
  std::vector<std::pair<double, double>> ranges;
  if (annotations_) {
    for (const Annotation& an : annotations_->items()) {
      if (an.end_s < t0 || an.start_s > t1) continue;
      if (an.isRange()) ranges.push_back(rectFor(an.start_s, an.end_s));
      for (double t : {an.start_s, an.end_s}) {
        if (t < t0 || t > t1) continue;
        marks.moveTo(xAtTime(t), a.top());
        marks.lineTo(xAtTime(t), a.bottom());
      }
    }
  }
  // An unchanged path is not set again: setPath schedules a repaint of the item.
  if (marks != marks_->path()) marks_->setPath(marks);
  ranges_->setSpans(std::move(ranges));
  if (cursor_visible_ && cursor_t_ >= t0 && cursor_t_ <= t1) {
    cursor_line_->setLine(xAtTime(cursor_t_), a.top(), xAtTime(cursor_t_), a.bottom());
    cursor_line_->show();
  } else {
    cursor_line_->hide();
  }
}

void TimePlot::updateReadout() {
  // At the cursor, or the newest values when there is no cursor. readoutText() keeps the HTML
  // entities of the extra readout (&sigma;, &nbsp;); the painted line shows the characters.
  auto display = [](QString text) {
    return text.replace(QStringLiteral("&nbsp;"), QStringLiteral(" ")).replace(QStringLiteral("&sigma;"), QString(QChar(0x03C3)));
  };
  std::vector<ReadoutItem::Part> parts;
  QString plain;
  double t = cursor_t_;
  bool have_t = cursor_visible_;
  for (const auto& b : series_) {
    if (!b.spec.readout) continue;
    const History& h = *b.spec.history;
    // "-" until there is a value: no data yet, or a channel not defined there (NaN: the detector's
    // statistic and threshold during the still start, the 1-sigma without aiding).
    QString value = QStringLiteral("-");
    if (!h.empty()) {
      if (!have_t) {
        t = h.time().back();
        have_t = true;
      }
      const float v = h.channel(b.spec.channel)[h.nearest(t)];
      if (std::isfinite(v)) {
        double x = static_cast<double>(v);
        if (modulus_ > 0.0) x = std::fmod(std::fmod(x, modulus_) + modulus_, modulus_);
        value = QString::number(x, 'f', 2);
        if (modulus_ > 0.0 && value.toDouble() >= modulus_) value = QString::number(0.0, 'f', 2);  // 359.999 reads 0.00
      }
    }
    parts.push_back({b.spec.color, b.spec.name + QLatin1Char(' ') + value + QStringLiteral("    ")});
    plain += b.spec.name + QLatin1Char(' ') + value + QLatin1Char(' ');
  }
  if (have_t) {
    const QString head = QStringLiteral("%1 s &nbsp;").arg(t - axis_->labelOrigin(), 0, 'f', 2);
    QString tail = unit_.isEmpty() ? QString() : QStringLiteral("[%1]").arg(unit_);
    if (extra_readout_) tail += QStringLiteral("&nbsp;&nbsp;") + extra_readout_(t);
    parts.insert(parts.begin(), {QColor(), display(head)});
    parts.push_back({QColor(), display(tail)});
    plain = head + plain + tail;
  }
  readout_text_ = plain;
  readout_->setParts(std::move(parts), std::max(0.0, width() - kLeft + 4));
}

void TimePlot::setCursorTime(double t_s, bool visible) {
  cursor_t_ = t_s;
  cursor_visible_ = visible;
  placeOverlays();
  updateReadout();
}

void TimePlot::wheelEvent(QWheelEvent* e) {
  const double factor = e->angleDelta().y() > 0 ? 0.8 : 1.25;
  axis_->zoom(factor, timeAtX(e->position().x()));
  e->accept();
}

void TimePlot::mousePressEvent(QMouseEvent* e) {
  press_x_ = static_cast<int>(e->position().x());
  press_t0_ = axis_->start();
  press_t1_ = axis_->end();
  const bool band = e->button() == Qt::RightButton ||
                    (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier));
  if (band) {
    drag_ = Drag::Band;
    if (!band_) band_ = new QRubberBand(QRubberBand::Rectangle, viewport());
    band_->setGeometry(press_x_, static_cast<int>(chart()->plotArea().top()), 1,
                       static_cast<int>(chart()->plotArea().height()));
    band_->show();
  } else if (e->button() == Qt::LeftButton) {
    drag_ = Drag::Pan;
  }
  e->accept();
}

void TimePlot::mouseMoveEvent(QMouseEvent* e) {
  const double x = e->position().x();
  if (drag_ == Drag::Pan) {
    const double s_per_px = (press_t1_ - press_t0_) / chart()->plotArea().width();
    axis_->setRange(press_t0_ - (x - press_x_) * s_per_px, press_t1_ - (x - press_x_) * s_per_px);
  } else if (drag_ == Drag::Band && band_) {
    const int x0 = std::min(press_x_, static_cast<int>(x)), x1 = std::max(press_x_, static_cast<int>(x));
    band_->setGeometry(x0, static_cast<int>(chart()->plotArea().top()), std::max(1, x1 - x0),
                       static_cast<int>(chart()->plotArea().height()));
  }
  if (chart()->plotArea().contains(e->position())) Q_EMIT cursorMoved(timeAtX(x));
  e->accept();
}

void TimePlot::mouseReleaseEvent(QMouseEvent* e) {
  if (drag_ == Drag::Band && band_) {
    band_->hide();
    const double x = e->position().x();
    if (std::abs(x - press_x_) > 4) {
      axis_->setRange(timeAtX(std::min<double>(press_x_, x)), timeAtX(std::max<double>(press_x_, x)));
    }
  }
  drag_ = Drag::None;
  e->accept();
}

void TimePlot::mouseDoubleClickEvent(QMouseEvent* e) {
  axis_->showAll();
  e->accept();
}

}  // namespace sd::ui
