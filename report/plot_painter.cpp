#include "report/plot_painter.hpp"

#include <QFontMetricsF>
#include <QPainterPath>
#include <QPolygonF>
#include <algorithm>
#include <cmath>
#include <limits>

namespace sd::report {

namespace {

const QColor kBlue(31, 119, 180), kGreen(44, 160, 44), kRed(214, 39, 40);
const QColor kAnnotation(204, 102, 0);

struct Span {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
  double width() const { return hi - lo; }
};

// Some room around the data; a constant series gets +-1 unit so its line is not on the frame.
Span padded(Span s) {
  if (!s.valid()) return {0.0, 1.0};
  if (s.width() <= 1e-12 * std::max(1.0, std::abs(s.lo))) return {s.lo - 1.0, s.hi + 1.0};
  const double pad = 0.04 * s.width();
  return {s.lo - pad, s.hi + pad};
}

QString tickLabel(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  if (std::abs(v) < 1e-9 * step) v = 0.0;  // no "-0.0"
  return QString::number(v, 'f', decimals);
}

QFont font(double size_pt, bool bold = false) {
  QFont f(QStringLiteral("DejaVu Sans"));
  f.setStyleHint(QFont::SansSerif);
  f.setPointSizeF(size_pt);
  f.setBold(bold);
  return f;
}

// Label boxes already placed, so later labels move down a row instead of overprinting.
class LabelPlacer {
 public:
  QRectF place(QRectF box, double row_h, int rows) {
    for (int r = 0; r < rows; ++r) {
      QRectF b = box.translated(0.0, r * row_h);
      const bool free = std::none_of(taken_.begin(), taken_.end(), [&](const QRectF& t) { return t.intersects(b); });
      if (free) return taken_.push_back(b), b;
    }
    taken_.push_back(box);
    return box;
  }

 private:
  std::vector<QRectF> taken_;
};

void drawLabel(QPainter& p, const QRectF& box, const QString& text) {
  p.fillRect(box, QColor(255, 255, 255, 215));
  p.setPen(kAnnotation.darker(130));
  p.drawText(box, Qt::AlignCenter, text);
}

std::size_t nearestIndex(const std::vector<double>& t, double v) {
  const auto hi = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), v) - t.begin());
  if (hi == 0) return 0;
  if (hi >= t.size()) return t.size() - 1;
  return v - t[hi - 1] <= t[hi] - v ? hi - 1 : hi;
}

}  // namespace

std::vector<double> niceTicks(double lo, double hi, int target, double* step_out) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0) * mag;
  // At most a few hundred ticks (also when lo / step is too large for k + 1 to differ from k).
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step && ticks.size() < 500; k += 1.0) {
    ticks.push_back(k * step);
  }
  if (step_out) *step_out = step;
  return ticks;
}

std::vector<std::size_t> minMaxPerColumn(const std::vector<double>& y, const std::vector<long>& column) {
  std::vector<std::size_t> keep;
  std::size_t i = 0;
  while (i < y.size()) {
    if (!std::isfinite(y[i])) {  // a gap: kept, so the line breaks there
      keep.push_back(i++);
      continue;
    }
    const long c = column[i];
    std::size_t first = i, lo = i, hi = i, last = i;
    for (; i < y.size() && column[i] == c && std::isfinite(y[i]); ++i) {
      if (y[i] < y[lo]) lo = i;
      if (y[i] > y[hi]) hi = i;
      last = i;
    }
    std::size_t picks[4] = {first, std::min(lo, hi), std::max(lo, hi), last};
    for (const std::size_t k : picks) {
      if (keep.empty() || keep.back() != k) keep.push_back(k);
    }
  }
  return keep;
}

void paintPlot(QPainter& p, const QRectF& rect, const PlotSpec& spec, double pt) {
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  const QFont title_font = font(10.0, true), axis_font = font(8.5), tick_font = font(7.5), note_font = font(7.0);
  const QFontMetricsF fm_title(title_font, p.device()), fm_axis(axis_font, p.device()),
      fm_tick(tick_font, p.device()), fm_note(note_font, p.device());

  Span xs, ys;
  for (const PlotLine& l : spec.lines) {
    for (const double v : *l.x) xs.add(v);
    for (const double v : *l.y) ys.add(v);
  }
  if (spec.fixed_y) ys = {spec.y_min, spec.y_max};
  else ys = padded(ys);
  xs = spec.time_s ? padded(xs) : (xs.valid() && xs.width() > 0.0 ? xs : padded(xs));

  // Layout: title, legend row, plot area; tick labels and axis names outside the frame.
  const double title_h = fm_title.height() * 1.3, legend_h = fm_tick.height() * 1.5;
  const double bottom = fm_tick.height() + fm_axis.height() + 6.0 * pt;
  double y_step = 1.0;
  // Rough plot height for the y tick count (the frame is known only after the left margin).
  const double rough_h = rect.height() - title_h - legend_h - bottom;
  std::vector<double> y_ticks = niceTicks(ys.lo, ys.hi, std::max(2, static_cast<int>(rough_h / (28.0 * pt))), &y_step);
  double label_w = 0.0;
  for (const double t : y_ticks) label_w = std::max(label_w, fm_tick.horizontalAdvance(tickLabel(t, y_step)));
  const double left = label_w + fm_axis.height() + 8.0 * pt;
  QRectF area(rect.left() + left, rect.top() + title_h + legend_h, rect.width() - left - 6.0 * pt,
              rect.height() - title_h - legend_h - bottom);
  if (area.width() < 10.0 * pt || area.height() < 10.0 * pt) {
    p.restore();
    return;
  }
  if (spec.equal_aspect) {  // widen the range that has fewer units per device unit
    const double ux = xs.width() / area.width(), uy = ys.width() / area.height(), u = std::max(ux, uy);
    const double cx = 0.5 * (xs.lo + xs.hi), cy = 0.5 * (ys.lo + ys.hi);
    xs = {cx - 0.5 * u * area.width(), cx + 0.5 * u * area.width()};
    ys = {cy - 0.5 * u * area.height(), cy + 0.5 * u * area.height()};
    y_ticks = niceTicks(ys.lo, ys.hi, std::max(2, static_cast<int>(area.height() / (28.0 * pt))), &y_step);
  }
  double x_step = 1.0;
  const std::vector<double> x_ticks =
      niceTicks(xs.lo, xs.hi, std::max(2, static_cast<int>(area.width() / (55.0 * pt))), &x_step);
  auto X = [&](double v) { return area.left() + (v - xs.lo) / xs.width() * area.width(); };
  auto Y = [&](double v) { return area.bottom() - (v - ys.lo) / ys.width() * area.height(); };

  // Title.
  p.setFont(title_font);
  p.setPen(Qt::black);
  p.drawText(QRectF(rect.left(), rect.top(), rect.width(), title_h), Qt::AlignLeft | Qt::AlignVCenter, spec.title);

  // Grid, frame, ticks and their labels.
  p.setFont(tick_font);
  p.setPen(QPen(QColor(225, 225, 225), 0.5 * pt));
  for (const double t : x_ticks) p.drawLine(QPointF(X(t), area.top()), QPointF(X(t), area.bottom()));
  for (const double t : y_ticks) p.drawLine(QPointF(area.left(), Y(t)), QPointF(area.right(), Y(t)));
  p.setPen(QPen(Qt::black, 0.8 * pt));
  p.drawRect(area);
  for (const double t : x_ticks) {
    p.drawLine(QPointF(X(t), area.bottom()), QPointF(X(t), area.bottom() + 3.0 * pt));
    const QString s = tickLabel(t, x_step);
    const double w = fm_tick.horizontalAdvance(s);
    p.drawText(QRectF(X(t) - w, area.bottom() + 3.5 * pt, 2.0 * w, fm_tick.height()), Qt::AlignCenter, s);
  }
  for (const double t : y_ticks) {
    p.drawLine(QPointF(area.left() - 3.0 * pt, Y(t)), QPointF(area.left(), Y(t)));
    p.drawText(QRectF(area.left() - 4.0 * pt - label_w, Y(t) - fm_tick.height(), label_w, 2.0 * fm_tick.height()),
               Qt::AlignRight | Qt::AlignVCenter, tickLabel(t, y_step));
  }
  // Axis names (with units).
  p.setFont(axis_font);
  p.drawText(QRectF(area.left(), area.bottom() + 3.5 * pt + fm_tick.height(), area.width(), fm_axis.height() * 1.2),
             Qt::AlignHCenter | Qt::AlignTop, spec.x_label);
  p.save();
  p.translate(rect.left() + 1.0 * pt, area.center().y());
  p.rotate(-90.0);
  p.drawText(QRectF(-area.height() / 2.0, 0.0, area.height(), fm_axis.height() * 1.2), Qt::AlignCenter, spec.y_label);
  p.restore();

  // Legend, one row above the frame.
  p.setFont(tick_font);
  double lx = area.left();
  const double ly = rect.top() + title_h + legend_h * 0.45;
  for (const PlotLine& l : spec.lines) {
    QPen pen(l.color, 1.4 * pt);
    if (l.dashed) pen.setStyle(Qt::DashLine);
    p.setPen(pen);
    p.drawLine(QPointF(lx, ly), QPointF(lx + 14.0 * pt, ly));
    p.setPen(Qt::black);
    const double w = fm_tick.horizontalAdvance(l.name);
    p.drawText(QRectF(lx + 17.0 * pt, ly - fm_tick.height(), w + 2.0 * pt, 2.0 * fm_tick.height()),
               Qt::AlignLeft | Qt::AlignVCenter, l.name);
    lx += 17.0 * pt + w + 12.0 * pt;
  }
  bool has_annotations = spec.annotations && !spec.annotations->empty();
  if (has_annotations) {
    if (spec.time_s) {  // tracks: annotations are dots on the path
      p.setPen(QPen(Qt::white, 0.6 * pt));
      p.setBrush(kAnnotation);
      p.drawEllipse(QPointF(lx + 7.0 * pt, ly), 2.6 * pt, 2.6 * pt);
      p.setBrush(Qt::NoBrush);
    } else {
      p.setPen(QPen(kAnnotation, 1.0 * pt, Qt::DashLine));
      p.drawLine(QPointF(lx, ly), QPointF(lx + 14.0 * pt, ly));
    }
    p.setPen(Qt::black);
    const QString s = QStringLiteral("annotations");
    p.drawText(QRectF(lx + 17.0 * pt, ly - fm_tick.height(), fm_tick.horizontalAdvance(s) + 2.0 * pt,
                      2.0 * fm_tick.height()),
               Qt::AlignLeft | Qt::AlignVCenter, s);
  }

  p.setClipRect(area);
  // Time-axis annotations under the data: ranges shaded, markers dashed lines.
  LabelPlacer placer;
  const double label_h = fm_note.height() * 1.15;
  if (has_annotations && !spec.time_s) {
    p.setFont(note_font);
    for (const Annotation& a : *spec.annotations) {
      const QString text = QString::fromStdString(a.label);
      const double w = fm_note.horizontalAdvance(text) + 4.0 * pt;
      if (a.end_s > a.start_s) {
        p.fillRect(QRectF(QPointF(X(a.start_s), area.top()), QPointF(X(a.end_s), area.bottom())),
                   QColor(255, 160, 40, 55));
      } else {
        p.setPen(QPen(kAnnotation, 1.0 * pt, Qt::DashLine));
        p.drawLine(QPointF(X(a.start_s), area.top()), QPointF(X(a.start_s), area.bottom()));
      }
      double x0 = X(a.start_s) + 2.0 * pt;
      if (x0 + w > area.right()) x0 = X(a.start_s) - 2.0 * pt - w;  // near the right edge: to the left
      drawLabel(p, placer.place(QRectF(x0, area.top() + 2.0 * pt, w, label_h), label_h, 4), text);
    }
  }

  // Link gaps: grey bands on time plots, labelled once.
  if (spec.gaps && !spec.time_s) {
    p.setFont(note_font);
    for (const auto& [a, b] : *spec.gaps) {
      p.fillRect(QRectF(QPointF(X(a), area.top()), QPointF(std::max(X(b), X(a) + 1.0 * pt), area.bottom())),
                 QColor(120, 120, 120, 60));
      const QString text = QStringLiteral("gap %1 s").arg(b - a, 0, 'f', 1);
      const double w = fm_note.horizontalAdvance(text) + 4.0 * pt;
      drawLabel(p, placer.place(QRectF(X(a) + 2.0 * pt, area.bottom() - label_h - 2.0 * pt, w, label_h), -label_h, 3),
                text);
    }
  }
  // Row times for the gap breaks: x itself on time plots, spec.time_s on tracks.
  auto gapBetween = [&](const std::vector<double>& x, std::size_t i0, std::size_t i1) {
    if (!spec.gaps) return false;
    const std::vector<double>& t = spec.time_s ? *spec.time_s : x;
    if (i1 >= t.size()) return false;
    for (const auto& [a, b] : *spec.gaps) {
      if (t[i0] <= a && b <= t[i1]) return true;
    }
    return false;
  };

  // The data: min/max per half-point column of x (time), or points at least half a point apart (tracks).
  const double column_w = 0.5 * pt;
  for (const PlotLine& l : spec.lines) {
    const std::vector<double>& x = *l.x;
    const std::vector<double>& y = *l.y;
    const std::size_t n = std::min(x.size(), y.size());
    std::vector<std::size_t> idx;
    if (!spec.time_s) {
      std::vector<long> col(n);
      for (std::size_t i = 0; i < n; ++i) {
        col[i] = std::isfinite(x[i]) ? std::lround(std::floor((X(x[i]) - area.left()) / column_w)) : (i ? col[i - 1] : 0);
      }
      std::vector<double> yy(y.begin(), y.begin() + static_cast<long>(n));
      idx = minMaxPerColumn(yy, col);
    } else {
      QPointF last(-1e30, -1e30);
      for (std::size_t i = 0; i < n; ++i) {
        const QPointF q(X(x[i]), Y(y[i]));
        if (i + 1 == n || std::hypot(q.x() - last.x(), q.y() - last.y()) >= column_w) idx.push_back(i), last = q;
      }
    }
    QPen pen(l.color, 1.1 * pt);
    pen.setJoinStyle(Qt::RoundJoin);
    if (l.dashed) pen.setStyle(Qt::DashLine);
    p.setPen(pen);
    QPolygonF poly;
    double prev = std::nan("");
    std::size_t prev_i = 0;
    bool have_prev = false;
    auto flush = [&]() {
      if (poly.size() == 1) p.drawPoint(poly.front());
      else if (poly.size() > 1) p.drawPolyline(poly);
      poly.clear();
    };
    for (const std::size_t i : idx) {
      if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
        flush();
        prev = std::nan("");
        continue;
      }
      if (l.break_jump > 0.0 && std::isfinite(prev) && std::abs(y[i] - prev) > l.break_jump) flush();
      if (have_prev && gapBetween(x, prev_i, i)) flush();
      poly << QPointF(X(x[i]), Y(y[i]));
      prev = y[i];
      prev_i = i;
      have_prev = true;
    }
    flush();
  }

  // Track annotations on the path: markers as dots, ranges as a wide band along the path.
  if (has_annotations && spec.time_s && !spec.lines.empty() && !spec.time_s->empty()) {
    const std::vector<double>& t = *spec.time_s;
    const std::vector<double>& x = *spec.lines.front().x;
    const std::vector<double>& y = *spec.lines.front().y;
    p.setFont(note_font);
    for (const Annotation& a : *spec.annotations) {
      const std::size_t i0 = nearestIndex(t, a.start_s);
      if (a.end_s > a.start_s) {
        QPolygonF band;
        for (std::size_t i = i0; i <= nearestIndex(t, a.end_s); ++i) band << QPointF(X(x[i]), Y(y[i]));
        p.setPen(QPen(QColor(255, 160, 40, 110), 6.0 * pt, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
        p.drawPolyline(band);
      }
      const QPointF c(X(x[i0]), Y(y[i0]));
      p.setPen(QPen(Qt::white, 0.6 * pt));
      p.setBrush(kAnnotation);
      p.drawEllipse(c, 2.6 * pt, 2.6 * pt);
      p.setBrush(Qt::NoBrush);
      const QString text = QString::fromStdString(a.label);
      const double w = fm_note.horizontalAdvance(text) + 4.0 * pt;
      double x0 = c.x() + 4.0 * pt;
      if (x0 + w > area.right()) x0 = c.x() - 4.0 * pt - w;
      drawLabel(p, placer.place(QRectF(x0, c.y() - label_h - 2.0 * pt, w, label_h), -label_h, 3), text);
    }
  }
  // Track start and end.
  if (spec.time_s && !spec.lines.empty() && !spec.lines.front().x->empty()) {
    const auto& x = *spec.lines.front().x;
    const auto& y = *spec.lines.front().y;
    p.setFont(note_font);
    p.setPen(QPen(Qt::black, 0.6 * pt));
    p.setBrush(kGreen);
    p.drawEllipse(QPointF(X(x.front()), Y(y.front())), 3.0 * pt, 3.0 * pt);
    p.setBrush(kRed);
    p.drawRect(QRectF(X(x.back()) - 2.5 * pt, Y(y.back()) - 2.5 * pt, 5.0 * pt, 5.0 * pt));
    p.setBrush(Qt::NoBrush);
    p.drawText(QPointF(X(x.front()) + 4.0 * pt, Y(y.front()) + fm_note.height() + 2.0 * pt), QStringLiteral("start"));
    // "end" left of its marker, so it does not print over "start" when the track closes.
    const QString end_text = QStringLiteral("end");
    p.drawText(QPointF(X(x.back()) - 4.0 * pt - fm_note.horizontalAdvance(end_text), Y(y.back()) + fm_note.height() + 2.0 * pt),
               end_text);
  }
  p.restore();
}

QString figureName(Figure f) {
  switch (f) {
    case Figure::Attitude: return QStringLiteral("attitude");
    case Figure::Velocity: return QStringLiteral("velocity");
    case Figure::Position: return QStringLiteral("position");
    case Figure::Track: return QStringLiteral("track");
  }
  return {};
}

void paintFigure(QPainter& p, const QRectF& rect, const ReportData& data, Figure f, double pt) {
  const Series& s = data.series;
  PlotSpec spec;
  spec.annotations = &data.annotations;
  spec.gaps = &data.series.gaps;
  spec.x_label = QStringLiteral("device time [s]");
  switch (f) {
    case Figure::Attitude: {
      const double gap = 8.0 * pt;
      const QRectF top(rect.left(), rect.top(), rect.width(), (rect.height() - gap) / 2.0);
      const QRectF bottom(rect.left(), top.bottom() + gap, rect.width(), top.height());
      spec.title = QStringLiteral("Attitude: roll and pitch");
      spec.y_label = QStringLiteral("angle [deg]");
      spec.lines = {{QStringLiteral("roll"), kBlue, &s.time_s, &s.roll_deg, 180.0, false},
                    {QStringLiteral("pitch"), kRed, &s.time_s, &s.pitch_deg, 0.0, false}};
      paintPlot(p, top, spec, pt);
      // Yaw in [0, 360) or (-180, 180], whichever wraps fewer times: a cart heading north would flicker
      // between 0 and 360 in the first.
      std::vector<double> signed_yaw(s.yaw_deg);
      for (double& y : signed_yaw) y = y > 180.0 ? y - 360.0 : y;
      auto wraps = [](const std::vector<double>& v) {
        std::size_t n = 0;
        for (std::size_t i = 1; i < v.size(); ++i) n += std::abs(v[i] - v[i - 1]) > 180.0 ? 1 : 0;
        return n;
      };
      const bool use_signed = wraps(signed_yaw) < wraps(s.yaw_deg);
      spec.title = use_signed ? QStringLiteral("Attitude: yaw (heading from north, -180..180)")
                              : QStringLiteral("Attitude: yaw (heading from north, 0..360)");
      spec.y_label = QStringLiteral("yaw [deg]");
      spec.lines = {{QStringLiteral("yaw"), kGreen, &s.time_s, use_signed ? &signed_yaw : &s.yaw_deg, 180.0, false}};
      paintPlot(p, bottom, spec, pt);
      return;
    }
    case Figure::Velocity:
      spec.title = QStringLiteral("Velocity (NED)");
      spec.y_label = QStringLiteral("velocity [m/s]");
      spec.lines = {{QStringLiteral("north"), kBlue, &s.time_s, &s.vel_n_m_s, 0.0, false},
                    {QStringLiteral("east"), kGreen, &s.time_s, &s.vel_e_m_s, 0.0, false},
                    {QStringLiteral("down"), kRed, &s.time_s, &s.vel_d_m_s, 0.0, false}};
      break;
    case Figure::Position:
      spec.title = QStringLiteral("Position: offset from the start (NED)");
      spec.y_label = QStringLiteral("offset [m]");
      spec.lines = {{QStringLiteral("north"), kBlue, &s.time_s, &s.north_m, 0.0, false},
                    {QStringLiteral("east"), kGreen, &s.time_s, &s.east_m, 0.0, false},
                    {QStringLiteral("down"), kRed, &s.time_s, &s.down_m, 0.0, false}};
      break;
    case Figure::Track:
      spec.title = QStringLiteral("Track: north over east from the start");
      spec.x_label = QStringLiteral("east [m]");
      spec.y_label = QStringLiteral("north [m]");
      spec.lines = {{QStringLiteral("path"), kBlue, &s.east_m, &s.north_m, 0.0, false}};
      spec.time_s = &s.time_s;
      spec.equal_aspect = true;
      break;
  }
  paintPlot(p, rect, spec, pt);
}

}  // namespace sd::report
