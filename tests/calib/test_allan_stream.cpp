// allanDeviation on passes (allan_stream.hpp) against the in-memory allanDeviation: the same bits
// where the ring holds the clusters, and within the estimator's own resolution where it strides.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/calib/allan.hpp"
#include "core/calib/allan_stream.hpp"
#include "core/sim/random.hpp"

using namespace sd;

namespace {
// A still unit at 100 Hz: white rate noise plus a random-walk bias, so that long clusters carry signal.
// jitter_s > 0 makes the intervals uneven (every one a different double: > 65,536 distinct values).
std::vector<ImuSample> restRecording(std::size_t n, double jitter_s, std::uint64_t seed) {
  std::vector<ImuSample> v(n);
  std::uint64_t state = seed;
  auto uniform = [&] { return static_cast<double>(sim::splitmix64(state++) >> 11) * 0x1.0p-53 - 0.5; };
  Eigen::Matrix<double, 6, 1> walk = Eigen::Matrix<double, 6, 1>::Zero();
  double t_prev = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    ImuSample& s = v[k];
    s.time_s = 0.01 * static_cast<double>(k + 1) + jitter_s * uniform();
    s.dt_s = s.time_s - t_prev;
    t_prev = s.time_s;
    for (int i = 0; i < 6; ++i) walk(i) += 1e-6 * uniform();
    s.gyro_rad_s = Eigen::Vector3d(1e-3 * uniform(), 1e-3 * uniform(), 1e-3 * uniform()) + walk.head<3>();
    s.accel_m_s2 = Eigen::Vector3d(1e-2 * uniform(), 1e-2 * uniform(), -9.8 + 1e-2 * uniform()) + walk.tail<3>();
    rateToIncrement(s);
  }
  return v;
}

void expectSameBits(const AllanResult& a, const AllanResult& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].m, b.points[i].m);
    EXPECT_EQ(a.points[i].terms, b.points[i].terms);
    EXPECT_EQ(a.points[i].tau_s, b.points[i].tau_s);
    for (int j = 0; j < 6; ++j) EXPECT_EQ(a.points[i].adev(j), b.points[i].adev(j)) << "m " << a.points[i].m;
  }
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_EQ(a.fit[j].N, b.fit[j].N);
    EXPECT_EQ(a.fit[j].B, b.fit[j].B);
    EXPECT_EQ(a.fit[j].K, b.fit[j].K);
  }
  EXPECT_EQ(a.note, b.note);
  EXPECT_EQ(a.warning, b.warning);
  EXPECT_EQ(a.dt_median_s, b.dt_median_s);
  EXPECT_EQ(a.uneven_fraction, b.uneven_fraction);
}
}  // namespace

TEST(AllanStream, SameBitsAsInMemoryOnEvenAndUnevenStamps) {
  for (const double jitter : {0.0, 2e-3}) {
    const auto v = restRecording(70000, jitter, 3);
    AllanOptions o;
    std::string e1, e2;
    const auto mem = allanDeviation(v, o, e1);
    const auto streamed = allanDeviation(passesOver(v), o, e2);
    ASSERT_TRUE(mem && streamed) << e1 << e2;
    EXPECT_EQ(mem->resampled, jitter > 0.0);
    expectSameBits(*mem, *streamed);
  }
}

TEST(AllanStream, RefusesAsInMemory) {
  const auto v = restRecording(9000, 0.0, 4);
  std::string e1, e2;
  EXPECT_FALSE(allanDeviation(v, {}, e1));
  EXPECT_FALSE(allanDeviation(passesOver(v), {}, e2));
  EXPECT_EQ(e1, e2);
  AllanOptions refuse;
  refuse.resample_uneven = false;
  const auto u = restRecording(20000, 2e-3, 5);
  EXPECT_FALSE(allanDeviation(u, refuse, e1));
  EXPECT_FALSE(allanDeviation(passesOver(u), refuse, e2));
  EXPECT_EQ(e1, e2);
}

// A ring of 8192 theta holds clusters up to m = 2048; longer ones go on a stride of 2 samples.
TEST(AllanStream, LongClustersOnAStrideAgreeWithTheFullSum) {
  const auto v = restRecording(40000, 0.0, 6);
  AllanOptions o;
  o.points_per_decade = 20;
  std::string e1, e2;
  const auto mem = allanDeviation(v, o, e1);
  const auto streamed = allanDeviation(passesOver(v), o, e2, 8192);
  ASSERT_TRUE(mem && streamed);
  ASSERT_EQ(mem->points.size(), streamed->points.size());
  std::size_t strided = 0;
  for (std::size_t i = 0; i < mem->points.size(); ++i) {
    const AllanPoint& a = mem->points[i];
    const AllanPoint& b = streamed->points[i];
    if (a.m <= 2048) {
      EXPECT_EQ(a.adev, b.adev) << "m " << a.m;
      continue;
    }
    ++strided;
    // m moves to a multiple of 2, by at most 1: sigma moves by at most (1 / m) times |slope| <= 1.
    EXPECT_EQ(b.m % 2, 0u);
    EXPECT_LE(std::abs(static_cast<double>(b.m) - static_cast<double>(a.m)), 1.0);
    // The m shift moves sigma by at most 1 / m (|d ln sigma / d ln m| <= 1 for every noise term).
    // Dropping every second overlapping term leaves half of the sum: the two halves differ by terms
    // dX * 2X (dX four increments, X about 2m), which for white noise puts the relative difference at
    // about 1.2 / sqrt(n m) sd; 5 sd of it on top.
    const double m = static_cast<double>(a.m);
    const double tol = 1.0 / m + 5.0 * 1.2 / std::sqrt(40000.0 * m);
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(b.adev(j) / a.adev(j), 1.0, tol) << "m " << a.m << " axis " << j;
  }
  EXPECT_GE(strided, 10u);  // 2048 .. 20000 at 20 a decade
}
