// indexRange: the samples of a time window are those whose whole interval (time_s - dt_s, time_s]
// lies inside it, the rule a capture window's t0/t1 (first interval's start, last sample's time) uses,
// so a window read back selects exactly the samples that made it.
#include <gtest/gtest.h>

#include <vector>

#include "core/nav/imu_sample.hpp"

using namespace sd;

namespace {
std::vector<ImuSample> samplesAt207Hz(std::size_t n) {
  std::vector<ImuSample> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    v[k].dt_s = 1.0 / 207.0;
    v[k].time_s = 10.0 + static_cast<double>(k + 1) / 207.0;  // interval k is (10 + k/207, 10 + (k+1)/207]
  }
  return v;
}
}  // namespace

TEST(ImuSampleRange, IntervalsInsideTheWindow) {
  const auto v = samplesAt207Hz(1000);
  // Window from the start of interval 100 to the end of interval 299: exactly those 200 samples.
  const double t0 = v[100].time_s - v[100].dt_s, t1 = v[299].time_s;
  const auto [b, e] = indexRange(v, t0, t1);
  EXPECT_EQ(b, 100u);
  EXPECT_EQ(e, 300u);
  // A window starting mid-interval leaves that interval out; one ending mid-interval too.
  const auto [b2, e2] = indexRange(v, t0 + 0.5 / 207.0, t1 - 0.5 / 207.0);
  EXPECT_EQ(b2, 101u);
  EXPECT_EQ(e2, 299u);
}

TEST(ImuSampleRange, OutsideAndEmpty) {
  const auto v = samplesAt207Hz(10);
  EXPECT_EQ(indexRange(v, 0.0, 5.0), (std::pair<std::size_t, std::size_t>{0, 0}));
  EXPECT_EQ(indexRange(v, 20.0, 30.0), (std::pair<std::size_t, std::size_t>{10, 10}));
  EXPECT_EQ(indexRange(v, 0.0, 100.0), (std::pair<std::size_t, std::size_t>{0, 10}));
  const auto [b, e] = indexRange(v, 10.02, 10.01);  // reversed: empty
  EXPECT_EQ(b, e);
  EXPECT_EQ(indexRange(std::span<const ImuSample>{}, 0.0, 1.0), (std::pair<std::size_t, std::size_t>{0, 0}));
}
