#pragma once
// Noise figures the error-state filter needs, as continuous-time densities (one value per axis).
//   gyro white noise N_g [rad/s/sqrt(Hz)] = angle random walk [rad/sqrt(s)];
//   accel white noise N_a [m/s^2/sqrt(Hz)] = velocity random walk [m/s/sqrt(s)];
//   bias random walks [rad/s/sqrt(s)], [m/s^2/sqrt(s)] (how fast the biases may wander).
// Per-sample sigma at rate fs is N * sqrt(fs); fromSampleVariance inverts that.

#include <Eigen/Core>

namespace sd {

struct ImuNoise {
  Eigen::Vector3d gyro_white_rad_s_sqrt_hz = Eigen::Vector3d::Constant(1e-4);
  Eigen::Vector3d accel_white_m_s2_sqrt_hz = Eigen::Vector3d::Constant(1e-3);
  Eigen::Vector3d gyro_bias_walk_rad_s_sqrt_s = Eigen::Vector3d::Constant(1e-6);
  Eigen::Vector3d accel_bias_walk_m_s2_sqrt_s = Eigen::Vector3d::Constant(1e-5);
  // 1-sigma of each gyro scale-factor and misalignment term (fraction; the prior of the filter's dK
  // states). Cheap units are specified below 1 %. The terms may wander slowly (temperature).
  double gyro_scale_misalignment = 0.01;
  double gyro_scale_walk_per_sqrt_s = 1e-6;

  // From per-axis variances of a still window sampled every dt_s. The bias walks are not observable
  // in a short window; they default to values that let each bias move by one per-sample sigma over
  // ~30 minutes (sigma / sqrt(1800 s)), a slow drift the filter can follow between stops.
  static ImuNoise fromSampleVariance(const Eigen::Vector3d& gyro_var_rad2_s2, const Eigen::Vector3d& accel_var_m2_s4,
                                     double dt_s);
};

inline ImuNoise ImuNoise::fromSampleVariance(const Eigen::Vector3d& gyro_var, const Eigen::Vector3d& accel_var,
                                             double dt_s) {
  ImuNoise n;
  n.gyro_white_rad_s_sqrt_hz = (gyro_var * dt_s).cwiseSqrt();
  n.accel_white_m_s2_sqrt_hz = (accel_var * dt_s).cwiseSqrt();
  n.gyro_bias_walk_rad_s_sqrt_s = gyro_var.cwiseSqrt() / std::sqrt(1800.0);
  n.accel_bias_walk_m_s2_sqrt_s = accel_var.cwiseSqrt() / std::sqrt(1800.0);
  return n;
}

}  // namespace sd
