#pragma once
// Polylines in chart (pixel) coordinates, clipped to the plot area: how TimePlot and TrackView draw
// their traces instead of QLineSeries, which rebuilds a QPainterPath and strokes a hover shape of the
// whole line on every replace() (most of a frame's cost, docs/gui.md). Painting is drawPolyline with
// a cosmetic 1 px pen and no antialiasing (the raster engine's cosmetic stroker). Header only.
// RectLayer: full-height shaded spans (stationary shading, annotation ranges). A QPainterPath of many
// rectangles goes through the general scan converter, whose per-scanline cell list made 160 tall
// rectangles cost ~15 ms a frame (measured); here they are one image of the area, blitted unscaled.

#include <QGraphicsItem>
#include <QPainter>
#include <QImage>
#include <QList>
#include <QPen>
#include <utility>
#include <QPolygonF>
#include <algorithm>
#include <cmath>
#include <vector>

namespace sd::ui {

// Compacts a pixel polyline for a solid 1 px pen: the points of each pixel column (a whole-hour view
// has up to four a column, first/min/max/last, each spanning most of the trace's range) become one
// vertical segment from the column's lowest to its highest pixel, entered at the end nearer to where
// the previous column left off (a zigzag, so the joins stay short). The pixels covered are the same
// span per column as the polyline's; the stroker draws each span once instead of about twice, with
// half the segments (docs/gui.md, Performance). Columns with one point are kept as they are.
inline void compactColumns(QPolygonF& line) {
  const qsizetype n = line.size();
  if (n < 3) return;
  qsizetype out = 0;
  double prev_y = line[0].y();
  for (qsizetype i = 0; i < n;) {
    const double col = std::floor(line[i].x());
    const double x = line[i].x();
    double lo = line[i].y(), hi = lo;
    qsizetype j = i + 1;
    for (; j < n && std::floor(line[j].x()) == col; ++j) {
      lo = std::min(lo, line[j].y());
      hi = std::max(hi, line[j].y());
    }
    if (j - i == 1 || lo == hi) {
      line[out++] = QPointF(x, lo);
      prev_y = lo;
    } else {
      const bool down = std::abs(prev_y - lo) <= std::abs(prev_y - hi);  // enter at lo, leave at hi
      line[out++] = QPointF(x, down ? lo : hi);
      line[out++] = QPointF(x, down ? hi : lo);
      prev_y = down ? hi : lo;
    }
    i = j;
  }
  line.resize(out);
}

class TraceLayer : public QGraphicsItem {
 public:
  explicit TraceLayer(QGraphicsItem* parent) : QGraphicsItem(parent) {
    setAcceptedMouseButtons(Qt::NoButton);
    setAcceptHoverEvents(false);
  }
  void setArea(const QRectF& area) {
    if (area == area_) return;
    prepareGeometryChange();
    area_ = area;
  }
  void resize(std::size_t n) { lines_.resize(n); }
  std::size_t count() const { return lines_.size(); }
  QPolygonF& line(std::size_t i) { return lines_[i].points; }
  // Where line i is cut: indices at which a new polyline starts (a link gap, nothing measured there).
  std::vector<qsizetype>& cuts(std::size_t i) { return lines_[i].cuts; }
  void setPen(std::size_t i, const QPen& pen) { lines_[i].pen = pen; }
  QRectF boundingRect() const override { return area_; }
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override {
    p->save();
    p->setClipRect(area_);
    p->setRenderHint(QPainter::Antialiasing, false);
    for (const Line& l : lines_) {
      if (l.points.isEmpty()) continue;
      p->setPen(l.pen);
      qsizetype begin = 0;
      for (std::size_t c = 0; c <= l.cuts.size(); ++c) {
        const qsizetype end = c < l.cuts.size() ? l.cuts[c] : l.points.size();
        if (end - begin == 1) p->drawPoint(l.points[begin]);
        else if (end - begin > 1) p->drawPolyline(l.points.constData() + begin, static_cast<int>(end - begin));
        begin = end;
      }
    }
    p->restore();
  }

 private:
  struct Line {
    QPolygonF points;
    std::vector<qsizetype> cuts;  // ascending
    QPen pen;
  };
  QRectF area_;
  std::vector<Line> lines_;
};

class RectLayer : public QGraphicsItem {
 public:
  explicit RectLayer(QGraphicsItem* parent) : QGraphicsItem(parent) {
    setAcceptedMouseButtons(Qt::NoButton);
    setAcceptHoverEvents(false);
  }
  void setArea(const QRectF& area) {
    if (area == area_) return;
    prepareGeometryChange();
    area_ = area;
    rebuild();
  }
  void setColor(const QColor& color) {
    color_ = color;
    rebuild();
  }
  // Spans [x0, x1) in chart pixels, each the plot area's full height. Repaints only on a change.
  void setSpans(std::vector<std::pair<double, double>>&& spans) {
    if (spans == spans_) return;
    spans_ = std::move(spans);
    rebuild();
  }
  QRectF boundingRect() const override { return area_; }
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override {
    if (spans_.empty()) return;
    p->drawImage(QPointF(std::round(area_.left()), std::round(area_.top())), image_);
  }

 private:
  // Full-height spans are one image of the plot area's size, blitted unscaled: one blit however many
  // intervals (a fillRect per interval pays per-call overhead, a path the scan converter; a 1-pixel
  // row stretched to the area, as before, went through the raster engine's per-pixel scaled fetch:
  // 1.3 ms a frame, measured). Rebuilt when the spans change: one row filled, then copied down.
  void rebuild() {
    const int w = std::max(1, static_cast<int>(std::lround(area_.width())));
    const int h = std::max(1, static_cast<int>(std::lround(area_.height())));
    if (image_.width() != w || image_.height() != h) image_ = QImage(w, h, QImage::Format_ARGB32_Premultiplied);
    auto* row = reinterpret_cast<QRgb*>(image_.scanLine(0));
    std::fill(row, row + w, QRgb{0});
    const QRgb c = qPremultiply(color_.rgba());
    for (const auto& [x0, x1] : spans_) {
      const int c0 = std::clamp(static_cast<int>(std::floor(x0 - area_.left() + 0.5)), 0, w - 1);
      const int c1 = std::clamp(static_cast<int>(std::floor(x1 - area_.left() + 0.5)), c0 + 1, w);
      std::fill(row + c0, row + c1, c);
    }
    for (int r = 1; r < h; ++r) std::copy(row, row + w, reinterpret_cast<QRgb*>(image_.scanLine(r)));
    update();
  }
  QRectF area_;
  QColor color_;
  std::vector<std::pair<double, double>> spans_;
  QImage image_;
};

}  // namespace sd::ui
