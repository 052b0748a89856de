#pragma once
// The axes of a TimePlot, drawn by one QGraphicsItem: grid lines, tick marks, tick labels and titles
// of the time (x) axis and the value (y) axis, linear or log10. Qt Charts' QValueAxis lays out a
// QGraphicsTextItem (an HTML document) per label and a QGraphicsLineItem per grid line and paints
// each of them every frame: with the chart background, 3 ms of a frame for seven plots (measured,
// docs/gui.md). Here the ticks are computed when a range changes and the labels are QStaticText
// (laid out once, painted from the glyph cache). Header only.

#include <QFont>
#include <QGraphicsItem>
#include <QPainter>
#include <QPen>
#include <QStaticText>
#include <QString>
#include <algorithm>
#include <cmath>
#include <vector>

namespace sd::ui {

// A round tick step (1, 2, 5 x 10^k) giving about `ticks` intervals over `span`.
inline double niceStep(double span, int ticks) {
  const double raw = span / ticks;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

// The multiples of step in [lo, hi] (ticks anchored at 0); a multiple within 1e-9 step of 0 is 0.
inline std::vector<double> linearTicks(double lo, double hi, double step) {
  std::vector<double> v;
  if (!(step > 0.0) || !(hi >= lo) || (hi - lo) / step > 1000.0) return v;
  for (double k = std::ceil(lo / step); k * step <= hi; k += 1.0) {
    const double t = k * step;
    v.push_back(std::abs(t) < 1e-9 * step ? 0.0 : t);
  }
  return v;
}

// The powers of 10 in [lo, hi] (lo > 0), as a QLogValueAxis of base 10 without minor ticks shows.
inline std::vector<double> decadeTicks(double lo, double hi) {
  std::vector<double> v;
  if (!(lo > 0.0) || !(hi >= lo)) return v;
  for (double e = std::ceil(std::log10(lo) - 1e-12); e <= std::log10(hi) + 1e-12 && v.size() < 400; e += 1.0)
    v.push_back(std::pow(10.0, e));
  return v;
}

class AxisLayer : public QGraphicsItem {
 public:
  struct Tick {
    double pos;  // chart pixels: x for the time axis, y for the value axis
    QStaticText label;
  };
  explicit AxisLayer(QGraphicsItem* parent) : QGraphicsItem(parent) {
    setAcceptedMouseButtons(Qt::NoButton);
    setAcceptHoverEvents(false);
  }
  // Room around the plot area for labels and titles [px].
  void setMargins(double left, double bottom) {
    prepareGeometryChange();
    left_ = left;
    bottom_ = bottom;
  }
  void setStyle(const QFont& font, const QColor& text, const QPen& grid, const QPen& line) {
    font_ = font;
    text_ = text;
    grid_ = grid;
    grid_.setCosmetic(true);
    line_ = line;
    line_.setCosmetic(true);
    for (auto* ticks : {&x_, &y_})
      for (Tick& t : *ticks) t.label.prepare(QTransform(), font_);
    update();
  }
  void setTitles(const QString& x_title, const QString& y_title) {
    x_title_ = x_title;
    y_title_ = y_title;
    update();
  }
  const QString& yTitle() const { return y_title_; }
  const QString& xTitle() const { return x_title_; }
  // Value labels modulo m, in [0, m) (0: as they are): TimePlot::setValueModulus.
  void setLabelModulus(double m) {
    modulus_ = m;
    lo_ = hi_ = 0.0;  // relabel at the next setRanges
  }
  // The time axis [t0, t1] (ticks on multiples of a round step of t - origin, about 6 intervals,
  // labels %.6g of t - origin) and the value axis [lo, hi] over the plot area: linear with ticks on
  // multiples of `step` labelled %.4g, or log10 (step ignored) with ticks on the decades labelled %g.
  // Unchanged inputs cost nothing.
  void setRanges(const QRectF& area, double t0, double t1, double lo, double hi, double step, bool log,
                 double origin = 0.0) {
    const bool new_area = area != area_;
    if (new_area) {
      prepareGeometryChange();
      area_ = area;
    }
    if (new_area || t0 != t0_ || t1 != t1_ || origin != origin_) {
      t0_ = t0;
      t1_ = t1;
      origin_ = origin;
      x_.clear();
      if (t1 > t0)
        for (double u : linearTicks(t0 - origin, t1 - origin, niceStep(t1 - t0, 6)))
          x_.push_back({area.left() + (u + origin - t0) / (t1 - t0) * area.width(), label(QString::asprintf("%.6g", u))});
      update();
    }
    if (new_area || lo != lo_ || hi != hi_ || step != step_ || log != log_) {
      lo_ = lo;
      hi_ = hi;
      step_ = step;
      log_ = log;
      y_.clear();
      values_.clear();
      if (hi > lo && (!log || lo > 0.0)) {
        values_ = log ? decadeTicks(lo, hi) : linearTicks(lo, hi, step);
        const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
        for (double v : values_) {
          const double u = log ? std::log10(v) : v;
          y_.push_back({area.bottom() - (u - a) / (b - a) * area.height(),
                        label(QString::asprintf(log ? "%g" : "%.4g", modulo(v)))});
        }
      }
      update();
    }
  }
  // What is drawn (for tests): tick values of the value axis, positions and label texts.
  const std::vector<double>& valueTicks() const { return values_; }
  const std::vector<Tick>& yTicks() const { return y_; }
  const std::vector<Tick>& xTicks() const { return x_; }

  // Labels overhang the area by half a label at the top and right ends.
  QRectF boundingRect() const override { return area_.adjusted(-left_, -10, 40, bottom_); }
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override {
    p->save();
    p->setRenderHint(QPainter::Antialiasing, false);
    p->setPen(grid_);
    for (const Tick& t : x_) p->drawLine(QLineF(t.pos, area_.top(), t.pos, area_.bottom()));
    for (const Tick& t : y_) p->drawLine(QLineF(area_.left(), t.pos, area_.right(), t.pos));
    p->setPen(line_);
    p->drawLine(QLineF(area_.left(), area_.top(), area_.left(), area_.bottom()));
    for (const Tick& t : y_) p->drawLine(QLineF(area_.left() - 4, t.pos, area_.left(), t.pos));
    p->setFont(font_);
    p->setPen(text_);
    const double h = p->fontMetrics().height();
    for (const Tick& t : x_) {
      const QSizeF s = t.label.size();
      p->drawStaticText(QPointF(t.pos - 0.5 * s.width(), area_.bottom() + 5), t.label);
    }
    for (const Tick& t : y_) {
      const QSizeF s = t.label.size();
      p->drawStaticText(QPointF(area_.left() - 7 - s.width(), t.pos - 0.5 * s.height()), t.label);
    }
    p->drawText(QRectF(area_.left(), area_.bottom() + 21, area_.width(), 16), Qt::AlignHCenter | Qt::AlignTop,
                x_title_);
    // The value title, rotated, centred on the plot area's height, 4 px left of the widest label
    // (where Qt Charts puts it), never outside the margin.
    double label_w = 0;
    for (const Tick& t : y_) label_w = std::max(label_w, t.label.size().width());
    p->translate(std::max(area_.left() - left_ + 2, area_.left() - 11 - label_w - h), area_.center().y());
    p->rotate(-90.0);
    p->drawText(QRectF(-0.5 * area_.height(), 0, area_.height(), h), Qt::AlignHCenter | Qt::AlignTop, y_title_);
    p->restore();
  }

 private:
  double modulo(double v) const {
    if (!(modulus_ > 0.0)) return v;
    const double w = std::fmod(std::fmod(v, modulus_) + modulus_, modulus_);
    return std::abs(w - modulus_) < 1e-9 * modulus_ || std::abs(w) < 1e-9 * modulus_ ? 0.0 : w;  // no "-0", "360"
  }
  QStaticText label(const QString& text) const {
    QStaticText s(text);
    s.setTextFormat(Qt::PlainText);
    s.prepare(QTransform(), font_);
    return s;
  }
  QRectF area_;
  double left_ = 66, bottom_ = 38;
  double t0_ = 0, t1_ = 0, origin_ = 0, lo_ = 0, hi_ = 0, step_ = 0, modulus_ = 0;
  bool log_ = false;
  std::vector<Tick> x_, y_;
  std::vector<double> values_;
  QString x_title_, y_title_;
  QFont font_;
  QColor text_;
  QPen grid_, line_;
};

}  // namespace sd::ui
