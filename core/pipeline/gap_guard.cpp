#include "core/pipeline/gap_guard.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/calib/alignment.hpp"
#include "core/calib/chi_square.hpp"
#include "core/nav/rotation.hpp"

namespace sd {

namespace {
using es::kAccelBias;
using es::kAtt;
using es::kGyroBias;
using es::kGyroScale;
using es::kPos;
using es::kVel;

// The largest heading variance that means anything: a heading uniform on the circle.
constexpr double kUniformHeadingVar = std::numbers::pi * std::numbers::pi / 3.0;
// The tilt prior levelling starts from: wide against any cart or foot tilt error it must replace.
constexpr double kRelevelPrior_rad = 0.2;
constexpr double kOneG_m_s2 = 9.80665;

// Adds attitude noise q (NED, variances) that moves no position or velocity: dr and dv stay, so
// e_r = dr - [r x] phi and e_v = dv - [v x] phi take -[r x] and -[v x] of it (noise gain G =
// (-[r x]; -[v x]; I) on (e_r, e_v, phi)).
void addAttitudeNoise(ErrorCovariance& P, const Eigen::Vector3d& q, const Eigen::Vector3d& r_n_m,
                      const Eigen::Vector3d& v_n) {
  Eigen::Matrix<double, 9, 3> g;
  g << -skew(r_n_m), -skew(v_n), Eigen::Matrix3d::Identity();
  P.topLeftCorner<9, 9>() += g * q.asDiagonal() * g.transpose();
}
}  // namespace

GapCheck GapGuard::check(const ImuSample& s) {
  GapCheck c{s, 0.0, {}};
  if (!(typical_dt_s_ > 0.0)) {
    typical_dt_s_ = s.dt_s;
    last_ = s;
    return c;
  }
  const double t = typical_dt_s_;
  const bool gap = (s.has(sample_flags::kGap) ? s.dt_s > 1.5 * t : s.dt_s > options_.jump_factor * t) &&
                   s.dt_s - t > options_.min_gap_s;
  if (!gap) {
    const bool rates = s.has(sample_flags::kHasRates) && last_ && last_->has(sample_flags::kHasRates);
    if (rates && !s.has(sample_flags::kHostTime) && s.dt_s > 1.5 * t) bridge(c, *last_);
    // Follows a slow clock drift and a changed rate for good (a halved rate within ~12 samples); a
    // hole pulls it by at most 2.5 % (its interval counts as 1.5 typical ones), so holes close
    // together are still bridged whole.
    typical_dt_s_ += 0.05 * (std::min(s.dt_s, 1.5 * t) - t);
    last_ = c.sample;
    return c;
  }
  c.missing_s = s.dt_s - t;
  c.sample.dt_s = t;
  if (s.has(sample_flags::kHasRates)) {
    c.sample.dtheta_rad = s.gyro_rad_s * t;
    c.sample.dvel_m_s = s.accel_m_s2 * t;
  } else {
    // Increments only: they may cover the whole interval (an integrating logger) or just one period
    // (a logger that restarted its counts). A body's specific force is near 1 g, so the reading
    // whose force is nearer 1 g tells which.
    const double f_whole = s.dvel_m_s.norm() / s.dt_s, f_one = s.dvel_m_s.norm() / t;
    if (std::abs(f_whole - kOneG_m_s2) < std::abs(f_one - kOneG_m_s2)) {
      c.sample.dtheta_rad = s.dtheta_rad * (t / s.dt_s);
      c.sample.dvel_m_s = s.dvel_m_s * (t / s.dt_s);
    }
  }
  c.sample.flags |= sample_flags::kGap;
  last_ = c.sample;
  return c;
}

void GapGuard::bridge(GapCheck& c, const ImuSample& before) const {
  ImuSample& s = c.sample;
  const int m = std::max(2, static_cast<int>(std::lround(s.dt_s / typical_dt_s_)));
  const double h = s.dt_s / m;
  c.bridge.reserve(static_cast<std::size_t>(m - 1));
  for (int j = 1; j < m; ++j) {
    const double a = static_cast<double>(j) / m;
    ImuSample b;
    b.time_s = s.time_s - s.dt_s + j * h;
    b.dt_s = h;
    b.gyro_rad_s = (1.0 - a) * before.gyro_rad_s + a * s.gyro_rad_s;
    b.accel_m_s2 = (1.0 - a) * before.accel_m_s2 + a * s.accel_m_s2;
    b.dtheta_rad = b.gyro_rad_s * h;
    b.dvel_m_s = b.accel_m_s2 * h;
    b.temperature_c = (1.0 - a) * before.temperature_c + a * s.temperature_c;
    b.flags = sample_flags::kHasRates;
    c.bridge.push_back(b);
  }
  s.dt_s = h;
  s.dtheta_rad = s.gyro_rad_s * h;
  s.dvel_m_s = s.accel_m_s2 * h;
}

bool stillWindow(std::span<const ImuSample> calibrated, const ImuNoise& noise, const Eigen::Vector3d& gyro_bias_var,
                 double gravity_m_s2, double false_alarm) {
  if (calibrated.size() < 2) return false;
  Eigen::Vector3d f_sum = Eigen::Vector3d::Zero();
  for (const ImuSample& s : calibrated) f_sum += s.dvel_m_s / s.dt_s;
  if (!(f_sum.norm() > 0.0)) return false;
  const Eigen::Vector3d u = f_sum.normalized();
  double stat = 0.0;
  for (const ImuSample& s : calibrated) {
    const Eigen::Vector3d var_f = noise.accel_white_m_s2_sqrt_hz.cwiseAbs2() / s.dt_s;
    const Eigen::Vector3d var_w = noise.gyro_white_rad_s_sqrt_hz.cwiseAbs2() / s.dt_s + gyro_bias_var;
    const Eigen::Vector3d df = s.dvel_m_s / s.dt_s - gravity_m_s2 * u;
    const Eigen::Vector3d w = s.dtheta_rad / s.dt_s;
    stat += df.cwiseAbs2().cwiseQuotient(var_f).sum() + w.cwiseAbs2().cwiseQuotient(var_w).sum();
  }
  const double dof = 6.0 * static_cast<double>(calibrated.size()) - 2.0;
  return stat < chiSquareQuantile(1.0 - false_alarm, dof);
}

void relevel(NavState& nav, std::span<const ImuSample> calibrated) {
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  for (const ImuSample& s : calibrated) dv += s.dvel_m_s;
  if (!(dv.norm() > 0.0)) return;
  EulerAngles e = levelFromSpecificForce(dv);  // the direction is all levelling needs
  e.yaw_rad = eulerFromDcm(nav.C_n_b).yaw_rad;
  nav.setAttitude(e);
}

ErrorCovariance covarianceAcrossGap(const ErrorCovariance& P_in, double missing_s, const MotionBounds& b,
                                    const ImuNoise& noise, const Eigen::Vector3d& r_n_m, const Eigen::Vector3d& v_n,
                                    bool velocity_unknown) {
  const double t = missing_s;
  ErrorCovariance P = P_in;
  if (velocity_unknown) {
    // Nothing of the old velocity carries over: where the body went is bounded by speed x time only.
    P.middleRows<3>(kVel).setZero();
    P.middleCols<3>(kVel).setZero();
    const Eigen::Vector3d v_sigma(b.speed_m_s, b.speed_m_s, b.vertical_speed_m_s);
    P.block<3, 3>(kVel, kVel).diagonal() = v_sigma.cwiseAbs2();
    P.block<3, 3>(kPos, kPos).diagonal() += (v_sigma * t).cwiseAbs2();
  } else {
    // Coasted: e_r grows by e_v t (Phi = I + [0 tI; 0 0] on (e_r, e_v)), plus what a bounded
    // acceleration does about the coasted path.
    ErrorCovariance phi = ErrorCovariance::Identity();
    phi.block<3, 3>(kPos, kVel) = t * Eigen::Matrix3d::Identity();
    P = phi * P * phi.transpose();
    const double dv_h = std::min(b.accel_m_s2 * t, b.speed_m_s);
    const double dv_v = std::min(b.accel_m_s2 * t, b.vertical_speed_m_s);
    const double dr_h = std::min(0.5 * b.accel_m_s2 * t * t, b.speed_m_s * t);
    const double dr_v = std::min(0.5 * b.accel_m_s2 * t * t, b.vertical_speed_m_s * t);
    P.block<3, 3>(kVel, kVel).diagonal() += Eigen::Vector3d(dv_h * dv_h, dv_h * dv_h, dv_v * dv_v);
    P.block<3, 3>(kPos, kPos).diagonal() += Eigen::Vector3d(dr_h * dr_h, dr_h * dr_h, dr_v * dr_v);
  }
  const double tilt = std::min(b.turn_rate_rad_s * t, b.tilt_rad);
  const double turn = std::min(b.turn_rate_rad_s * t, std::numbers::pi);
  const double heading_add = std::clamp(kUniformHeadingVar - P(kAtt + 2, kAtt + 2), 0.0, turn * turn);
  addAttitudeNoise(P, Eigen::Vector3d(tilt * tilt, tilt * tilt, heading_add), r_n_m,
                   velocity_unknown ? Eigen::Vector3d::Zero() : v_n);
  P.block<3, 3>(kGyroBias, kGyroBias).diagonal() += noise.gyro_bias_walk_rad_s_sqrt_s.cwiseAbs2() * t;
  P.block<3, 3>(kAccelBias, kAccelBias).diagonal() += noise.accel_bias_walk_m_s2_sqrt_s.cwiseAbs2() * t;
  P.block<9, 9>(kGyroScale, kGyroScale).diagonal().array() +=
      noise.gyro_scale_walk_per_sqrt_s * noise.gyro_scale_walk_per_sqrt_s * t;
  return 0.5 * (P + P.transpose());
}

ErrorCovariance covarianceAfterRelevel(const ErrorCovariance& P_in, const NavState& nav, double gravity_m_s2,
                                       const ImuNoise& noise, double dt_s, std::size_t samples,
                                       const Eigen::Vector3d& r_n_m) {
  ErrorCovariance P = P_in;
  const double w2 = kRelevelPrior_rad * kRelevelPrior_rad;
  addAttitudeNoise(P, Eigen::Vector3d(w2, w2, 0.0), r_n_m, Eigen::Vector3d::Zero());
  // r_f = dba - C_b_n [g x] phi (ErrorStateFilter::stillAccelFilterCov), x and y rows: the tilt.
  const Eigen::Matrix3d h_att = -nav.C_n_b.transpose() * skew(Eigen::Vector3d(0.0, 0.0, gravity_m_s2));
  const double n = static_cast<double>(std::max<std::size_t>(samples, 1));
  for (int i = 0; i < 2; ++i) {
    ErrorRow h = ErrorRow::Zero();
    h.segment<3>(kAtt) = h_att.row(i);
    h(kAccelBias + i) = 1.0;
    const double a = noise.accel_white_m_s2_sqrt_hz(i);
    const double r = a * a / dt_s / n;  // the window mean's noise
    const ErrorVector pht = P * h.transpose();
    const double s = h.dot(pht) + r;
    if (!(s > 0.0)) continue;
    P.noalias() -= (pht / s) * pht.transpose();
  }
  return 0.5 * (P + P.transpose());
}

}  // namespace sd
