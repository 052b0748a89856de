#pragma once
// Plots drawn with QPainter alone (Qt Gui; no Widgets, no Charts), so the same code paints PDF pages,
// PNG images and SVG files: axes with ticks, units on both axes, a legend, annotations (instant markers
// as dashed vertical lines, ranges shaded, labels), and a min/max-per-column reduction so a long series
// costs at most four points per output column.

#include <QColor>
#include <QPainter>
#include <QRectF>
#include <QString>
#include <vector>

#include "report/report_data.hpp"

namespace sd::report {

struct PlotLine {
  QString name;
  QColor color;
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;
  double break_jump = 0.0;  // > 0: no line between neighbours further apart in y (yaw wrapping 360 -> 0)
  bool dashed = false;
};

struct PlotSpec {
  QString title;
  QString x_label;  // with the unit, e.g. "time [s]"
  QString y_label;
  std::vector<PlotLine> lines;
  const std::vector<Annotation>* annotations = nullptr;
  // Track plots (x, y not time): the annotations are placed at the sample nearest their time, looked up
  // in `time_s` (the same length as the lines' x and y). Null: annotations mark the x (time) axis.
  const std::vector<double>* time_s = nullptr;
  bool equal_aspect = false;  // same metres per unit on both axes (tracks)
  bool fixed_y = false;       // use y_min..y_max instead of the data's range
  double y_min = 0.0, y_max = 0.0;
  // Link gaps in device time: shaded grey on time plots, and every line breaks across them.
  const std::vector<std::pair<double, double>>* gaps = nullptr;
};

// Paints `spec` into `rect` (device coordinates); `pt` is device units per typographic point (PDF at
// 300 dpi: 300/72), for line widths and margins. Fonts are set in points.
void paintPlot(QPainter& p, const QRectF& rect, const PlotSpec& spec, double pt);

enum class Figure { Attitude, Velocity, Position, Track };
inline constexpr Figure kAllFigures[] = {Figure::Attitude, Figure::Velocity, Figure::Position, Figure::Track};
// "attitude", "velocity", "position", "track" (the image file names).
QString figureName(Figure f);
// One figure of the report (attitude has two panels: roll and pitch; yaw).
void paintFigure(QPainter& p, const QRectF& rect, const ReportData& data, Figure f, double pt);

// "Nice" tick positions (1, 2 or 5 times a power of ten) covering [lo, hi], about `target` of them.
std::vector<double> niceTicks(double lo, double hi, int target, double* step = nullptr);

// Indices of the points to draw of an x-sorted series mapped to columns `column_of(i)`: per column the
// first, the minimum, the maximum and the last point, in index order (the envelope is kept exactly).
std::vector<std::size_t> minMaxPerColumn(const std::vector<double>& y, const std::vector<long>& column);

}  // namespace sd::report
