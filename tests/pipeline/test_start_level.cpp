// Starting right: without a given attitude the pipeline levels from the start rest; a start rest
// that moves is cut to its still part, or refused where the run needs it; outputs wait for it.

#include <gtest/gtest.h>

#include <random>

#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/motion_profile.hpp"
#include "core/pipeline/pipeline.hpp"

using namespace sd;

namespace {
// A still unit at roll 10 deg, pitch -5 deg, 100 Hz, white noise; from `move_at_s` on it turns about
// its z at 0.2 rad/s (a rotation: the specific force stays gravity's).
std::vector<ImuSample> tilted(double seconds, double move_at_s) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Matrix3d C_n_b = dcmFromEuler({units::degToRad(10.0), units::degToRad(-5.0), 0.0});
  const Eigen::Vector3d f_b = C_n_b.transpose() * Eigen::Vector3d(0, 0, -9.80);
  std::vector<ImuSample> v;
  for (int k = 1; k * 0.01 <= seconds + 1e-9; ++k) {
    ImuSample s;
    s.time_s = k * 0.01;
    s.dt_s = 0.01;
    s.gyro_rad_s = {0.002 * n(rng), 0.002 * n(rng), 0.002 * n(rng)};
    s.accel_m_s2 = f_b + Eigen::Vector3d(0.01 * n(rng), 0.01 * n(rng), 0.01 * n(rng));
    if (s.time_s > move_at_s) s.gyro_rad_s.z() += 0.2;
    rateToIncrement(s);
    v.push_back(s);
  }
  return v;
}

PipelineOptions options(bool level) {
  PipelineOptions o;
  o.initial.lat_rad = units::degToRad(45.0);
  o.level_from_rest = level;
  o.aiding = AidingMode::Zupt;
  return o;
}

struct LevelRun {
  std::vector<PipelineOutput> out;
  RestReport rest;
  std::size_t before_rest_end = 0;  // outputs returned before the rest had ended
};

LevelRun run(const std::vector<ImuSample>& v, const PipelineOptions& o) {
  Pipeline p(o);
  LevelRun r;
  for (const auto& s : v) {
    const auto& ready = p.push(s);
    if (!p.restReport().ended) r.before_rest_end += ready.size();
    r.out.insert(r.out.end(), ready.begin(), ready.end());
  }
  for (const auto& x : p.finish()) r.out.push_back(x);
  r.rest = p.restReport();
  r.out.insert(r.out.begin(), p.initialOutput());
  return r;
}
}  // namespace

TEST(StartLevel, LevelsRollAndPitchFromTheRest) {
  const LevelRun r = run(tilted(8.0, 1e9), options(true));
  ASSERT_TRUE(r.rest.ended);
  EXPECT_TRUE(r.rest.levelled) << r.rest.levelling;
  EXPECT_FALSE(r.rest.motion);
  EXPECT_EQ(r.before_rest_end, 0u) << "outputs wait for the rest's verdict";
  EXPECT_EQ(r.out.size(), 801u);
  // Levelling error: accel noise 0.01 m/s^2 over ~500 samples -> 2e-5 rad; 0.01 deg is plenty.
  const EulerAngles e0 = eulerFromDcm(r.out.front().nav.C_n_b);
  EXPECT_NEAR(units::radToDeg(e0.roll_rad), 10.0, 0.01);
  EXPECT_NEAR(units::radToDeg(e0.pitch_rad), -5.0, 0.01);
  EXPECT_NEAR(units::radToDeg(r.rest.attitude.roll_rad), 10.0, 0.01);
  // Still throughout: ZUPT keeps it at the start (pure levelling error alone would give mm).
  const Eigen::Vector3d d = nedFromGeodetic(r.out.back().nav.position(), r.out.front().nav.position());
  EXPECT_LT(d.norm(), 0.01);
  EXPECT_TRUE(r.rest.gravity_advice.empty()) << r.rest.gravity_advice;
}

TEST(StartLevel, WithoutLevellingATiltedStartIsSaid) {
  const LevelRun r = run(tilted(6.0, 1e9), options(false));
  EXPECT_FALSE(r.rest.levelled);
  EXPECT_NEAR(units::radToDeg(r.rest.tilt_vs_initial_rad), 11.2, 0.2);  // 10 deg roll and 5 deg pitch
}

TEST(StartLevel, AMovingRestIsCutToItsStillPart) {
  const LevelRun r = run(tilted(8.0, 2.2), options(true));
  ASSERT_TRUE(r.rest.ended);
  EXPECT_TRUE(r.rest.motion);
  EXPECT_FALSE(r.rest.refused);
  EXPECT_NEAR(r.rest.still_s, 1.75, 0.011) << r.rest.reason;
  // The turn is not a stop: no output after 2.3 s is stationary.
  for (const auto& o : r.out)
    if (o.nav.time_s > 2.3 && o.nav.time_s < 7.9) {
      ASSERT_FALSE(o.zupt) << o.nav.time_s;
    }
  EXPECT_NEAR(units::radToDeg(eulerFromDcm(r.out.front().nav.C_n_b).roll_rad), 10.0, 0.02);
}

TEST(StartLevel, TheStillPartOfACutRestIsAStop) {
  // The rest's samples are held until its verdict, then drained at once with the motion that ended it
  // queued behind. The look-ahead must reach only lookahead_s ahead of each: the still part is a stop
  // (ZUPT) up to the look-ahead before the cut. Before, none of it was, and a 13 s real start rest
  // ran off at 0.4 m/s (x-io short walk, --rest-capture-s 20).
  for (const MotionProfile profile : {MotionProfile::Cart, MotionProfile::Foot}) {
    PipelineOptions o = options(true);
    applyMotionProfile(profile, o);
    o.rest_capture_s = 6.0;
    const LevelRun r = run(tilted(8.0, 2.2), o);
    ASSERT_TRUE(r.rest.motion) << toString(profile);
    std::size_t stops = 0;
    for (const auto& out : r.out)
      if (out.nav.time_s > 0.0 && out.nav.time_s < r.rest.still_s - o.zupt_lookahead_s) {
        ASSERT_TRUE(out.zupt) << toString(profile) << " at " << out.nav.time_s;
        ++stops;
        // A stop holds the velocity at the ZUPT noise: mm/s, where 1.5 s free would reach cm/s.
        ASSERT_LT(out.nav.vel_n_m_s.norm(), 0.005) << toString(profile) << " at " << out.nav.time_s;
      }
    EXPECT_GT(stops, 100u) << toString(profile);
  }
}

TEST(StartLevel, ARestTooShortIsRefusedWhereNeeded) {
  const LevelRun r = run(tilted(4.0, 0.6), options(true));
  ASSERT_TRUE(r.rest.ended);
  EXPECT_TRUE(r.rest.needed);
  EXPECT_TRUE(r.rest.refused) << r.rest.still_s;
  // An input that ends inside a still rest is not refused: it keeps what it has.
  const LevelRun short_still = run(tilted(0.5, 1e9), options(true));
  EXPECT_FALSE(short_still.rest.refused);
  EXPECT_FALSE(short_still.rest.motion);
  // Not needed (attitude and noise given): cut, not refused.
  PipelineOptions o = options(false);
  o.noise = ImuNoise{};
  const LevelRun q = run(tilted(4.0, 0.6), o);
  EXPECT_FALSE(q.rest.needed);
  EXPECT_FALSE(q.rest.refused);
  EXPECT_TRUE(q.rest.motion);
}

TEST(StartLevel, AZUpSensorReadAsFrdIsNamed) {
  auto v = tilted(6.0, 1e9);
  for (auto& s : v) {
    s.accel_m_s2 = Eigen::Vector3d(1, -1, -1).cwiseProduct(s.accel_m_s2);
    s.gyro_rad_s = Eigen::Vector3d(1, -1, -1).cwiseProduct(s.gyro_rad_s);
    rateToIncrement(s);
  }
  const LevelRun r = run(v, options(true));
  EXPECT_NE(r.rest.gravity_advice.find("--axes x,-y,-z"), std::string::npos) << r.rest.gravity_advice;
}
