#include "core/calib/start_rest.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/calib/chi_square.hpp"
#include "core/calib/stationary_detector.hpp"
#include "core/nav/axes_map.hpp"
#include "core/nav/units.hpp"

namespace sd {

using Vec6 = Eigen::Matrix<double, 6, 1>;

StartRestCheck::StartRestCheck(const StartRestOptions& options, double start_time_s)
    : options_(options), start_s_(start_time_s), block_t0_s_(start_time_s) {
  shift_.setZero();
  b_sum_.setZero();
  b_sq_.setZero();
  ref_sum_.setZero();
  ref_ss_.setZero();
}

void StartRestCheck::finish(bool motion, std::size_t blocks_kept) {
  ended_ = true;
  motion_ = motion;
  still_samples_ = 0;
  for (std::size_t b = 0; b < blocks_kept; ++b) still_samples_ += block_samples_[b];
  still_s_ = blocks_kept > 0 ? block_end_s_[blocks_kept - 1] - start_s_ : 0.0;
}

int StartRestCheck::moved(const StartRestSway& sway, bool& var_down, std::string& reason) const {
  const double n = static_cast<double>(block_n_);
  const Vec6 mean = b_sum_ / n;
  const Vec6 var = ((b_sq_ - b_sum_.cwiseAbs2() / n) / (n - 1.0)).cwiseMax(0.0);
  const double nr = static_cast<double>(ref_n_);
  const double dof_ref = nr - static_cast<double>(block_samples_.size());
  const Vec6 ref_var = ref_ss_ / std::max(dof_ref, 1.0);
  const Vec6 ref_mean = ref_sum_ / nr;
  const double ratio_max =
      std::max(options_.min_variance_ratio, chiSquareQuantile(1.0 - options_.false_alarm, n - 1.0) / (n - 1.0));
  const double z = std::sqrt(chiSquareQuantile(1.0 - options_.false_alarm, 1.0));
  static const char* kAxis[6] = {"gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};
  for (int i = 0; i < 6; ++i) {
    const bool gyro = i < 3;
    // The allowance (see StartRestSway); it also keeps a quantised, perfectly quiet axis from
    // making every last-digit change "motion".
    const double q = gyro ? sway.gyro_allowance_rad_s : sway.accel_allowance_m_s2;
    const double v_ref = ref_var(i) + q * q;
    const double mean_floor = gyro ? sway.gyro_mean_floor_rad_s : sway.accel_mean_floor_m_s2;
    const double dmean = std::abs(mean(i) - ref_mean(i));
    const bool var_up = var(i) + q * q > ratio_max * v_ref;
    // A block much quieter than the ones before it: the start itself was moving.
    var_down = var(i) + q * q < v_ref / ratio_max;
    const bool mean_moved = dmean > mean_floor && dmean > z * std::sqrt(v_ref / n + v_ref / nr);
    if (!(var_up || var_down || mean_moved)) continue;
    const double scale = gyro ? units::kDegPerRad : 1.0;
    char buf[256];
    if (var_down)
      std::snprintf(buf, sizeof buf, "the first %.2f s moved: %s is %.1fx quieter at %.2f s", block_t0_s_ - start_s_,
                    kAxis[i], v_ref / (var(i) + q * q), block_t0_s_ - start_s_);
    else if (var_up)
      std::snprintf(buf, sizeof buf, "%s variance %.3gx the still part's at %.2f s", kAxis[i],
                    (var(i) + q * q) / v_ref, block_t0_s_ - start_s_);
    else
      std::snprintf(buf, sizeof buf, "%s mean moved by %.3g %s at %.2f s", kAxis[i], dmean * scale,
                    gyro ? "deg/s" : "m/s^2", block_t0_s_ - start_s_);
    reason = buf;
    return i;
  }
  var_down = false;
  return -1;
}

void StartRestCheck::closeBlock(double block_end_s) {
  const double n = static_cast<double>(block_n_);
  bool var_down = false;
  std::string reason;
  if (ref_n_ > 0 && moved(fallback_ ? *options_.fallback_sway : options_.sway, var_down, reason) >= 0) {
    // What would be kept: none after a quieter block, else all but the block before this one.
    const std::size_t kept = var_down || block_samples_.empty() ? 0 : block_samples_.size() - 1;
    const double kept_s = kept > 0 ? block_end_s_[kept - 1] - start_s_ : 0.0;
    bool down2 = false;
    std::string reason2;
    if (!fallback_ && options_.fallback_sway && kept_s < options_.min_still_s &&
        moved(*options_.fallback_sway, down2, reason2) < 0) {
      fallback_ = true;  // too short to be still: take the sway this rest may have, from here on
    } else {
      reason_ = reason;
      finish(true, kept);  // the block before this one may hold the motion's onset: dropped too
      return;
    }
  }
  ref_n_ += block_n_;
  ref_sum_ += b_sum_;
  ref_ss_ += b_sq_ - b_sum_.cwiseAbs2() / n;
  block_samples_.push_back(block_n_);
  block_end_s_.push_back(block_end_s);
  block_n_ = 0;
  b_sum_.setZero();
  b_sq_.setZero();
  block_t0_s_ = block_end_s;
}

bool StartRestCheck::add(const ImuSample& s) {
  if (ended_) return false;
  ++seen_;
  Vec6 y = sampleRates(s);
  if (!shift_set_) {
    shift_ = y;  // conditioning: variances of g-sized values
    shift_set_ = true;
  }
  y -= shift_;
  ++block_n_;
  b_sum_ += y;
  b_sq_ += y.cwiseAbs2();
  const double block_end_s = s.time_s;
  if (block_n_ >= 8 && block_end_s - block_t0_s_ >= options_.block_s - 1e-9) closeBlock(block_end_s);
  if (ended_) return true;
  if (s.time_s - start_s_ >= options_.max_s - 1e-9) {
    finish(false, block_samples_.size());  // a partial last block is left out: it was not tested
    return true;
  }
  return false;
}

std::string gravityAxesAdvice(const Eigen::Vector3d& f) {
  if (!(f.z() > 0.0)) return {};
  // f is in the body frame, i.e. in the sensor's axes as read: the map that reads it forward-right-down.
  Eigen::Index up = 0;
  f.cwiseAbs().maxCoeff(&up);
  const double up_sign = f(up) > 0.0 ? 1.0 : -1.0;
  const std::string spec = axesSpecString(axesForGravity(f));
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "gravity points up in the body frame at the start rest (specific force %.2f, %.2f, %.2f m/s^2; "
                "forward-right-down reads about 0, 0, -g level): the sensor looks %s-up; --axes %s reads it as "
                "forward-right-down",
                f.x(), f.y(), f.z(), up_sign > 0 ? (up == 0 ? "x" : up == 1 ? "y" : "z") : (up == 0 ? "-x" : up == 1 ? "-y" : "-z"),
                spec.c_str());
  return buf;
}

}  // namespace sd

namespace sd {

Eigen::Vector3d restMeanRateError(const std::vector<ImuSample>& rest, double block_s) {
  const std::size_t n = rest.size();
  if (n < 2) return Eigen::Vector3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& s : rest) mean += sampleRates(s).head<3>();
  mean /= static_cast<double>(n);
  Eigen::Vector3d ss = Eigen::Vector3d::Zero();
  for (const auto& s : rest) ss += (sampleRates(s).head<3>() - mean).cwiseAbs2();
  const Eigen::Vector3d white = (ss / (static_cast<double>(n - 1) * static_cast<double>(n))).cwiseSqrt();
  // Consecutive blocks of about block_s (by sample count at the rest's mean interval).
  const double span_s = rest.back().time_s - (rest.front().time_s - rest.front().dt_s);
  const std::size_t per = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(block_s * static_cast<double>(n) / span_s)));
  const std::size_t blocks = n / per;
  if (blocks < 2) return white;
  std::vector<Eigen::Vector3d> means(blocks, Eigen::Vector3d::Zero());
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t i = b * per; i < (b + 1) * per; ++i) means[b] += sampleRates(rest[i]).head<3>();
    means[b] /= static_cast<double>(per);
  }
  Eigen::Vector3d bm = Eigen::Vector3d::Zero();
  for (const auto& m : means) bm += m;
  bm /= static_cast<double>(blocks);
  Eigen::Vector3d bss = Eigen::Vector3d::Zero();
  for (const auto& m : means) bss += (m - bm).cwiseAbs2();
  const double nb = static_cast<double>(blocks);
  return white.cwiseMax((bss / ((nb - 1.0) * nb)).cwiseSqrt());
}

}  // namespace sd
