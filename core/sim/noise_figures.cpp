#include "core/sim/noise_figures.hpp"

#include <algorithm>
#include <cmath>

namespace sd::sim {

ImuNoise noiseFromModel(const ImuErrorModel& m) {
  const NoiseDensities d = noiseDensities(m);
  ImuNoise n;
  n.gyro_white_rad_s_sqrt_hz = d.gyro_arw_rad_sqrt_s.cwiseMax(1e-9);
  n.accel_white_m_s2_sqrt_hz = d.accel_vrw_m_s_sqrt_s.cwiseMax(1e-9);
  for (int i = 0; i < 3; ++i) {
    n.gyro_bias_walk_rad_s_sqrt_s(i) =
        d.gyro_bias_tau_s(i) > 0 ? d.gyro_bias_sigma_rad_s(i) * std::sqrt(2.0 / d.gyro_bias_tau_s(i)) : 1e-9;
    n.accel_bias_walk_m_s2_sqrt_s(i) =
        d.accel_bias_tau_s(i) > 0 ? d.accel_bias_sigma_m_s2(i) * std::sqrt(2.0 / d.accel_bias_tau_s(i)) : 1e-9;
  }
  const double sf = m.gyro.scale_factor.cwiseAbs().maxCoeff();
  const double mis = m.gyro.misalignment.cwiseAbs().maxCoeff();
  n.gyro_scale_misalignment = std::max({sf, mis, 1e-4});  // one sigma for every dK term
  return n;
}

InitialUncertainty initialUncertaintyFromModel(const ImuErrorModel& m, InitialUncertainty base) {
  const NoiseDensities d = noiseDensities(m);
  // One sigma for all axes: the largest, so no axis is over-confident.
  const auto combined = [](const Eigen::Vector3d& fixed, const Eigen::Vector3d& turn_on, const Eigen::Vector3d& gm) {
    return (fixed.cwiseAbs2() + turn_on.cwiseAbs2() + gm.cwiseAbs2()).cwiseSqrt().maxCoeff();
  };
  base.gyro_bias_rad_s = std::max(combined(m.gyro.bias, d.gyro_turn_on_sigma_rad_s, d.gyro_bias_sigma_rad_s), 1e-9);
  base.accel_bias_m_s2 =
      std::max(combined(m.accel.bias, d.accel_turn_on_sigma_m_s2, d.accel_bias_sigma_m_s2), 1e-9);
  return base;
}

}  // namespace sd::sim
