#pragma once
// The Calibrate dock's logic, without widgets: a bias capture over a stationary window (core/calib's
// BiasCapture fed by a per-axis variance detector on the operator's thresholds), the biases it implies
// for the pipeline, and the capture file (JSON, or CSV for spreadsheets). SI inside.

#include <QString>
#include <array>
#include <optional>
#include <vector>

#include "core/calib/bias_capture.hpp"
#include "core/calib/stationary_detector.hpp"
#include "core/nav/nav_state.hpp"

namespace sd::ui {

struct CaptureSettings {
  std::size_t samples = 1000;  // collected while still (about 5 s at 207 Hz)
  int window = 17;             // variance window [samples], the detector's
  // Motion check: a window variance above its threshold on any axis is motion.
  Eigen::Vector3d gyro_var_threshold_rad2_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_var_threshold_m2_s4 = Eigen::Vector3d::Zero();
  double g_m_s2 = 9.80665;
};

// One capture: feed samples until done() or aborted().
class CaptureRun {
 public:
  explicit CaptureRun(const CaptureSettings& settings);
  CaptureState feed(const ImuSample& s);
  CaptureState state() const { return capture_.state(); }
  bool finished() const { return state() == CaptureState::Done || state() == CaptureState::Aborted; }
  double progress() const;  // 0..1 of the samples wanted
  QString message() const;  // what is happening, or why it aborted
  // Per-axis variance of the latest full window (gyro xyz [(rad/s)^2], accel xyz [(m/s^2)^2]) and the
  // thresholds it is held against; nullopt until a window is full.
  std::optional<Eigen::Matrix<double, 6, 1>> windowVariance() const;
  Eigen::Matrix<double, 6, 1> thresholds() const;
  BiasCaptureResult result() const { return capture_.result(); }
  const CaptureSettings& settings() const { return settings_; }

 private:
  CaptureSettings settings_;
  StationaryDetector detector_;
  BiasCapture capture_;
  std::vector<Eigen::Matrix<double, 6, 1>> ring_;
  std::size_t pushed_ = 0;
};

// Detector options of the motion check (variance kind, thresholds as reference variances, x 1).
DetectorOptions captureDetector(const CaptureSettings& settings);

// Biases to remove from a still capture, given the attitude and place of the start:
//   gyro  = mean rate - C_b_n omega_ie^n(lat)        (a still unit measures earth rate)
//   accel = mean f    - C_b_n (0, 0, -g(lat, h))     (needs the true roll/pitch: a still capture cannot
//                                                     tell a horizontal accelerometer bias from tilt)
struct CaptureBiases {
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
};
CaptureBiases biasesFromCapture(const BiasCaptureResult& r, const NavState& start);

// The saved capture: statistics per axis and the biases (SI), with where it came from.
struct CaptureFile {
  BiasCaptureResult result;
  CaptureBiases biases;
  QString source;
};
// ".csv" writes a table (axis, unit, mean, min, max, std_error, variance, bias); anything else JSON.
bool saveCapture(const QString& path, const CaptureFile& file, QString& error);
// Reads a JSON capture written by saveCapture.
std::optional<CaptureFile> loadCapture(const QString& path, QString& error);

}  // namespace sd::ui
