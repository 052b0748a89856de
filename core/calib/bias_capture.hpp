#pragma once
// Bias capture over a stationary window (the seed's "first 200 stationary samples", done properly):
// collects N samples or T seconds while the detector says stationary, aborts with a message when
// motion appears, and reports per axis mean, min, max, variance and the standard error of the mean in
// SI (rad/s, m/s^2) and in sensor units (deg/s, g).

#include <array>
#include <cstddef>
#include <span>
#include <string>

#include "core/calib/axis_stats.hpp"
#include "core/nav/imu_sample.hpp"

namespace sd {

struct BiasCaptureOptions {
  std::size_t samples = 200;  // the seed's window; ignored when duration_s > 0
  double duration_s = 0.0;
  bool wait_for_stationary = true;  // false: the first sample must already be stationary
  double g_m_s2 = 9.80665;          // for the g unit of the sensor-unit report
};

enum class CaptureState { Waiting, Collecting, Done, Aborted };

struct BiasCaptureResult {
  std::array<AxisStats, 6> si{};      // gyro xyz [rad/s], accel xyz [m/s^2]
  std::array<AxisStats, 6> sensor{};  // gyro xyz [deg/s], accel xyz [g]
  std::size_t samples = 0;
  double t0_s = 0.0, t1_s = 0.0;  // start of the first interval, end of the last
  Eigen::Vector3d gyro_mean_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mean_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_std_error_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_std_error_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_sigma_rad_s = Eigen::Vector3d::Zero();  // per-sample standard deviation
  Eigen::Vector3d accel_sigma_m_s2 = Eigen::Vector3d::Zero();
};

class BiasCapture {
 public:
  explicit BiasCapture(const BiasCaptureOptions& options = {});
  // Feed one sample and the detector's verdict for it.
  CaptureState update(const ImuSample& sample, bool stationary);
  CaptureState state() const { return state_; }
  const std::string& message() const { return message_; }  // why it aborted
  BiasCaptureResult result() const;                         // of what was collected so far

 private:
  BiasCaptureOptions options_;
  CaptureState state_ = CaptureState::Waiting;
  std::string message_;
  RunningStats<6> stats_;
  double t0_s_ = 0.0, t1_s_ = 0.0;
};

// The result for statistics gathered elsewhere (captureWindow's, or a window read sample by sample).
BiasCaptureResult captureResult(const RunningStats<6>& stats, double t0_s, double t1_s, double g_m_s2 = 9.80665);

// Statistics of a whole window without a detector (every sample counted).
BiasCaptureResult captureWindow(std::span<const ImuSample> samples, std::size_t begin, std::size_t end,
                                double g_m_s2 = 9.80665);

}  // namespace sd

namespace sd {

// Standard error of the window's mean rate by batch means: the window is cut into `blocks` equal
// blocks, SE = std(block means) / sqrt(blocks). Unlike sigma/sqrt(n) it stays right for correlated or
// quantised noise (a quantised increment sum is exact to one count, so per-sample scatter overstates
// the error of the mean) and includes slow drift. Needs blocks >= 2 and >= 2 samples per block;
// otherwise returns the white-noise sigma/sqrt(n). Order: gyro xyz [rad/s], accel xyz [m/s^2].
Eigen::Matrix<double, 6, 1> batchMeanStdError(std::span<const ImuSample> samples, std::size_t begin,
                                              std::size_t end, std::size_t blocks = 30);

// batchMeanStdError one sample at a time, for a window whose length `n` is known in advance: feed its
// samples in order. Holds one block's sums.
class BatchMeanAccumulator {
 public:
  explicit BatchMeanAccumulator(std::size_t n, std::size_t blocks = 30);
  void add(const ImuSample& s);
  Eigen::Matrix<double, 6, 1> stdError() const;

 private:
  std::size_t per_ = 0, blocks_ = 0, k_ = 0;
  bool batched_ = false;
  RunningStats<6> all_, means_;
  Eigen::Matrix<double, 6, 1> sum_ = Eigen::Matrix<double, 6, 1>::Zero();
  double dt_ = 0.0;
};

}  // namespace sd
