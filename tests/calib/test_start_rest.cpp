// The start rest is checked, not assumed: its end is the first motion, its still part is what counts;
// gravity's direction names the --axes that reads a z-up sensor as forward-right-down.

#include <gtest/gtest.h>

#include <random>

#include "core/calib/start_rest.hpp"
#include "core/nav/axes_map.hpp"

namespace sd {
namespace {

// A still FRD unit at 100 Hz with white noise (gyro 0.005 rad/s, accel 0.01 m/s^2 a sample); from
// `turn_at_s` on it turns about z at `rate` rad/s and from `tilt_at_s` it tilts slowly (mean moves).
std::vector<ImuSample> record(double seconds, double turn_at_s, double rate, double tilt_at_s = 1e9) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<ImuSample> v;
  const double dt = 0.01;
  for (int k = 1; k * dt <= seconds + 1e-9; ++k) {
    ImuSample s;
    s.time_s = k * dt;
    s.dt_s = dt;
    s.gyro_rad_s = {0.005 * n(rng), 0.005 * n(rng), 0.005 * n(rng)};
    s.accel_m_s2 = {0.01 * n(rng), 0.01 * n(rng), -9.81 + 0.01 * n(rng)};
    if (s.time_s > turn_at_s) s.gyro_rad_s.z() += rate;
    if (s.time_s > tilt_at_s) s.accel_m_s2.x() += 0.5 * (s.time_s - tilt_at_s);  // ~3 deg/s of tilt
    rateToIncrement(s);
    v.push_back(s);
  }
  return v;
}

StartRestCheck run(const std::vector<ImuSample>& v, double max_s = 5.0) {
  StartRestOptions o;
  o.max_s = max_s;
  o.false_alarm = 1e-6;
  StartRestCheck c(o, 0.0);
  for (const auto& s : v)
    if (c.add(s)) break;
  return c;
}

TEST(StartRest, AStillStartRunsToItsDeclaredLength) {
  const auto c = run(record(10.0, 1e9, 0.0));
  ASSERT_TRUE(c.ended());
  EXPECT_FALSE(c.motion()) << c.reason();
  // Whole 0.25 s blocks up to 5 s (a partial last block is not tested and left out).
  EXPECT_GT(c.stillSeconds(), 4.74);
  EXPECT_LE(c.stillSeconds(), 5.0 + 1e-9);
  EXPECT_EQ(c.samplesSeen(), 500u);
}

TEST(StartRest, EndsAtTheFirstMotionAndDropsTheBlockBeforeIt) {
  // A turn at 2.2 s of 0.2 rad/s (11 deg/s), seen in its first block.
  const auto c = run(record(10.0, 2.2, 0.2));
  ASSERT_TRUE(c.ended());
  EXPECT_TRUE(c.motion());
  EXPECT_NE(c.reason().find("gyro z"), std::string::npos) << c.reason();
  // The block holding 2.2 s starts at 2.0 s; the one before it (1.75-2.0 s) is dropped too.
  EXPECT_NEAR(c.stillSeconds(), 1.75, 0.011) << c.reason();
  EXPECT_LT(c.samplesSeen(), 260u);  // ended inside the moving block's end, not at 5 s
}

TEST(StartRest, ASlowTiltIsMotionThoughItsVarianceIsSmall) {
  const auto c = run(record(10.0, 1e9, 0.0, 3.0));
  ASSERT_TRUE(c.ended());
  EXPECT_TRUE(c.motion());
  EXPECT_NE(c.reason().find("accel x mean"), std::string::npos) << c.reason();
  EXPECT_GT(c.stillSeconds(), 2.4);
  EXPECT_LT(c.stillSeconds(), 3.01);
}

TEST(StartRest, AMovingStartHasNoStillPart) {
  // Turning from 0 s, then still from 1 s: the still blocks are far quieter than the first one.
  auto v = record(10.0, 1e9, 0.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto& s : v)
    if (s.time_s <= 1.0) {
      s.gyro_rad_s.z() += 0.3 * n(rng);
      rateToIncrement(s);
    }
  const auto c = run(v);
  ASSERT_TRUE(c.ended());
  EXPECT_TRUE(c.motion());
  EXPECT_LT(c.stillSeconds(), 1.0) << c.reason();
}

TEST(StartRest, GravityAdviceNamesTheAxesThatReadItAsFrd) {
  EXPECT_EQ(gravityAxesAdvice({0.1, 0.2, -9.8}), "");
  EXPECT_EQ(gravityAxesAdvice({-4.8, 2.4, -8.2}), "") << "a tilted FRD unit is fine";
  const std::string z_up = gravityAxesAdvice({0.1, 0.2, 9.8});
  EXPECT_NE(z_up.find("--axes x,-y,-z"), std::string::npos) << z_up;
  EXPECT_NE(z_up.find("z-up"), std::string::npos) << z_up;
  // Whatever axis points up, the suggested map is a rotation that turns the rest's f to (0, 0, -g).
  for (const Eigen::Vector3d& f : {Eigen::Vector3d(9.8, 0.3, 0.5), Eigen::Vector3d(0.2, -9.8, 0.4),
                                  Eigen::Vector3d(-9.8, 0.1, 0.3), Eigen::Vector3d(0.0, 9.8, 0.2)}) {
    const std::string a = gravityAxesAdvice(f);
    const auto at = a.find("--axes ");
    ASSERT_NE(at, std::string::npos) << a;
    const std::string spec = a.substr(at + 7, a.find(' ', at + 7) - at - 7);
    std::string error;
    const auto c = parseAxesSpec(spec, error);
    ASSERT_TRUE(c) << spec << ": " << error;
    const Eigen::Vector3d fb = *c * f;
    EXPECT_LT(fb.z(), -0.95 * f.norm()) << spec;
  }
}

}  // namespace
}  // namespace sd
