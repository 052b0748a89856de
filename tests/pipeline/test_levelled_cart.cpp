// A wheeled vehicle started without a given attitude (levelled from its rest, as `process` and the
// window do by default) through turns of half a circle on the spot, the manoeuvre of a small robot.
// The levelled tilt carries the accelerometer bias; a 180 deg turn doubles whatever part of it the
// filter has put in the wrong place. See PipelineOptions::levelled_tilt_prior.

#include <gtest/gtest.h>

#include <cstdio>

#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/motion_profile.hpp"
#include "core/pipeline/pipeline.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/scenarios.hpp"
#include "core/sim/simulate.hpp"
#include "core/sim/vibration.hpp"
#include "tests/sanitizer_scale.hpp"

using namespace sd;

namespace {
struct Result {
  double final_horizontal_m = 0.0;
  double tilt_wander_rad = 0.0;  // largest tilt change over the start rest after it was levelled
};

Result run(const std::string& scenario, int seed, bool levelled_tilt_prior) {
  std::string error;
  const auto sc = sim::makeScenario(scenario, {}, error);
  sim::Simulator simulator(*sc, *sim::imuPreset("imu300cc"), static_cast<std::uint64_t>(seed));
  PipelineOptions o;
  applyMotionProfile(MotionProfile::Cart, o);
  o.initial = simulator.initialTruth().nav;
  o.initial.setAttitude({});  // the user gives no attitude: levelled from the rest
  o.level_from_rest = true;
  o.aiding = AidingMode::Zupt;
  o.levelled_tilt_prior = levelled_tilt_prior;
  Pipeline pipeline(o);
  std::vector<PipelineOutput> out;
  std::vector<sim::TruthSample> truth;
  // The wheels shake while it moves, as in the cart's proofs (tests/aiding/zupt_harness.hpp): without
  // any vibration no IMU-only detector tells a steady cruise from a stop.
  const sim::Vibration vibration(sim::cartVibration(), static_cast<std::uint64_t>(seed));
  sim::SimSample s;
  while (simulator.next(s)) {
    vibration.apply(s.imu, s.truth.nav.vel_n_m_s.norm());
    truth.push_back(s.truth);
    for (const auto& x : pipeline.push(s.imu)) out.push_back(x);
  }
  for (const auto& x : pipeline.finish()) out.push_back(x);
  Result r;
  const Eigen::Vector3d d = nedFromGeodetic(out.back().nav.position(), truth.back().nav.position());
  r.final_horizontal_m = d.head<2>().norm();
  const Eigen::Matrix3d levelled = pipeline.initialOutput().nav.C_n_b;
  for (const auto& x : out) {
    if (x.nav.time_s > 9.0) break;  // the scenarios rest 10 s
    const Eigen::Vector3d down_then = levelled.transpose().col(2), down_now = x.nav.C_n_b.transpose().col(2);
    r.tilt_wander_rad = std::max(r.tilt_wander_rad, std::acos(std::min(1.0, down_then.dot(down_now))));
  }
  return r;
}
}  // namespace

TEST(LevelledCart, ARobotTurningHalfCirclesOnTheSpotKeepsFindingItsStops) {
  // Three 1.68 m legs at 0.28 m/s with a 180 deg turn on the spot between them (imu300cc: 20 mg and
  // 0.5 deg/s turn-on biases, 0.8 % z gyro scale error). The last leg is driven on the heading error
  // left after 1080 deg of turns, up to ~5 deg: 1.68 m x 5 deg = 0.15 m; the bound is twice that.
  // With the levelled tilt prior, seed 4 never stopped again after the first turn and ended 558 m off.
  const int seeds = test::sanitizerScaled(10, 5);
  double worst = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Result r = run("robot", seed, false);
    EXPECT_LT(r.final_horizontal_m, 0.3) << "seed " << seed;
    worst = std::max(worst, r.final_horizontal_m);
  }
  std::printf("robot, %d seeds, levelled start, ZUPT: worst final horizontal error %.3f m\n", seeds, worst);
}

TEST(LevelledCart, TheLevelledTiltStaysPutAtRest) {
  // Still, the tilt estimate may move by the gyro's random walk (2.25 deg/sqrt(h): 0.1 deg over the
  // 9 s) and the ZUPTs' small corrections; with the levelled prior it wandered 1-3 deg (seed 4: the
  // accelerometer bias of 48 mg put into tilt and back).
  for (int seed = 1; seed <= 4; ++seed) {
    const Result r = run("robot", seed, false);
    EXPECT_LT(units::radToDeg(r.tilt_wander_rad), 0.25) << "seed " << seed;
  }
}
