#include "core/calib/bias_capture.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "core/calib/stationary_detector.hpp"
#include "core/nav/units.hpp"

namespace sd {

BiasCaptureResult captureResult(const RunningStats<6>& st, double t0, double t1, double g) {
  BiasCaptureResult r;
  r.samples = st.count();
  r.t0_s = t0;
  r.t1_s = t1;
  for (int i = 0; i < 6; ++i) {
    r.si[static_cast<std::size_t>(i)] = st.axis(i);
    r.sensor[static_cast<std::size_t>(i)] = st.axis(i, i < 3 ? units::kDegPerRad : 1.0 / g);
  }
  r.gyro_mean_rad_s = st.mean().head<3>();
  r.accel_mean_m_s2 = st.mean().tail<3>();
  r.gyro_std_error_rad_s = st.stdError().head<3>();
  r.accel_std_error_m_s2 = st.stdError().tail<3>();
  r.gyro_sigma_rad_s = st.variance().head<3>().cwiseSqrt();
  r.accel_sigma_m_s2 = st.variance().tail<3>().cwiseSqrt();
  return r;
}

BiasCapture::BiasCapture(const BiasCaptureOptions& options) : options_(options) {}

CaptureState BiasCapture::update(const ImuSample& sample, bool stationary) {
  if (state_ == CaptureState::Done || state_ == CaptureState::Aborted) return state_;
  if (!stationary) {
    if (state_ == CaptureState::Collecting || !options_.wait_for_stationary) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "motion at t = %.3f s after %zu stationary samples: capture aborted",
                    sample.time_s, stats_.count());
      message_ = buf;
      state_ = CaptureState::Aborted;
    }
    return state_;
  }
  if (state_ == CaptureState::Waiting) {
    state_ = CaptureState::Collecting;
    t0_s_ = sample.time_s - sample.dt_s;
  }
  stats_.add(sampleRates(sample));
  t1_s_ = sample.time_s;
  const bool full = options_.duration_s > 0.0 ? (t1_s_ - t0_s_ >= options_.duration_s - 1e-9)
                                              : stats_.count() >= options_.samples;
  if (full) state_ = CaptureState::Done;
  return state_;
}

BiasCaptureResult BiasCapture::result() const { return captureResult(stats_, t0_s_, t1_s_, options_.g_m_s2); }

BiasCaptureResult captureWindow(std::span<const ImuSample> samples, std::size_t begin, std::size_t end,
                                double g_m_s2) {
  RunningStats<6> st;
  for (std::size_t k = begin; k < end && k < samples.size(); ++k) st.add(sampleRates(samples[k]));
  const double t0 = begin < samples.size() ? samples[begin].time_s - samples[begin].dt_s : 0.0;
  const double t1 = end > begin && end - 1 < samples.size() ? samples[end - 1].time_s : t0;
  return captureResult(st, t0, t1, g_m_s2);
}

}  // namespace sd

namespace sd {

Eigen::Matrix<double, 6, 1> batchMeanStdError(std::span<const ImuSample> samples, std::size_t begin,
                                              std::size_t end, std::size_t blocks) {
  end = std::min(end, samples.size());
  BatchMeanAccumulator acc(end > begin ? end - begin : 0, blocks);
  for (std::size_t k = begin; k < end; ++k) acc.add(samples[k]);
  return acc.stdError();
}

BatchMeanAccumulator::BatchMeanAccumulator(std::size_t n, std::size_t blocks)
    : per_(blocks > 0 ? n / blocks : 0), blocks_(blocks), batched_(blocks >= 2 && n >= 2 * blocks) {}

void BatchMeanAccumulator::add(const ImuSample& s) {
  if (!batched_) {
    all_.add(sampleRates(s));
    return;
  }
  if (k_++ >= per_ * blocks_) return;  // the remainder after the last full block
  // Block mean rate as sum of increments / sum of dt (exact for increment sources).
  sum_.head<3>() += s.dtheta_rad;
  sum_.tail<3>() += s.dvel_m_s;
  dt_ += s.dt_s;
  if (k_ % per_ != 0) return;
  means_.add(dt_ > 0 ? Eigen::Matrix<double, 6, 1>(sum_ / dt_) : sum_);
  sum_.setZero();
  dt_ = 0.0;
}

Eigen::Matrix<double, 6, 1> BatchMeanAccumulator::stdError() const {
  return batched_ ? means_.stdError() : all_.stdError();
}

}  // namespace sd
