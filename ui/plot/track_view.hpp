#pragma once
// Top-down N-E track with equal metres per pixel on both axes (a square stays square): Qt Charts
// draws the axes, grid and the two dots, a TraceLayer the track. The track is thinned to points at
// least half a pixel apart (keeps the shape at any length); extent and thinned points are kept up to
// date incrementally, so a refresh with a few new samples costs those samples, not the whole run.
// A dot marks the position at the cursor time.

#include <QChartView>
#include <QList>
#include <QPointF>
#include <cstdint>

#include "ui/plot/history.hpp"

class QScatterSeries;
class QValueAxis;

namespace sd::ui {

class TraceLayer;

class TrackView : public QChartView {
  Q_OBJECT
 public:
  // north/east: channels of `history` in metres.
  TrackView(const History* history, int north, int east, QWidget* parent = nullptr);
  // Channels of the 1-sigma north and east errors [m] and their correlation: the view then draws the
  // error ellipse at the cursor (at the newest sample while following).
  void setUncertainty(int sigma_north, int sigma_east, int corr_ne);
  // The ellipse drawn now, (east, north) [m]; empty without uncertainty.
  const QPolygonF& ellipse() const { return ellipse_m_; }
  void refresh();
  void setCursorTime(double t_s, bool visible);
  void setDark(bool dark);
  int lastPointCount() const { return last_points_; }

 protected:
  void resizeEvent(QResizeEvent* e) override;

 private:
  void thin(std::size_t from, double min_step_m);

  const History* history_;
  int north_, east_;
  int sigma_n_ = -1, sigma_e_ = -1, corr_ = -1;
  QPolygonF ellipse_m_;
  // Metres (east, north) to pixels, with the mapping of the last refresh.
  QPointF toPixels(double east_m, double north_m) const;
  QRectF px_area_;
  double px_x0_ = 0.0, px_y0_ = 0.0, px_scale_ = 1.0;
  TraceLayer* track_;
  QScatterSeries* start_;
  QScatterSeries* cursor_;
  QValueAxis* x_;
  QValueAxis* y_;
  // Incremental state: samples [0, scanned_) of history generation generation_ are in the extent;
  // thinned_ holds them thinned at thin_step_m_ (last_kept_: the last sample kept).
  std::uint64_t generation_ = ~std::uint64_t{0};
  std::size_t scanned_ = 0;
  double n0_ = 0, n1_ = 0, e0_ = 0, e1_ = 0;
  QList<QPointF> thinned_;  // (east, north) [m]
  double thin_step_m_ = 0.0;
  double last_n_ = 0, last_e_ = 0;
  double cursor_t_ = 0.0;
  bool cursor_visible_ = false;
  int last_points_ = 0;
};

}  // namespace sd::ui
