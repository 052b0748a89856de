#pragma once
// A sample from rates, as a source that gives rates makes one (the interval-mean rule, rateToIncrement).

#include <Eigen/Core>
#include <cstdint>

#include "core/nav/imu_sample.hpp"

namespace sd::test {

inline ImuSample rateSample(double t_s, double dt_s, const Eigen::Vector3d& w_b_rad_s,
                            const Eigen::Vector3d& f_b_m_s2, std::uint32_t flags = 0) {
  ImuSample s;
  s.time_s = t_s;
  s.dt_s = dt_s;
  s.gyro_rad_s = w_b_rad_s;
  s.accel_m_s2 = f_b_m_s2;
  rateToIncrement(s);
  s.flags |= flags;
  return s;
}

}  // namespace sd::test
