// The start rest is checked, not assumed: its end is the first motion, its still part is what counts;
// gravity's direction names the --axes that reads a z-up sensor as forward-right-down.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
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

StartRestCheck run(const std::vector<ImuSample>& v, double max_s = 5.0,
                   const std::optional<StartRestSway>& fallback = std::nullopt) {
  StartRestOptions o;
  o.max_s = max_s;
  o.fallback_sway = fallback;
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

namespace {
// A person shifts weight: from `at_s` for 0.5 s the shoe rolls by 1 deg (accel y moves by 0.17
// m/s^2, gyro x reads 2 deg/s); with `step_s`, a step then (1 rad/s of pitch, 3 m/s^2 forward).
std::vector<ImuSample> weightShift(double at_s, double step_s = 1e9) {
  auto v = record(10.0, 1e9, 0.0);
  const double roll_rad = 1.0 * M_PI / 180.0;
  for (auto& s : v) {
    const double a = std::clamp((s.time_s - at_s) / 0.5, 0.0, 1.0);
    s.accel_m_s2.y() += 9.81 * std::sin(a * roll_rad);
    if (a > 0.0 && a < 1.0) s.gyro_rad_s.x() += roll_rad / 0.5;
    if (s.time_s > step_s) {
      s.gyro_rad_s.y() += 1.0;
      s.accel_m_s2.x() += 3.0;
    }
    rateToIncrement(s);
  }
  return v;
}
}  // namespace

TEST(StartRest, AStandingFootSwaysWhenItsStillPartIsTooShort) {
  // The shift at 0.75 s ends a table's rest under 1 s (refused by a run that needs 1 s). A standing
  // foot's falls back to the sway it may have, and runs to its declared length, or to a step at 3 s.
  const auto table = run(weightShift(0.75));
  EXPECT_TRUE(table.motion());
  EXPECT_LT(table.stillSeconds(), 0.99) << table.reason();
  const auto foot = run(weightShift(0.75), 5.0, StartRestSway::standingFoot());
  EXPECT_FALSE(foot.motion()) << foot.reason();
  EXPECT_GT(foot.stillSeconds(), 4.74);
  const auto step = run(weightShift(0.75, 3.0), 5.0, StartRestSway::standingFoot());
  EXPECT_TRUE(step.motion());
  EXPECT_NEAR(step.stillSeconds(), 2.75, 0.011) << step.reason();
  // A shift after 2 s leaves 1.75 s still: that still part is taken, the sway is not.
  const auto later = run(weightShift(2.0), 5.0, StartRestSway::standingFoot());
  EXPECT_TRUE(later.motion());
  EXPECT_GE(later.stillSeconds(), 1.74) << later.reason();
  EXPECT_LE(later.stillSeconds(), 2.01) << later.reason();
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


// The bias the rest measures is only as good as its mean: with a standing person's low-frequency sway
// (Gauss-Markov, 0.2 s correlation, as large as the white noise) the white-noise figure is 4x
// optimistic; the block-mean figure reads the spread of the mean over many rests to within 25 %.
TEST(StartRest, MeanRateErrorSeesLowFrequencySway) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  const double dt = 0.01, sigma = 0.005, tau = 0.2, a = std::exp(-dt / tau);
  auto rest = [&](bool sway) {
    std::vector<ImuSample> v;
    double m = sigma * n(rng);
    for (int k = 1; k <= 500; ++k) {  // 5 s
      ImuSample s;
      s.time_s = k * dt;
      s.dt_s = dt;
      m = a * m + std::sqrt(1.0 - a * a) * sigma * n(rng);
      s.gyro_rad_s = {sigma * n(rng) + (sway ? m : 0.0), sigma * n(rng), sigma * n(rng)};
      s.accel_m_s2 = {0.0, 0.0, -9.81};
      rateToIncrement(s);
      v.push_back(s);
    }
    return v;
  };
  // White noise alone: between the white figure sigma / sqrt(N) and the chi2(9) 99.9 % quantile of
  // the ten block means' scatter above it (sqrt(27.88 / 9) = 1.76).
  const double white = sigma / std::sqrt(500.0);
  const Eigen::Vector3d e_white = restMeanRateError(rest(false));
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(e_white(i), 0.85 * white);  // the sample sigma of 500 samples is within 10 %
    EXPECT_LT(e_white(i), 1.76 * white * 1.1);
  }
  // Sway on x: compare with the spread of the mean itself over 300 rests.
  std::vector<double> means, errors, whites;
  for (int r = 0; r < 300; ++r) {
    const auto v = rest(true);
    double sum = 0.0, sq = 0.0;
    for (const auto& s : v) sum += s.gyro_rad_s.x();
    const double mean = sum / 500.0;
    for (const auto& s : v) sq += (s.gyro_rad_s.x() - mean) * (s.gyro_rad_s.x() - mean);
    means.push_back(mean);
    whites.push_back(std::sqrt(sq / 499.0 / 500.0));
    errors.push_back(restMeanRateError(v).x());
  }
  double ss = 0.0;
  for (double m : means) ss += m * m;  // the true mean is 0
  const double spread = std::sqrt(ss / 300.0);
  std::sort(errors.begin(), errors.end());
  std::sort(whites.begin(), whites.end());
  EXPECT_LT(whites[150], 0.35 * spread) << "the white figure should be optimistic here";
  EXPECT_GT(errors[150], 0.6 * spread);  // 0.75 measured: ten block means, themselves correlated
  EXPECT_LT(errors[150], 1.3 * spread);
}

}  // namespace
}  // namespace sd
