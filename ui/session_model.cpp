#include "ui/session_model.hpp"

#include <limits>

#include <array>
#include <cmath>

#include "core/nav/units.hpp"

namespace sd::ui {

namespace {
float f(double v) { return static_cast<float>(v); }
float deg(double rad) { return static_cast<float>(units::radToDeg(rad)); }
}  // namespace

SessionModel::SessionModel(QObject* parent) : QObject(parent) {}

void SessionModel::beginRun(quint64 job, const RunInfo& info) {
  job_ = job;
  info_ = info;
  complete_ = false;
  nav_.reset(kNavChannels);
  raw_.reset(kRawChannels);
  stationary_.clear();
  gaps_.clear();
  open_interval_ = false;
  euler_.reset();
  ++revision_;
  Q_EMIT runStarted(job);
}

void SessionModel::append(quint64 job, const SessionBatch& batch) {
  if (job != job_ || complete_) return;
  std::array<float, kNavChannels> v{};
  for (const PipelineOutput& o : batch.outputs) {
    // The tracker unwraps yaw (and resolves pitch loops), so a heading through north, or jittering
    // about it, is a continuous trace instead of a 360 deg jump; the yaw plot labels and reads it
    // modulo 360 (the CSV's and the PDF's [0, 360)), as a compass tape does.
    const EulerAngles e = euler_.update(o.nav.C_n_b);
    const Eigen::Vector3d ned = nedFromGeodetic(o.nav.position(), info_.origin);
    v[kRoll] = deg(e.roll_rad);
    v[kPitch] = deg(e.pitch_rad);
    // Shift the unwrapped trace by whole turns so it starts within [0, 360) deg.
    if (nav_.empty()) yaw_offset_deg_ = -360.0 * std::floor(units::radToDeg(e.yaw_rad) / 360.0);
    v[kYaw] = f(units::radToDeg(e.yaw_rad) + yaw_offset_deg_);
    for (int i = 0; i < 3; ++i) {
      v[static_cast<std::size_t>(kVelN + i)] = f(o.nav.vel_n_m_s[i]);
      v[static_cast<std::size_t>(kPosN + i)] = f(ned[i]);
      v[static_cast<std::size_t>(kSigmaN + i)] = f(o.sigma_pos_ned_m[i]);
    }
    v[kPosNHi] = f(ned.x() + o.sigma_pos_ned_m.x());
    v[kPosNLo] = f(ned.x() - o.sigma_pos_ned_m.x());
    v[kPosEHi] = f(ned.y() + o.sigma_pos_ned_m.y());
    v[kPosELo] = f(ned.y() - o.sigma_pos_ned_m.y());
    v[kSigmaYaw] = deg(o.sigma_yaw_rad);
    v[kCorrNE] = f(o.corr_ne);
    // No threshold yet (the still start the detector learns its thresholds from): nothing to show,
    // rather than a statistic and threshold of 0 that read like a measurement.
    const bool armed = o.detection.threshold > 0.0;
    v[kStatistic] = armed ? f(o.detection.statistic) : std::numeric_limits<float>::quiet_NaN();
    v[kThreshold] = armed ? f(o.detection.threshold) : std::numeric_limits<float>::quiet_NaN();
    v[kStationary] = o.stationary ? 1.0f : 0.0f;
    const double t = o.nav.time_s;
    if (o.gap_before_s > 0.0 && !nav_.empty()) gaps_.emplace_back(nav_.time().back(), t);
    nav_.append(t, v);
    if (o.stationary) {
      if (open_interval_) stationary_.back().second = t;
      else stationary_.emplace_back(t, t);
    }
    open_interval_ = o.stationary;
  }
  std::array<float, kRawChannels> r{};
  for (const RateSample& s : batch.rates) {
    for (int i = 0; i < 3; ++i) {
      r[static_cast<std::size_t>(kGyroX + i)] = deg(s.gyro_rad_s[i]);
      r[static_cast<std::size_t>(kAccelX + i)] = f(s.accel_m_s2[i]);
    }
    raw_.append(s.time_s, r);
  }
  ++revision_;
  Q_EMIT appended(job);
}

void SessionModel::endRun(quint64 job) {
  if (job != job_) return;
  complete_ = true;
  ++revision_;
  Q_EMIT runFinished(job);
}

double SessionModel::startTime() const {
  if (nav_.empty()) return raw_.empty() ? 0.0 : raw_.time().front();
  return raw_.empty() ? nav_.time().front() : std::min(nav_.time().front(), raw_.time().front());
}

double SessionModel::endTime() const {
  if (nav_.empty()) return raw_.empty() ? 0.0 : raw_.time().back();
  return raw_.empty() ? nav_.time().back() : std::max(nav_.time().back(), raw_.time().back());
}

}  // namespace sd::ui
