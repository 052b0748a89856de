#pragma once
// A time-series plot that draws from in-memory histories: the QChart only hosts our own items: the
// background, the axes and grid (AxisLayer), the traces (TraceLayer, pixel polylines), shading.
// Each refresh() reduces every series to first/min/max/last per lattice column (reduce.hpp,
// O(pixels x levels) with the history's min/max pyramid; columns of earlier frames come from a
// per-series ColumnCache) and maps it to pixels once. A QLineSeries would instead rebuild a
// QPainterPath and stroke its hover shape on every replace(): a third of a frame for 21 series
// (measured, docs/gui.md). A refresh whose inputs (history revisions, time range, plot size) did not
// change skips the reduction; axis ticks are recomputed only when a range changes. Antialiasing,
// animations and OpenGL are off (see ../shared/notes/gui-and-threading.md). The plot area has fixed
// margins so the time axes of stacked plots line up and label width changes never relayout the chart.
//
// Mouse: wheel zooms time about the cursor, left drag pans, right drag (or shift + left drag) zooms
// to the band, double click shows everything. Zoom and pan act on the shared TimeAxis.

#include <QChartView>
#include <QColor>
#include <QString>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "ui/plot/history.hpp"
#include "ui/plot/time_axis.hpp"

class QGraphicsLineItem;
class QGraphicsPathItem;
class QRubberBand;
class QValueAxis;

namespace sd::ui {

class AnnotationModel;
class AxisLayer;
class BackgroundItem;
class ReadoutItem;
class RectLayer;
class TraceLayer;

struct SeriesSpec {
  QString name;
  const History* history = nullptr;
  int channel = 0;
  QColor color;
  bool dashed = false;
  bool readout = true;  // listed in the value readout
};

using Intervals = std::vector<std::pair<double, double>>;

class TimePlot : public QChartView {
  Q_OBJECT
 public:
  // y_title carries the unit, e.g. "angle [deg]"; unit is appended to readout values.
  TimePlot(TimeAxis* axis, const QString& y_title, const QString& unit, bool log_y = false,
           QWidget* parent = nullptr);

  void addSeries(const SeriesSpec& spec);
  void setStationary(const Intervals* intervals) { stationary_ = intervals; }
  // Link gaps: shaded grey, and every trace is cut there (nothing was measured).
  void setGaps(const Intervals* intervals) { gaps_ = intervals; }
  // The values are angles modulo `m` (0: plain values), given continuous (an unwrapped heading): the
  // value axis is labelled and the readout shows them in [0, m), as a compass tape, on steps that divide
  // a turn; a trace that turns more than m in view is drawn wrapped into [0, m), cut where it wraps.
  void setValueModulus(double m);
  void setAnnotations(const AnnotationModel* model) { annotations_ = model; }
  // Extra text after the readout values at a time (e.g. 1-sigma figures).
  void setExtraReadout(std::function<QString(double)> f) { extra_readout_ = std::move(f); }
  // The smallest y span shown (keeps a flat trace from magnifying noise), in y units.
  void setMinimumYSpan(double span) { min_y_span_ = span; }
  void setDark(bool dark);

  // One frame: reduce, replace, set ranges, place overlays.
  void refresh();
  void setCursorTime(double t_s, bool visible);
  double cursorTime() const { return cursor_t_; }
  bool cursorVisible() const { return cursor_visible_; }
  // Points drawn in the last refresh that reduced (all series).
  int lastPointCount() const { return last_points_; }
  // Polylines drawn in the last reducing refresh (all series): one per stretch between link gaps.
  int lastPieceCount() const { return last_pieces_; }
  const QString& readoutText() const { return readout_text_; }
  // The axes as drawn (ticks, labels) and the value range shown, as of the last reducing refresh.
  const AxisLayer& axes() const { return *axes_; }
  std::pair<double, double> yRange() const { return {y_lo_, y_hi_}; }

 Q_SIGNALS:
  void cursorMoved(double t_s);

 protected:
  void resizeEvent(QResizeEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;

 private:
  struct Bound {
    SeriesSpec spec;
    QList<QPointF> points;  // reduced, data coordinates (reused between frames)
    ColumnCache columns;    // reduced columns of earlier frames
  };
  // What the traces were last reduced from: equal keys draw the same traces.
  struct Key {
    std::vector<std::uint64_t> revisions;
    double t0 = 0, t1 = 0;
    QRectF area;
    bool operator==(const Key&) const = default;
  };
  double timeAtX(double x) const;
  double xAtTime(double t) const;
  void applyPens();
  void placeOverlays();
  void updateReadout();

  TimeAxis* axis_;
  QString unit_;
  bool log_y_;
  bool dark_ = false;
  double min_y_span_ = 1e-6;
  double modulus_ = 0.0;
  double label_origin_ = 0.0;  // what the time labels count from (TimeAxis::labelOrigin)
  bool wrapped_ = false;  // the last refresh drew the angle wrapped (it turned more than modulus_ in view)
  std::vector<Bound> series_;
  TraceLayer* traces_;
  Key drawn_;
  bool have_drawn_ = false;
  BackgroundItem* background_;
  AxisLayer* axes_;          // both axes and the grid, drawn by us (axis_layer.hpp)
  QValueAxis* theme_axis_;   // hidden: the chart theme's fonts and pens for axes_
  double y_lo_ = 0.0, y_hi_ = 1.0, y_step_ = 0.25;  // the value range shown and its tick step
  bool have_y_ = false;
  const Intervals* stationary_ = nullptr;
  const Intervals* gaps_ = nullptr;
  RectLayer* gap_layer_;
  const AnnotationModel* annotations_ = nullptr;
  std::function<QString(double)> extra_readout_;
  RectLayer* shade_;
  QGraphicsPathItem* marks_;
  RectLayer* ranges_;
  QGraphicsLineItem* cursor_line_;
  ReadoutItem* readout_;
  QString readout_text_;
  QRubberBand* band_ = nullptr;
  int press_x_ = 0;
  double press_t0_ = 0.0, press_t1_ = 0.0;
  enum class Drag { None, Pan, Band } drag_ = Drag::None;
  double cursor_t_ = 0.0;
  bool cursor_visible_ = false;
  int last_points_ = 0, last_pieces_ = 0;
};

}  // namespace sd::ui
