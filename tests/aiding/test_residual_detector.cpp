// The residual zero-velocity detector's two tests (core/aiding/residual_detector.hpp): a still sensor
// passes at the stated false-alarm rate, and a slow start from a stop fails even when the noise figures
// are an idling engine's.

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "core/aiding/residual_detector.hpp"

namespace sd {
namespace {

constexpr double kG = 9.80665;

// Share of non-overlapping windows called "moving" (raw verdict: min_hold 0) for samples of white noise
// sigma_a [m/s^2] / sigma_w [rad/s] per axis around a constant forward acceleration `creep_m_s2`, with the
// detector told that same noise and no filter uncertainty. Level, earth rate ignored (it is in r_w's mean
// only at 1e-5 rad/s, far inside sigma_w / sqrt(W)).
double movingShare(double sigma_a, double sigma_w, double creep_m_s2, int windows, unsigned seed) {
  ResidualDetectorOptions o;
  o.min_hold_s = 0.0;
  ResidualDetector d(o);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const ResidualCov accel{Eigen::Matrix3d::Zero(), Eigen::Vector3d::Constant(sigma_a * sigma_a)};
  const ResidualCov gyro{Eigen::Matrix3d::Zero(), Eigen::Vector3d::Constant(sigma_w * sigma_w)};
  NavState nav;  // level: C_n_b = I
  ImuSample s;
  s.dt_s = 1.0 / 207.0;
  int moving = 0;
  for (int k = 0; k < windows * o.window; ++k) {
    s.time_s += s.dt_s;
    s.accel_m_s2 = Eigen::Vector3d(creep_m_s2 + sigma_a * n(rng), sigma_a * n(rng), -kG + sigma_a * n(rng));
    s.gyro_rad_s = Eigen::Vector3d(sigma_w * n(rng), sigma_w * n(rng), sigma_w * n(rng));
    const DetectorOutput out = d.update(s, nav, kG, Eigen::Vector3d::Zero(), accel, gyro);
    if ((k + 1) % o.window == 0 && !out.stationary) ++moving;
  }
  return static_cast<double>(moving) / windows;
}

TEST(ResidualDetector, AStillSensorPassesAtTheStatedFalseAlarmRate) {
  // Two tests at 1e-3 per window each: at most 2e-3 of still windows called moving. 20000 windows
  // expect <= 40; the bound 3e-3 is 2.2 sigma of a binomial above that (Poisson sd 6.3).
  const double share = movingShare(0.036, 0.0094, 0.0, 20000, 1);
  std::printf("still imu300cc: %.5f of windows moving\n", share);
  EXPECT_LE(share, 3e-3);
}

TEST(ResidualDetector, ASlowStartIsMotionEvenUnderAnIdlingEnginesNoise) {
  // Noise figures from a start rest an engine shook (0.1 m/s^2 per sample, 3x the imu300cc's): a start
  // at 0.12 m/s^2 raises the per-sample test T only by 0.12^2 / 0.1^2 / 6 of its 6 degrees of freedom
  // (~1.4 against a threshold 2 above its mean), so T alone calls most of these windows still; the
  // window mean (its sigma 0.1 / sqrt(31) = 0.018 m/s^2, 6.7 sigma away, chi2(6) threshold 22.5 = 4.7
  // sigma on one axis) calls nearly all of them motion.
  const double creep = movingShare(0.1, 0.0094, 0.12, 2000, 2);
  // And the same noise with no motion still passes: the mean test costs no stops.
  const double still = movingShare(0.1, 0.0094, 0.0, 20000, 3);
  std::printf("idle noise: a 0.12 m/s^2 start %.3f of windows moving, still %.5f\n", creep, still);
  EXPECT_GE(creep, 0.95);
  EXPECT_LE(still, 3e-3);
}

}  // namespace
}  // namespace sd
