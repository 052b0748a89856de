#include "core/calib/bias_capture.hpp"

#include <cstdio>
#include <vector>

#include "core/calib/stationary_detector.hpp"
#include "core/nav/units.hpp"

namespace sd {

namespace {
BiasCaptureResult makeResult(const RunningStats<6>& st, double t0, double t1, double g) {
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
}  // namespace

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

BiasCaptureResult BiasCapture::result() const { return makeResult(stats_, t0_s_, t1_s_, options_.g_m_s2); }

BiasCaptureResult captureWindow(std::span<const ImuSample> samples, std::size_t begin, std::size_t end,
                                double g_m_s2) {
  RunningStats<6> st;
  for (std::size_t k = begin; k < end && k < samples.size(); ++k) st.add(sampleRates(samples[k]));
  const double t0 = begin < samples.size() ? samples[begin].time_s - samples[begin].dt_s : 0.0;
  const double t1 = end > begin && end - 1 < samples.size() ? samples[end - 1].time_s : t0;
  return makeResult(st, t0, t1, g_m_s2);
}

}  // namespace sd

namespace sd {

Eigen::Matrix<double, 6, 1> batchMeanStdError(std::span<const ImuSample> samples, std::size_t begin,
                                              std::size_t end, std::size_t blocks) {
  end = std::min(end, samples.size());
  const std::size_t n = end > begin ? end - begin : 0;
  if (blocks < 2 || n < 2 * blocks) {
    RunningStats<6> st;
    for (std::size_t k = begin; k < end; ++k) st.add(sampleRates(samples[k]));
    return st.stdError();
  }
  const std::size_t per = n / blocks;
  RunningStats<6> means;
  for (std::size_t b = 0; b < blocks; ++b) {
    // Block mean rate as sum of increments / sum of dt (exact for increment sources).
    Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
    double dt = 0.0;
    for (std::size_t k = begin + b * per; k < begin + (b + 1) * per; ++k) {
      sum.head<3>() += samples[k].dtheta_rad;
      sum.tail<3>() += samples[k].dvel_m_s;
      dt += samples[k].dt_s;
    }
    means.add(dt > 0 ? Eigen::Matrix<double, 6, 1>(sum / dt) : sum);
  }
  return means.stdError();
}

}  // namespace sd
