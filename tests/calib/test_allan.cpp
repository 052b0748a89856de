#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>

#include "core/calib/allan.hpp"
#include "core/io/reader_factory.hpp"

using namespace sd;

namespace {
// Rate samples at `rate_hz`: white noise of density N (per-sample sigma N / sqrt(dt)) plus a rate random
// walk of density K (bias step K sqrt(dt) per sample), same on all six axes, fixed seed.
std::vector<ImuSample> noise(double hours, double rate_hz, double N, double K, unsigned seed) {
  const double dt = 1.0 / rate_hz;
  const auto n = static_cast<std::size_t>(hours * 3600.0 * rate_hz);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<ImuSample> v(n);
  Eigen::Matrix<double, 6, 1> bias = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Matrix<double, 6, 1> y;
    for (int i = 0; i < 6; ++i) {
      y(i) = bias(i) + N / std::sqrt(dt) * nd(rng);
      bias(i) += K * std::sqrt(dt) * nd(rng);
    }
    auto& s = v[k];
    s.dt_s = dt;
    s.time_s = static_cast<double>(k + 1) * dt;
    s.gyro_rad_s = y.head<3>();
    s.accel_m_s2 = y.tail<3>();
    rateToIncrement(s);
  }
  return v;
}
}  // namespace

TEST(Allan, WhiteNoiseSlopeIsMinusOneHalfAndNRecovered) {
  // 1 h of white noise at 20 Hz (72,000 samples): slope -1/2 +- 0.05 over 0.05 s .. 360 s.
  const double N = 1e-3;
  const auto v = noise(1.0, 20.0, N, 0.0, 42);
  std::string error;
  const auto r = allanDeviation(v, {}, error);
  ASSERT_TRUE(r) << error;
  EXPECT_TRUE(r->warning.empty());
  for (int axis = 0; axis < 6; ++axis) {
    EXPECT_NEAR(allanLogLogSlope(r->points, axis, 0.0, 360.0), -0.5, 0.05) << axis;
    std::printf("[ measured ] axis %d slope %.4f N %.4g\n", axis, allanLogLogSlope(r->points, axis, 0.0, 360.0),
                r->fit[static_cast<std::size_t>(axis)].N);
    EXPECT_NEAR(r->fit[static_cast<std::size_t>(axis)].N, N, 0.05 * N) << axis;
  }
}

TEST(Allan, WhiteNoisePlusRateRandomWalkThreeHours) {
  // 3 h at 10 Hz: N = 1e-3, K = 2e-5 (crossover sqrt(3) N / K = 87 s). Issue tolerance: N within
  // 10 %, K within 30 % (the longest clusters are few: the K estimate scatters by ~20 % at 3 h).
  // The full five-term fit recovers N; K is fitted with the terms present (N, K), because over 3 h a
  // bias-instability term can absorb part of the rate random walk (seen on one axis of six here).
  const double N = 1e-3, K = 2e-5;
  const auto v = noise(3.0, 10.0, N, K, 7);
  std::string error;
  const auto full = allanDeviation(v, {}, error);
  ASSERT_TRUE(full) << error;
  AllanOptions nk;
  nk.fit_terms = kAllanN | kAllanK;
  const auto r = allanDeviation(v, nk, error);
  ASSERT_TRUE(r) << error;
  for (int axis = 0; axis < 6; ++axis) {
    EXPECT_NEAR(full->fit[static_cast<std::size_t>(axis)].N, N, 0.10 * N) << axis;
    const auto& f = r->fit[static_cast<std::size_t>(axis)];
    EXPECT_NEAR(f.N, N, 0.10 * N) << axis;
    EXPECT_NEAR(f.K, K, 0.30 * K) << axis;
    EXPECT_EQ(f.B, 0.0);
    std::printf("[ measured ] axis %d: full fit N %.4g; N,K fit N %.4g K %.4g (truth 1e-3, 2e-5)\n", axis,
                full->fit[static_cast<std::size_t>(axis)].N, f.N, f.K);
  }
}

TEST(Allan, RefusesShortAndWarnsUnderTenMinutes) {
  std::string error;
  EXPECT_FALSE(allanDeviation(noise(0.001, 100.0, 1e-3, 0, 1), {}, error));  // 360 samples
  EXPECT_NE(error.find("needs at least 10000 samples, got 360"), std::string::npos) << error;
  const auto r = allanDeviation(noise(5.0 / 60.0, 100.0, 1e-3, 0, 1), {}, error);  // 5 min, 30,000
  ASSERT_TRUE(r);
  EXPECT_NE(r->warning.find("under 600 s"), std::string::npos) << r->warning;
}

namespace {
std::vector<ImuSample> uneven(double hours, double N, unsigned seed) {
  // White noise on a gravity-carrying accel axis, stamps stepping 10-12 ms with 2 % doubled steps (as
  // RepoIMU's Pendulum record). Each rate is its interval's mean, so the noise density is the same.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ImuSample> v;
  double t = 0.0;
  while (t < hours * 3600.0) {
    ImuSample s;
    s.dt_s = (u(rng) < 0.02 ? 0.02 : 0.010 + 0.002 * u(rng));
    t += s.dt_s;
    s.time_s = t;
    for (int i = 0; i < 3; ++i) {
      s.gyro_rad_s(i) = N / std::sqrt(s.dt_s) * nd(rng);
      s.accel_m_s2(i) = N / std::sqrt(s.dt_s) * nd(rng);
    }
    s.accel_m_s2.z() -= 9.81;
    rateToIncrement(s);
    v.push_back(s);
  }
  return v;
}
}  // namespace

TEST(Allan, UnevenStampsAreResampledWithAMessageOrRefused) {
  // 20 min of white noise N = 1e-3 on uneven stamps: the gravity axis must read the same N as the
  // others (without resampling its short-tau deviation is g x the interval jitter, ~300x too large).
  const double N = 1e-3;
  const auto v = uneven(1.0 / 3.0, N, 5);
  std::string error;
  const auto r = allanDeviation(v, {}, error);
  ASSERT_TRUE(r) << error;
  EXPECT_TRUE(r->resampled);
  EXPECT_NE(r->note.find("time stamps are uneven: intervals 0.01-0.02 s"), std::string::npos) << r->note;
  for (int axis = 0; axis < 6; ++axis) {
    const auto& f = r->fit[static_cast<std::size_t>(axis)];
    std::printf("[ measured ] uneven axis %d N %.4g (slope region %.3g-%.3g s, from slope %d), fit N %.4g\n", axis,
                f.N, f.n_tau_lo_s, f.n_tau_hi_s, f.n_from_slope ? 1 : 0, f.N_fit);
    EXPECT_TRUE(f.n_from_slope) << axis;
    EXPECT_NEAR(f.N, N, 0.10 * N) << axis;  // 10 %: the interpolation smooths the shortest taus slightly
  }
  AllanOptions refuse;
  refuse.resample_uneven = false;
  EXPECT_FALSE(allanDeviation(v, refuse, error));
  EXPECT_NE(error.find("assumes equal intervals"), std::string::npos) << error;
}

TEST(Allan, PendulumStaticSegmentWhenPresent) {
  // RepoIMU Pendulum_Test01a_Static_Segment_1 (../shared/data/real): stamps 0.010-0.08 s. The issue's
  // figure: a short-tau deviation 290x too large on the gravity axis (x here). Read as published.
  const char* env = std::getenv("STRAPDOWN_SHARED_DIR");
  const std::string path =
      std::string(env ? env : STRAPDOWN_SHARED_DIR) + "/data/real/Pendulum_Test01a_Static_Segment_1.csv";
  if (!std::ifstream(path)) GTEST_SKIP() << "no ../shared/data/real";
  std::string error;
  auto reader = openReader(path, ReaderOptions{}, error);
  ASSERT_TRUE(reader) << error;
  std::vector<ImuSample> v;
  ImuSample s;
  while (reader->next(s)) v.push_back(s);
  ASSERT_GT(v.size(), 16000u);
  const auto r = allanDeviation(v, {}, error);
  ASSERT_TRUE(r) << error;
  EXPECT_TRUE(r->resampled);
  EXPECT_FALSE(r->note.empty());
  // The same accelerometer noise on the three axes: the gravity axis within 3x of the others at the
  // shortest tau (before: 290x).
  const auto& p0 = r->points.front();
  const double other = std::max(p0.adev(4), p0.adev(5));
  std::printf("[ measured ] Pendulum tau %.4g s: accel adev x %.4g y %.4g z %.4g m/s^2 (x/max(y,z) %.2f)\n",
              p0.tau_s, p0.adev(3), p0.adev(4), p0.adev(5), p0.adev(3) / other);
  EXPECT_LT(p0.adev(3), 3.0 * other);
}
