#include "core/calib/alignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/calib/bias_capture.hpp"
#include "core/calib/segment_stream.hpp"
#include "core/nav/gravity.hpp"
#include "core/nav/units.hpp"
#include "core/nav/wgs84.hpp"

namespace sd {

EulerAngles levelFromSpecificForce(const Eigen::Vector3d& f) {
  EulerAngles e;
  e.roll_rad = std::atan2(-f.y(), -f.z());
  e.pitch_rad = std::atan2(f.x(), std::hypot(f.y(), f.z()));
  return e;
}

double headingFromEarthRate(const Eigen::Vector3d& w_b, double roll_rad, double pitch_rad) {
  const Eigen::Vector3d w_h = dcmFromEuler({roll_rad, pitch_rad, 0.0}) * w_b;
  return std::atan2(-w_h.y(), w_h.x());
}

namespace {
std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}
}  // namespace

AlignmentResult alignWindow(std::span<const ImuSample> samples, std::size_t begin, std::size_t end,
                            const AlignmentOptions& options) {
  end = std::min(end, samples.size());
  AlignmentAccumulator acc(end > begin ? end - begin : 0);
  for (std::size_t k = begin; k < end; ++k) acc.add(samples[k]);
  return acc.result(options);
}

AlignmentAccumulator::AlignmentAccumulator(std::size_t n) : n_(n), batch_(n) {}

void AlignmentAccumulator::add(const ImuSample& s) {
  if (stats_.count() == 0) t0_s_ = s.time_s - s.dt_s;
  t1_s_ = s.time_s;
  // Means as sum of increments over total time: exact for increment sources.
  sum_dtheta_ += s.dtheta_rad;
  sum_dvel_ += s.dvel_m_s;
  sum_dt_ += s.dt_s;
  stats_.add(sampleRates(s));
  // Batch means: right for the quantised increments of navigation-grade units (see bias_capture.hpp).
  batch_.add(s);
}

BiasCaptureResult AlignmentAccumulator::capture(double g_m_s2) const {
  return captureResult(stats_, t0_s_, t1_s_, g_m_s2);
}

AlignmentResult AlignmentAccumulator::result(const AlignmentOptions& options) const {
  AlignmentResult r;
  r.gravity_m_s2 = normalGravity(std::sin(options.lat_rad), options.height_m);
  r.earth_rate_horizontal_rad_s = wgs84::kEarthRate_rad_s * std::cos(options.lat_rad);
  r.euler.yaw_rad = options.user_yaw_rad;
  if (n_ < 2 || stats_.count() < 2) {
    r.verdict = "window holds fewer than 2 samples: user attitude kept";
    r.C_n_b = dcmFromEuler(r.euler);
    return r;
  }
  const BiasCaptureResult stats = capture(9.80665);
  r.samples = stats_.count();
  r.t0_s = stats.t0_s;
  r.t1_s = stats.t1_s;
  r.mean_gyro_rad_s = sum_dt_ > 0 ? Eigen::Vector3d(sum_dtheta_ / sum_dt_) : stats.gyro_mean_rad_s;
  r.mean_accel_m_s2 = sum_dt_ > 0 ? Eigen::Vector3d(sum_dvel_ / sum_dt_) : stats.accel_mean_m_s2;
  const Eigen::Matrix<double, 6, 1> se = batch_.stdError();
  r.gyro_std_error_rad_s = se.head<3>();
  r.accel_std_error_m_s2 = se.tail<3>();
  r.measured_rate_norm_rad_s = r.mean_gyro_rad_s.norm();

  const double f_norm = r.mean_accel_m_s2.norm();
  r.level_ok = std::abs(f_norm - r.gravity_m_s2) < 0.05 * r.gravity_m_s2;
  if (!r.level_ok) {
    r.verdict = fmt("|mean specific force| = %.4f m/s^2 is not gravity (%.4f m/s^2): not stationary, or wrong "
                    "units; user attitude kept",
                    f_norm, r.gravity_m_s2);
    r.C_n_b = dcmFromEuler(r.euler);
    return r;
  }
  const EulerAngles lev = levelFromSpecificForce(r.mean_accel_m_s2);
  r.euler.roll_rad = lev.roll_rad;
  r.euler.pitch_rad = lev.pitch_rad;
  r.tilt_sigma_rad = std::sqrt(r.accel_std_error_m_s2.head<2>().squaredNorm() / 2.0) / r.gravity_m_s2;

  // Heading error of the analytic gyrocompass: an error e perpendicular to the horizontal earth rate
  // turns the heading by e / (Omega cos lat). Noise: the standard error of the mean rate; bias: a priori.
  const double se2 = r.gyro_std_error_rad_s.squaredNorm() / 3.0;
  const double sigma_w = std::sqrt(se2 + options.gyro_bias_sigma_rad_s * options.gyro_bias_sigma_rad_s);
  r.heading_sigma_rad = sigma_w / std::max(r.earth_rate_horizontal_rad_s, 1e-300);
  // A bias well above earth rate shows as a mean rate magnitude far from Omega (5 sigma + 10 %).
  const double rate_gap = std::abs(r.measured_rate_norm_rad_s - wgs84::kEarthRate_rad_s);
  const double rate_allow = 5.0 * sigma_w + 0.1 * wgs84::kEarthRate_rad_s;
  const double dph = units::radPerSecToDegPerHour(1.0);
  if (!options.gyrocompass) {
    r.verdict = "levelled; gyrocompassing not requested: user heading kept";
  } else if (r.heading_sigma_rad > options.max_heading_sigma_rad) {
    r.verdict = fmt("gyrocompass refused: predicted heading sigma %.3g deg exceeds %.3g deg (gyro mean-rate "
                    "uncertainty %.3g deg/h against horizontal earth rate ",
                    units::radToDeg(r.heading_sigma_rad), units::radToDeg(options.max_heading_sigma_rad),
                    sigma_w * dph) +
                fmt("%.3f deg/h): user heading kept", r.earth_rate_horizontal_rad_s * dph);
  } else if (rate_gap > rate_allow) {
    r.verdict = fmt("gyrocompass refused: |mean rate| %.3f deg/h differs from earth rate %.3f deg/h by more "
                    "than noise allows (%.3f deg/h): gyro bias dominates; user heading kept",
                    r.measured_rate_norm_rad_s * dph, wgs84::kEarthRate_rad_s * dph, rate_allow * dph);
  } else {
    r.gyrocompass_feasible = true;
    r.gyrocompass_used = true;
    r.euler.yaw_rad = headingFromEarthRate(r.mean_gyro_rad_s, r.euler.roll_rad, r.euler.pitch_rad);
    r.verdict = fmt("gyrocompass accepted: predicted heading sigma %.3g deg (limit %.3g deg); |mean rate| "
                    "%.3f deg/h vs earth rate ",
                    units::radToDeg(r.heading_sigma_rad), units::radToDeg(options.max_heading_sigma_rad),
                    r.measured_rate_norm_rad_s * dph) +
                fmt("%.3f deg/h", wgs84::kEarthRate_rad_s * dph);
  }
  r.C_n_b = dcmFromEuler(r.euler);
  return r;
}

std::optional<StationarySegment> quietestWindow(const std::vector<ImuSample>& samples,
                                                const DetectorOptions& detector, const AlignmentOptions& options,
                                                const AutoWindowOptions& ao) {
  return quietestWindow(passesOver(samples), detector, options, ao);
}

std::optional<StationarySegment> quietestWindow(const SamplePasses& passes, const DetectorOptions& detector,
                                                const AlignmentOptions& options, const AutoWindowOptions& ao) {
  const double margin_s = ao.margin_s;
  const auto raw = findStationarySegments(passes, detector, 0.0);
  std::vector<SegmentTrim> trims;
  std::vector<StationarySegment> long_enough;
  for (const auto& seg : mergeSegments(passes, raw, ao.max_gap_s, ao.max_gap_rotation_rad))
    if (seg.t1_s - seg.t0_s >= ao.min_duration_s + 2.0 * margin_s) long_enough.push_back(seg), trims.emplace_back(seg, margin_s);
  visitSegments(passes, long_enough, [&](std::size_t i, std::size_t k, const ImuSample& s) { trims[i].add(k, s); });
  std::vector<StationarySegment> windows;
  std::vector<AlignmentAccumulator> sums;
  for (const auto& t : trims) {
    const StationarySegment seg = t.result();
    if (seg.end <= seg.begin + 1) continue;
    windows.push_back(seg);
    sums.emplace_back(seg.end - seg.begin);
  }
  visitSegments(passes, windows, [&](std::size_t i, std::size_t, const ImuSample& s) { sums[i].add(s); });
  std::optional<StationarySegment> best;
  double best_sigma = 1e300;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const AlignmentResult a = sums[i].result(options);
    if (a.level_ok && a.heading_sigma_rad < best_sigma) best_sigma = a.heading_sigma_rad, best = windows[i];
  }
  return best;
}

}  // namespace sd
