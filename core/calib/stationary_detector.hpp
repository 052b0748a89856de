#pragma once
// Streaming stationary (zero-velocity) detectors, one sample in, one verdict out, O(1) per sample.
//
//  Variance: sliding window of W samples; per axis the window variance of the rates (gyro rad/s,
//            specific force m/s^2) divided by that axis's reference variance (a captured rest, or an
//            absolute threshold with multiplier 1). statistic = max over the six axes, threshold =
//            multiplier. For white noise each ratio is chi2(W-1)/(W-1) (see varianceFalseAlarm).
//  Glrt:     Skog et al. 2010 (SHOE): T = (1/W) sum |f - g u|^2/sigma_a^2 + |w|^2/sigma_g^2, u the window
//            mean direction of f; threshold gamma. W*T ~ chi2(6W-2) for a still sensor with right sigmas.
//  Seed:     the 2003 report's cov_filter3: non-overlapping blocks of range+1 = 18 samples, unbiased
//            variance per axis against 2.8, 7.2, 1 (deg/s)^2 and 0.01 (m/s^2)^2. Causal here: each
//            sample carries the verdict of the last completed block (lag <= 18 samples). The exact
//            block-retroactive seed filter is seedVarianceFilter() in seed_filters.hpp.
//
// Hysteresis and hold: the raw verdict enters "stationary" when statistic < enter_factor * threshold
// and leaves when statistic > threshold; the output becomes stationary only after the raw verdict has
// held for min_hold_s (it leaves at once: a missed stop is cheap, a false ZUPT is not).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/nav/imu_sample.hpp"

namespace sd {

enum class DetectorKind { Variance, Glrt, Seed };
std::string_view toString(DetectorKind k);
std::optional<DetectorKind> detectorKindFromString(std::string_view name);

// Plain, copyable, serialisable options (every field is a number or an enum).
struct DetectorOptions {
  DetectorKind kind = DetectorKind::Variance;
  int window = 17;  // samples (Variance, Glrt); Seed uses seed_range + 1

  // Variance: reference variances per axis [(rad/s)^2, (m/s^2)^2] and the multiplier on them.
  Eigen::Vector3d gyro_ref_var_rad2_s2 = Eigen::Vector3d::Constant(1e-6);
  Eigen::Vector3d accel_ref_var_m2_s4 = Eigen::Vector3d::Constant(1e-4);
  double multiplier = 2.45;  // chi2(16) 99.9 % / 16: <= 0.1 % false "moving" per axis and window

  // Glrt: per-sample noise sigmas and the threshold gamma; gravity magnitude of the site.
  double glrt_sigma_accel_m_s2 = 0.01;
  double glrt_sigma_gyro_rad_s = 0.1 * 3.14159265358979323846 / 180.0;
  double glrt_gamma = 10.0;
  double gravity_m_s2 = 9.80665;

  // Seed: range (block = range + 1 samples) and thresholds in the seed's units.
  int seed_range = 17;
  Eigen::Vector3d seed_gyro_thresh_deg2_s2{2.8, 7.2, 1.0};
  double seed_accel_thresh_m2_s4 = 0.01;

  // Hysteresis (enter below enter_factor * threshold, leave above threshold) and hold time.
  double enter_factor = 1.0;
  double min_hold_s = 0.0;

  // Set from a rest by optionsFromRest (0: not used, `window` / `multiplier` / `glrt_gamma` stand):
  double window_s = 0.0;     // window as a duration, turned into samples at the rest's sample interval
  double false_alarm = 0.0;  // per-window probability that a still white-noise sensor leaves "stationary":
                             // multiplier and gamma become the chi-square quantiles for it
  // Variance and Glrt: what a "still" body may still do, added in quadrature to the rest's noise
  // (per-axis reference sigmas, GLRT sigmas). A foot in stance rolls over its contact point; a vehicle
  // at a stop vibrates (see motion_profile.hpp). 0: the sensor's noise alone.
  double glrt_motion_sigma_accel_m_s2 = 0.0;
  double glrt_motion_sigma_gyro_rad_s = 0.0;
};

struct DetectorOutput {
  double statistic = 0.0;  // Variance: max ratio; Glrt: T; Seed: max variance/threshold of last block
  double threshold = 0.0;  // statistic < threshold means raw stationary
  bool stationary = false; // after hysteresis and hold time; false until the first window is full
};

class StationaryDetector {
 public:
  explicit StationaryDetector(const DetectorOptions& options);
  DetectorOutput update(const ImuSample& sample);
  void reset();
  // Live tuning (window, thresholds, kind): takes effect at once and restarts the window.
  void setOptions(const DetectorOptions& options);
  const DetectorOptions& options() const { return options_; }

 private:
  void push(const Eigen::Matrix<double, 6, 1>& y);
  double varianceStatistic() const;
  double glrtStatistic() const;
  void recomputeSums();

  DetectorOptions options_;
  int window_;
  std::vector<Eigen::Matrix<double, 6, 1>> ring_;  // last W rate vectors (gyro, accel), shifted
  Eigen::Matrix<double, 6, 1> shift_ = Eigen::Matrix<double, 6, 1>::Zero();  // for conditioning
  bool shift_set_ = false;
  int head_ = 0;
  int count_ = 0;
  std::uint64_t pushes_ = 0;
  Eigen::Matrix<double, 6, 1> sum_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> sum_sq_ = Eigen::Matrix<double, 6, 1>::Zero();
  // Seed blocks.
  double seed_last_stat_ = 0.0;
  bool seed_have_block_ = false;
  // Hysteresis state.
  bool raw_stationary_ = false;
  double raw_since_s_ = 0.0;
  bool output_ = false;
};

// Rates of a sample: stored rates when present, otherwise increments / dt. Order gyro xyz, accel xyz.
Eigen::Matrix<double, 6, 1> sampleRates(const ImuSample& s);

// Per-sample probability that a still, white-noise sensor is flagged "moving" by the variance detector
// with this window and multiplier on `axes` independent axes: 1 - (1 - Q(chi2(W-1) > m (W-1)))^axes.
double varianceFalseAlarm(int window, double multiplier, int axes = 6);
// The multiplier that gives per-axis false-alarm probability p (e.g. 0.001): chi2inv(1-p, W-1)/(W-1).
double varianceMultiplierFor(int window, double p_false_alarm);
// GLRT false-alarm probability for threshold gamma with correct sigmas: Q(chi2(6W-2) > W gamma).
double glrtFalseAlarm(int window, double gamma);
double glrtGammaFor(int window, double p_false_alarm);

// Thresholds from a captured rest: reference variances = per-axis rest variance of the rates (Variance)
// and GLRT sigmas = RMS of the rest's per-axis standard deviations (Glrt), each with base's motion
// allowance added in quadrature, gravity = |mean f|. Window from base.window_s and threshold from
// base.false_alarm when they are set (at the rest's mean sample interval); otherwise kind, window,
// multiplier, gamma and hysteresis of `base` are kept. Needs >= 2 samples.
DetectorOptions optionsFromRest(const std::vector<ImuSample>& rest, const DetectorOptions& base);

}  // namespace sd
