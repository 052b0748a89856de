#pragma once
// Zero-velocity detector for aided navigation: tests the bias-corrected measurements against what a
// still IMU would read given the current navigation solution,
//   r_f = f_b + C_b_n g_n        (specific force minus the reaction to gravity)
//   r_w = w_b - C_b_n w_ie_n     (body rate minus the earth rate)
// over the last W samples, in two tests that must both pass:
//   - T = (1/W) sum of r_f^T S_f^-1 r_f + r_w^T S_w^-1 r_w with S = R + F: R the white noise per
//     sample, F what the filter does not know of tilt and biases (r_f = dba - C_b_n [g x] phi,
//     r_w = dbg: F = H P H^T). For a still sensor T is chi2(6W)/W.
//   - the window mean m alone: m^T (R/W + F)^-1 m, chi2(6) for a still sensor, at the same false-alarm
//     rate. A stop may scatter, it may not accelerate: in T the mean is 6 of 6W degrees of freedom,
//     so a slow start from a stop (0.1 m/s^2) hides there whenever R is large, as when an idling
//     engine shook the start rest the noise figures come from; alone it shows.
// Without F, a cart that turns after a stop would see the tilt/bias combination that ZUPT resolved for
// the old heading as "motion" and never stop again. Unlike window-variance and GLRT tests it sees a
// smooth push or a steady turn (constant specific force off gravity, constant rate), the motions of a
// hand-pushed cart that a variance test calls "still". The attitude and bias estimates it needs are
// the filter's, which ZUPT keeps consistent exactly in the combination used here.

#include <Eigen/Core>
#include <vector>

#include "core/calib/stationary_detector.hpp"
#include "core/nav/nav_state.hpp"

namespace sd {

struct ResidualDetectorOptions {
  int window = 31;                // samples (0.15 s at 207 Hz: smooths mid-push dips of the statistic)
  double false_alarm = 1e-3;      // per-window probability of calling a still sensor "moving", per test
  double min_hold_s = 0.1;        // the raw verdict must hold this long before "stationary"
};

// One triad's residual covariance: the filter's part F and the white variance per sample (diagonal R).
struct ResidualCov {
  Eigen::Matrix3d filter;
  Eigen::Vector3d white;
};

class ResidualDetector {
 public:
  explicit ResidualDetector(const ResidualDetectorOptions& options);

  // `s` bias-corrected; `nav` the solution at the start of the sample's interval. The output's
  // statistic is T's; a window whose mean fails is reported at least at the threshold.
  DetectorOutput update(const ImuSample& s, const NavState& nav, double gravity_m_s2,
                        const Eigen::Vector3d& omega_ie_n, const ResidualCov& accel, const ResidualCov& gyro);
  double threshold() const { return threshold_; }
  // Forgets the window (samples before a link gap).
  void reset() { *this = ResidualDetector(options_); }

 private:
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  struct Entry {
    double e = 0.0;                     // r^T S^-1 r of one sample
    Vector6d r = Vector6d::Zero();      // (r_f, r_w)
  };
  ResidualDetectorOptions options_;
  double threshold_, mean_threshold_;
  std::vector<Entry> ring_;
  std::size_t head_ = 0, count_ = 0;
  double sum_ = 0.0;
  Vector6d sum_r_ = Vector6d::Zero();
  double still_since_s_ = 0.0;
  bool raw_still_ = false;
};

}  // namespace sd
