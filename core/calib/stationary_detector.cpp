#include "core/calib/stationary_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/calib/chi_square.hpp"
#include "core/nav/units.hpp"

namespace sd {

using Vec6 = Eigen::Matrix<double, 6, 1>;

std::string_view toString(DetectorKind k) {
  switch (k) {
    case DetectorKind::Variance: return "variance";
    case DetectorKind::Glrt: return "glrt";
    case DetectorKind::Seed: return "seed";
  }
  return "?";
}

std::optional<DetectorKind> detectorKindFromString(std::string_view name) {
  if (name == "variance") return DetectorKind::Variance;
  if (name == "glrt") return DetectorKind::Glrt;
  if (name == "seed") return DetectorKind::Seed;
  return std::nullopt;
}

Vec6 sampleRates(const ImuSample& s) {
  Vec6 y;
  if (s.has(sample_flags::kHasRates)) {
    y << s.gyro_rad_s, s.accel_m_s2;
  } else if (s.dt_s > 0.0) {
    y << s.dtheta_rad / s.dt_s, s.dvel_m_s / s.dt_s;
  } else {
    y.setZero();
  }
  return y;
}

StationaryDetector::StationaryDetector(const DetectorOptions& options) { setOptions(options); }

void StationaryDetector::setOptions(const DetectorOptions& options) {
  options_ = options;
  window_ = options_.kind == DetectorKind::Seed ? std::max(2, options_.seed_range + 1) : std::max(2, options_.window);
  ring_.assign(static_cast<std::size_t>(window_), Vec6::Zero());
  reset();
}

void StationaryDetector::reset() {
  head_ = 0;
  count_ = 0;
  pushes_ = 0;
  sum_.setZero();
  sum_sq_.setZero();
  shift_set_ = false;
  seed_have_block_ = false;
  seed_last_stat_ = 0.0;
  raw_stationary_ = false;
  output_ = false;
}

void StationaryDetector::recomputeSums() {
  sum_.setZero();
  sum_sq_.setZero();
  for (int i = 0; i < count_; ++i) {
    sum_ += ring_[static_cast<std::size_t>(i)];
    sum_sq_ += ring_[static_cast<std::size_t>(i)].cwiseAbs2();
  }
}

// Running sums over the ring; values are shifted by the first accelerometer reading so the variance
// (S2 - S1^2/W) does not cancel g^2. Sums are rebuilt every 4096 samples to stop rounding drift.
void StationaryDetector::push(const Vec6& y_raw) {
  if (!shift_set_) {
    shift_.setZero();
    shift_.tail<3>() = y_raw.tail<3>();
    shift_set_ = true;
  }
  const Vec6 y = y_raw - shift_;
  auto& slot = ring_[static_cast<std::size_t>(head_)];
  if (count_ == window_) {
    sum_ -= slot;
    sum_sq_ -= slot.cwiseAbs2();
  } else {
    ++count_;
  }
  slot = y;
  sum_ += y;
  sum_sq_ += y.cwiseAbs2();
  head_ = (head_ + 1) % window_;
  if (++pushes_ % 4096 == 0) recomputeSums();
}

double StationaryDetector::varianceStatistic() const {
  const double w = window_;
  const Vec6 var = ((sum_sq_ - sum_.cwiseAbs2() / w) / (w - 1.0)).cwiseMax(0.0);
  Vec6 ref;
  ref << options_.gyro_ref_var_rad2_s2, options_.accel_ref_var_m2_s4;
  return var.cwiseQuotient(ref.cwiseMax(std::numeric_limits<double>::min())).maxCoeff();
}

// Skog et al. 2010 Eq. (9) without an explicit window sum: sum |f - g u|^2 = W tr(S_f) + W (|m| - g)^2
// with m the window mean and S_f the biased window covariance, because u = m/|m|.
double StationaryDetector::glrtStatistic() const {
  const double w = window_;
  const Vec6 centred = (sum_sq_ - sum_.cwiseAbs2() / w).cwiseMax(0.0);
  const Eigen::Vector3d mean_f = sum_.tail<3>() / w + shift_.tail<3>();
  const double mag_err = mean_f.norm() - options_.gravity_m_s2;
  const double accel_term = centred.tail<3>().sum() + w * mag_err * mag_err;
  const double gyro_term = sum_sq_.head<3>().sum();  // gyro is not shifted: sum |w|^2
  const double sa2 = options_.glrt_sigma_accel_m_s2 * options_.glrt_sigma_accel_m_s2;
  const double sg2 = options_.glrt_sigma_gyro_rad_s * options_.glrt_sigma_gyro_rad_s;
  return (accel_term / sa2 + gyro_term / sg2) / w;
}

DetectorOutput StationaryDetector::update(const ImuSample& sample) {
  const Vec6 y = sampleRates(sample);
  DetectorOutput out;
  bool full = false;
  if (options_.kind == DetectorKind::Seed) {
    // Seed units: deg/s for the rates, m/s^2 for the accelerations (cov_filter3 thresholds).
    Vec6 ys = y;
    ys.head<3>() *= units::kDegPerRad;
    push(ys);
    out.threshold = 1.0;
    if (count_ == window_) {
      const double w = window_;
      const Vec6 var = ((sum_sq_ - sum_.cwiseAbs2() / w) / (w - 1.0)).cwiseMax(0.0);
      double stat = var.tail<3>().maxCoeff() / options_.seed_accel_thresh_m2_s4;
      for (int i = 0; i < 3; ++i) stat = std::max(stat, var(i) / options_.seed_gyro_thresh_deg2_s2(i));
      seed_last_stat_ = stat;
      seed_have_block_ = true;
      count_ = 0;  // non-overlapping blocks
      head_ = 0;
      sum_.setZero();
      sum_sq_.setZero();
    }
    full = seed_have_block_;
    out.statistic = seed_have_block_ ? seed_last_stat_ : std::numeric_limits<double>::quiet_NaN();
  } else {
    push(y);
    full = count_ == window_;
    if (options_.kind == DetectorKind::Variance) {
      out.threshold = options_.multiplier;
      out.statistic = full ? varianceStatistic() : std::numeric_limits<double>::quiet_NaN();
    } else {
      out.threshold = options_.glrt_gamma;
      out.statistic = full ? glrtStatistic() : std::numeric_limits<double>::quiet_NaN();
    }
  }
  if (!full) {
    raw_stationary_ = false;
    output_ = false;
    out.stationary = false;
    return out;
  }
  const bool was = raw_stationary_;
  raw_stationary_ = was ? out.statistic <= out.threshold : out.statistic < options_.enter_factor * out.threshold;
  if (raw_stationary_ && !was) raw_since_s_ = sample.time_s;
  output_ = raw_stationary_ && (sample.time_s - raw_since_s_ >= options_.min_hold_s - 1e-12);
  out.stationary = output_;
  return out;
}

double varianceFalseAlarm(int window, double multiplier, int axes) {
  const double dof = window - 1;
  const double p_axis = chiSquareSurvival(multiplier * dof, dof);
  return -std::expm1(axes * std::log1p(-p_axis));  // 1 - (1 - p)^axes without cancellation
}

double varianceMultiplierFor(int window, double p_false_alarm) {
  const double dof = window - 1;
  return chiSquareQuantile(1.0 - p_false_alarm, dof) / dof;
}

double glrtFalseAlarm(int window, double gamma) {
  return chiSquareSurvival(window * gamma, 6.0 * window - 2.0);
}

double glrtGammaFor(int window, double p_false_alarm) {
  return chiSquareQuantile(1.0 - p_false_alarm, 6.0 * window - 2.0) / window;
}

DetectorOptions optionsFromRest(const std::vector<ImuSample>& rest, const DetectorOptions& base) {
  DetectorOptions o = base;
  if (rest.size() < 2) return o;
  // Two-pass mean/variance (numerically safe for g-sized accelerations).
  Vec6 mean = Vec6::Zero();
  for (const auto& s : rest) mean += sampleRates(s);
  mean /= static_cast<double>(rest.size());
  Vec6 var = Vec6::Zero();
  for (const auto& s : rest) var += (sampleRates(s) - mean).cwiseAbs2();
  var /= static_cast<double>(rest.size() - 1);
  // An axis whose quantised output never changed has zero variance: floor it at 1e-6 of the others.
  const double floor_g = 1e-6 * std::max(var.head<3>().maxCoeff(), 1e-30);
  const double floor_a = 1e-6 * std::max(var.tail<3>().maxCoeff(), 1e-30);
  const double ma = base.glrt_motion_sigma_accel_m_s2, mg = base.glrt_motion_sigma_gyro_rad_s;
  o.gyro_ref_var_rad2_s2 = (var.head<3>().cwiseMax(floor_g).array() + mg * mg).matrix();
  o.accel_ref_var_m2_s4 = (var.tail<3>().cwiseMax(floor_a).array() + ma * ma).matrix();
  o.glrt_sigma_accel_m_s2 = std::sqrt(std::max(var.tail<3>().mean() + ma * ma, 1e-30));
  // The GLRT gyro term uses |w|^2 itself (earth rate and bias included), so use the mean square.
  o.glrt_sigma_gyro_rad_s =
      std::sqrt(std::max(var.head<3>().mean() + mean.head<3>().squaredNorm() / 3.0 + mg * mg, 1e-30));
  o.gravity_m_s2 = mean.tail<3>().norm();
  const double span_s = rest.back().time_s - (rest.front().time_s - rest.front().dt_s);
  const double dt_s = span_s / static_cast<double>(rest.size());
  if (base.window_s > 0.0 && dt_s > 0.0) {
    o.window = static_cast<int>(std::clamp(std::lround(base.window_s / dt_s), 2L, 100000L));
    o.seed_range = o.window - 1;
  }
  if (base.false_alarm > 0.0 && base.false_alarm < 1.0) {
    o.multiplier = varianceMultiplierFor(o.window, base.false_alarm);
    o.glrt_gamma = glrtGammaFor(o.window, base.false_alarm);
  }
  return o;
}

}  // namespace sd
