#include "core/aiding/residual_detector.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

#include "core/calib/chi_square.hpp"

namespace sd {

ResidualDetector::ResidualDetector(const ResidualDetectorOptions& options)
    : options_(options),
      threshold_(chiSquareQuantile(1.0 - options.false_alarm, 6.0 * std::max(options.window, 1)) /
                 std::max(options.window, 1)),
      mean_threshold_(chiSquareQuantile(1.0 - options.false_alarm, 6.0)),
      ring_(static_cast<std::size_t>(std::max(options.window, 1))) {}

DetectorOutput ResidualDetector::update(const ImuSample& s, const NavState& nav, double gravity_m_s2,
                                        const Eigen::Vector3d& omega_ie_n, const ResidualCov& accel,
                                        const ResidualCov& gyro) {
  const Eigen::Matrix3d c_b_n = nav.C_n_b.transpose();
  Entry in;
  in.r << s.accel_m_s2 + c_b_n.col(2) * gravity_m_s2, s.gyro_rad_s - c_b_n * omega_ie_n;
  Eigen::Matrix3d s_f = accel.filter, s_w = gyro.filter;
  s_f.diagonal() += accel.white;
  s_w.diagonal() += gyro.white;
  in.e = in.r.head<3>().dot(s_f.ldlt().solve(in.r.head<3>())) + in.r.tail<3>().dot(s_w.ldlt().solve(in.r.tail<3>()));
  // Running sums over the ring; recomputed from scratch each wrap so rounding cannot accumulate.
  sum_ += in.e - ring_[head_].e;
  sum_r_ += in.r - ring_[head_].r;
  ring_[head_] = in;
  head_ = (head_ + 1) % ring_.size();
  if (head_ == 0) {
    sum_ = 0.0;
    sum_r_.setZero();
    for (const Entry& v : ring_) sum_ += v.e, sum_r_ += v.r;
  }
  count_ = std::min(count_ + 1, ring_.size());

  const double w = static_cast<double>(ring_.size());
  const Vector6d m = sum_r_ / w;
  Eigen::Matrix3d m_f = accel.filter, m_w = gyro.filter;
  m_f.diagonal() += accel.white / w;
  m_w.diagonal() += gyro.white / w;
  const double t_mean = m.head<3>().dot(m_f.ldlt().solve(m.head<3>())) + m.tail<3>().dot(m_w.ldlt().solve(m.tail<3>()));

  DetectorOutput out;
  out.threshold = threshold_;
  out.statistic = sum_ / w;
  // One statistic on the plot: a failing mean shows at (or above) the threshold, scaled like T.
  if (t_mean >= mean_threshold_) out.statistic = std::max(out.statistic, threshold_ * t_mean / mean_threshold_);
  const bool still = count_ == ring_.size() && out.statistic < threshold_;
  if (still && !raw_still_) still_since_s_ = s.time_s;
  raw_still_ = still;
  out.stationary = still && s.time_s - still_since_s_ >= options_.min_hold_s;
  return out;
}

}  // namespace sd
