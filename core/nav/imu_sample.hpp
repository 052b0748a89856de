#pragma once
// The one IMU sample type of the whole product. SI inside: seconds, radians, m/s, m/s^2, deg C.
//
// Increments are the primary quantity: dtheta_rad and dvel_m_s integrate the body angular rate and the
// specific force (FRD body frame, f = a - g, so a level still unit reads f_z = -9.8 m/s^2) over the
// interval (time_s - dt_s, time_s]. Sources that give rates convert by the single rule
// dtheta = gyro * dt, dvel = accel * dt (see rateToIncrement): the rate is taken as the interval mean.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <algorithm>

namespace sd {

namespace sample_flags {
inline constexpr std::uint32_t kGap = 1u << 0;                // samples missing before this one
inline constexpr std::uint32_t kChecksumRecovered = 1u << 1;  // decoder resynchronised to reach it
inline constexpr std::uint32_t kOutOfOrder = 1u << 2;         // time not after the previous sample's
inline constexpr std::uint32_t kHostTime = 1u << 3;           // interval from host time, not device time
inline constexpr std::uint32_t kHasRates = 1u << 4;           // gyro/accel fields came from the source
inline constexpr std::uint32_t kHasRaw = 1u << 5;             // raw counts are valid
}  // namespace sample_flags

struct ImuSample {
  double time_s = 0.0;  // device time at the end of the interval
  double dt_s = 0.0;    // interval length
  Eigen::Vector3d dtheta_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d dvel_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();   // valid with kHasRates
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();   // specific force, valid with kHasRates
  double temperature_c = std::numeric_limits<double>::quiet_NaN();
  std::array<std::int32_t, 8> raw{};  // device counts: rates xyz, accels xyz, temperature, timer
  std::uint32_t flags = 0;

  bool has(std::uint32_t flag) const { return (flags & flag) != 0; }
};

// The documented rate -> increment rule: the rate at a sample is the mean over its interval.
inline void rateToIncrement(ImuSample& s) {
  s.dtheta_rad = s.gyro_rad_s * s.dt_s;
  s.dvel_m_s = s.accel_m_s2 * s.dt_s;
  s.flags |= sample_flags::kHasRates;
}

// Mean rates of an increment-only sample (for plots and detectors).
inline void incrementToRate(ImuSample& s) {
  if (s.dt_s > 0.0) {
    s.gyro_rad_s = s.dtheta_rad / s.dt_s;
    s.accel_m_s2 = s.dvel_m_s / s.dt_s;
  }
}

// Index range [begin, end) of the samples whose intervals (time_s - dt_s, time_s] lie inside
// [t0_s, t1_s] (1 ns slack for times written in decimal). Samples in time order.
inline std::pair<std::size_t, std::size_t> indexRange(std::span<const ImuSample> samples, double t0_s, double t1_s) {
  const auto lo = std::partition_point(samples.begin(), samples.end(),
                                       [&](const ImuSample& s) { return s.time_s - s.dt_s < t0_s - 1e-9; });
  const auto hi = std::partition_point(lo, samples.end(), [&](const ImuSample& s) { return s.time_s <= t1_s + 1e-9; });
  return {static_cast<std::size_t>(lo - samples.begin()), static_cast<std::size_t>(hi - samples.begin())};
}

}  // namespace sd
