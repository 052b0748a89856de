#pragma once
// Polylines in chart (pixel) coordinates, clipped to the plot area: how TimePlot and TrackView draw
// their traces instead of QLineSeries, which rebuilds a QPainterPath and strokes a hover shape of the
// whole line on every replace() (most of a frame's cost, docs/gui.md). Painting is drawPolyline with
// a cosmetic 1 px pen and no antialiasing (the raster engine's cosmetic stroker). Header only.
// RectLayer: filled axis-aligned rectangles (stationary shading, annotation ranges). A QPainterPath
// of many rectangles goes through the general scan converter, whose per-scanline cell list makes
// 160 tall rectangles cost ~15 ms (measured); fillRect blends spans directly.

#include <QGraphicsItem>
#include <QPainter>
#include <QList>
#include <QPen>
#include <utility>
#include <QPolygonF>
#include <vector>

namespace sd::ui {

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
  void setPen(std::size_t i, const QPen& pen) { lines_[i].pen = pen; }
  QRectF boundingRect() const override { return area_; }
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override {
    p->save();
    p->setClipRect(area_);
    p->setRenderHint(QPainter::Antialiasing, false);
    for (const Line& l : lines_) {
      if (l.points.isEmpty()) continue;
      p->setPen(l.pen);
      if (l.points.size() == 1) p->drawPoint(l.points.front());
      else p->drawPolyline(l.points);
    }
    p->restore();
  }

 private:
  struct Line {
    QPolygonF points;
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
  }
  void setBrush(const QBrush& brush) {
    brush_ = brush;
    update();
  }
  // Repaints only when the rectangles changed.
  void setRects(QList<QRectF>&& rects) {
    if (rects == rects_) return;
    rects_ = std::move(rects);
    update();
  }
  QRectF boundingRect() const override { return area_; }
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override {
    p->save();
    p->setClipRect(area_);
    for (const QRectF& r : rects_) p->fillRect(r, brush_);
    p->restore();
  }

 private:
  QRectF area_;
  QBrush brush_;
  QList<QRectF> rects_;
};

}  // namespace sd::ui
