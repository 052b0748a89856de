#pragma once
// The time range every time plot shows: one object shared by all plots, so zoom and pan in any plot
// move all of them. Holds the data extent and whether the view follows it (full view).

#include <QObject>
#include <cmath>

namespace sd::ui {

class TimeAxis : public QObject {
  Q_OBJECT
 public:
  using QObject::QObject;
  double start() const { return t0_; }
  double end() const { return t1_; }
  bool full() const { return full_; }
  // What time labels count from: 0, or the first sample's time when that is a clock's (a ROS or EuRoC
  // log stamps in seconds since 1970: "1.6e+09" on every tick says nothing).
  double labelOrigin() const { return std::abs(ext0_) >= kClockTime_s ? ext0_ : 0.0; }
  static constexpr double kClockTime_s = 1e5;  // > a day: no run's own clock starts there
  // New data extent; a full view follows it.
  void setExtent(double t0_s, double t1_s);
  void setRange(double t0_s, double t1_s);
  // factor < 1 zooms in, keeping `about_s` at the same place.
  void zoom(double factor, double about_s);
  void pan(double dt_s);
  void showAll();

 Q_SIGNALS:
  void rangeChanged();

 private:
  double ext0_ = 0.0, ext1_ = 1.0;
  double t0_ = 0.0, t1_ = 1.0;
  bool full_ = true;
};

}  // namespace sd::ui
