// The foot profile's long rests: a foot still for longer than any stance is planted, at zero rate, so
// ZARU acts there (foot::kStanding_s) and the gyro bias is followed while the foot stands. ZUPT alone
// cannot see the vertical gyro bias, and a MEMS bias moves after the start rest has measured it (x-io's
// NGIMU: 0.1 deg/s in its first 13 s still). A start rest too short to be still may sway as a
// standing person does (StartRestSway::standingFoot).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/nav/earth.hpp"
#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/motion_profile.hpp"
#include "core/pipeline/pipeline.hpp"

using namespace sd;

namespace {
constexpr double kStep_rad_s = 0.02 * 3.14159265358979323846 / 180.0;  // the bias moves 0.02 deg/s
constexpr double kStepAt_s = 6.0;                                      // after the 5 s capture
constexpr double kDuration_s = 60.0;
constexpr double kLat_rad = 45.0 * 3.14159265358979323846 / 180.0;

// A shuffle: the standing foot turns about the vertical at 2 deg/s for 2 s, slow enough for the
// stance detector's rolling allowance (0.3 rad/s) to call it still.
constexpr double kShuffleFrom_s = 20.0, kShuffleTo_s = 22.0;
constexpr double kShuffle_rad_s = 2.0 * 3.14159265358979323846 / 180.0;

// A still foot, flat and facing north at 45 deg latitude (it turns with the earth), 100 Hz, gyro white noise
// 0.002 rad/s and accelerometer 0.01 m/s^2 per sample; its z gyro bias steps by kStep_rad_s at kStepAt_s.
std::vector<ImuSample> standing(bool shuffle = false) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d earth_b = earthRateNed(std::sin(kLat_rad), std::cos(kLat_rad));  // body = NED
  std::vector<ImuSample> v;
  for (int k = 1; k * 0.01 <= kDuration_s + 1e-9; ++k) {
    ImuSample s;
    s.time_s = k * 0.01;
    s.dt_s = 0.01;
    s.gyro_rad_s = earth_b + Eigen::Vector3d(0.002 * n(rng), 0.002 * n(rng), 0.002 * n(rng));
    if (s.time_s > kStepAt_s) s.gyro_rad_s.z() += kStep_rad_s;
    if (shuffle && s.time_s > kShuffleFrom_s && s.time_s <= kShuffleTo_s) s.gyro_rad_s.z() += kShuffle_rad_s;
    s.accel_m_s2 = Eigen::Vector3d(0.01 * n(rng), 0.01 * n(rng), -9.80 + 0.01 * n(rng));
    rateToIncrement(s);
    v.push_back(s);
  }
  return v;
}

struct Standing {
  double yaw_change_last_20_s_rad = 0.0;
  double yaw_change_over_shuffle_rad = 0.0;  // from 1 s before it to 1 s after
  double bias_z_error_rad_s = 0.0;           // estimated z bias less the true one, at the end
};

Standing stand(bool zaru, bool shuffle = false) {
  PipelineOptions o;
  o.initial.lat_rad = kLat_rad;
  o.aiding = AidingMode::Zupt;
  applyMotionProfile(MotionProfile::Foot, o);
  o.aiding_options.zaru = zaru;
  Pipeline p(o);
  std::vector<PipelineOutput> out;
  for (const auto& s : standing(shuffle))
    for (const auto& x : p.push(s)) out.push_back(x);
  for (const auto& x : p.finish()) out.push_back(x);
  double yaw_at_40 = 0.0, yaw_before = 0.0, yaw_after = 0.0;
  for (const auto& x : out) {
    const double yaw = eulerFromDcm(x.nav.C_n_b).yaw_rad;
    if (x.nav.time_s <= kDuration_s - 20.0) yaw_at_40 = yaw;
    if (x.nav.time_s <= kShuffleFrom_s - 1.0) yaw_before = yaw;
    if (x.nav.time_s <= kShuffleTo_s + 1.0) yaw_after = yaw;
  }
  Standing r;
  r.yaw_change_over_shuffle_rad = wrapPi(yaw_after - yaw_before);
  r.yaw_change_last_20_s_rad = wrapPi(eulerFromDcm(out.back().nav.C_n_b).yaw_rad - yaw_at_40);
  r.bias_z_error_rad_s = out.back().gyro_bias_rad_s.z() - kStep_rad_s;
  return r;
}
}  // namespace

TEST(FootRest, AStandingFootIsAtZeroRateAndItsBiasIsFollowed) {
  const Standing with = stand(true);
  const Standing without = stand(false);
  // Without ZARU only ZUPT's weak gyrocompassing (the earth rate's horizontal part, seen through the
  // tilt) touches the z bias: the heading keeps most of the full step's 0.4 deg in 20 s (noise:
  // 0.002 rad/s white over 20 s is 0.0005 deg).
  EXPECT_GT(units::radToDeg(without.yaw_change_last_20_s_rad), 0.2);
  EXPECT_GT(std::abs(without.bias_z_error_rad_s), 0.5 * kStep_rad_s);
  // With it, the estimate follows the step: its error and the heading's drift are a fraction of it
  // (the bias walk the filter allows sets how fast: sigma / sqrt(1800 s) per sqrt(s)).
  EXPECT_LT(std::abs(with.bias_z_error_rad_s), 0.25 * kStep_rad_s) << with.bias_z_error_rad_s;
  EXPECT_LT(std::abs(units::radToDeg(with.yaw_change_last_20_s_rad)), 0.1)
      << units::radToDeg(with.yaw_change_last_20_s_rad);
  std::printf(
      "z bias error at the end: %.3g (ZARU) / %.3g (none) rad/s; heading drift in the last 20 s: "
      "%.4f / %.4f deg\n",
      with.bias_z_error_rad_s, without.bias_z_error_rad_s, units::radToDeg(with.yaw_change_last_20_s_rad),
      units::radToDeg(without.yaw_change_last_20_s_rad));
}

TEST(FootRest, AFootShufflingInPlaceIsNotTakenForBias) {
  // The stance detector calls a slow turn on the spot still; ZARU's gate on the rate residual must
  // not: the heading follows the 4 deg turn (bias step drift over the 4 s window: 0.08 deg; noise
  // far less), and the bias estimate keeps to the step it had learned.
  const Standing r = stand(true, true);
  std::printf("shuffle of 4 deg: heading turned %.3f deg, z bias error at the end %.3g rad/s\n",
              units::radToDeg(r.yaw_change_over_shuffle_rad), r.bias_z_error_rad_s);
  EXPECT_NEAR(units::radToDeg(r.yaw_change_over_shuffle_rad), 4.0, 0.15);
  EXPECT_LT(std::abs(r.bias_z_error_rad_s), 0.25 * kStep_rad_s) << r.bias_z_error_rad_s;
}

TEST(FootRest, AStartThatSwaysIsLevelledNotRefused) {
  // 2.5 s standing whose shoe rolls by 1 deg between 1.0 and 1.5 s (a weight shift), then a step. A
  // cart's rest ends at the shift (0.75 s still: refused, the run needs the rest's noise figures);
  // the foot profile's, too short to be still, falls back to a standing person's sway and runs to
  // the step.
  std::vector<ImuSample> v = standing();
  v.resize(300);  // 3 s at 100 Hz
  const double roll_rad = units::degToRad(1.0);
  for (auto& s : v) {
    const double a = std::clamp((s.time_s - 1.0) / 0.5, 0.0, 1.0);
    s.accel_m_s2.y() += 9.80 * std::sin(a * roll_rad);
    if (a > 0.0 && a < 1.0) s.gyro_rad_s.x() += roll_rad / 0.5;
    if (s.time_s > 2.5) {
      s.gyro_rad_s.y() += 3.0;
      s.accel_m_s2.x() += 5.0;
    }
    rateToIncrement(s);
  }
  const auto rest = [&](MotionProfile profile) {
    PipelineOptions o;
    o.initial.lat_rad = kLat_rad;
    o.aiding = AidingMode::Zupt;
    applyMotionProfile(profile, o);
    Pipeline p(o);
    for (const auto& s : v) p.push(s);
    p.finish();
    return p.restReport();
  };
  const RestReport cart = rest(MotionProfile::Cart), foot = rest(MotionProfile::Foot);
  EXPECT_TRUE(cart.refused) << cart.still_s << " s still: " << cart.reason;
  EXPECT_FALSE(foot.refused) << foot.still_s << " s still: " << foot.reason;
  EXPECT_GT(foot.still_s, 2.0) << foot.reason;
  EXPECT_TRUE(foot.motion);
}
