// The pipeline's start-of-run rest: the noise figures it gives the filter, and the detector
// statistic they produce, must be the sensor's, whatever the filter is still learning meanwhile.

#include <gtest/gtest.h>

#include <cmath>

#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/pipeline.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/scenarios.hpp"
#include "core/sim/simulate.hpp"

using namespace sd;

namespace {
struct RestRun {
  double accel_sigma_m_s2 = 0.0;     // the filter's accelerometer white noise as a per-sample sigma
  double gyro_sigma_rad_s = 0.0;
  double mean_statistic = 0.0;       // residual detector statistic after the rest
};

// A still imu300cc started with a 0.5 deg roll/pitch error: while the rest is captured the filter
// first takes the tilt for an accelerometer bias and moves its estimate by ~g x 0.5 deg = 0.09 m/s^2.
RestRun runStill() {
  std::string error;
  sim::ScenarioOptions so;
  so.duration_s = 20.0;
  const auto scenario = sim::makeScenario("static", so, error);
  const auto model = sim::imuPreset("imu300cc");
  sim::Simulator simulator(*scenario, *model, 3);
  PipelineOptions po;
  po.initial = simulator.initialTruth().nav;
  po.initial.q_n_b =
      (quatFromRotationVector(Eigen::Vector3d(units::degToRad(0.5), units::degToRad(-0.5), 0.0)) * po.initial.q_n_b)
          .normalized();
  po.initial.C_n_b = po.initial.q_n_b.toRotationMatrix();
  po.aiding = AidingMode::Zupt;
  Pipeline pipeline(po);
  RestRun r;
  sim::SimSample s;
  double dt = 0.0;
  int n = 0;
  while (simulator.next(s)) {
    dt = s.imu.dt_s;
    for (const auto& o : pipeline.push(s.imu)) {
      if (o.nav.time_s <= po.initial.time_s + 2.0 * po.rest_capture_s) continue;
      r.mean_statistic += o.detection.statistic;
      ++n;
    }
  }
  r.mean_statistic /= std::max(n, 1);
  const ImuNoise& noise = pipeline.filter().noise();
  r.accel_sigma_m_s2 = noise.accel_white_m_s2_sqrt_hz.maxCoeff() / std::sqrt(dt);
  r.gyro_sigma_rad_s = noise.gyro_white_rad_s_sqrt_hz.maxCoeff() / std::sqrt(dt);
  return r;
}
}  // namespace

TEST(RestNoise, FiguresAreTheSensorsNotTheFiltersConvergence) {
  const RestRun r = runStill();
  std::printf("rest noise: accel %.4f m/s^2, gyro %.5f rad/s a sample; residual statistic mean %.2f\n",
              r.accel_sigma_m_s2, r.gyro_sigma_rad_s, r.mean_statistic);
  // The imu300cc's per-sample sigmas at 207 Hz: VRW 0.15 m/s/sqrt(h) -> 0.036 m/s^2, ARW 2.25
  // deg/sqrt(h) -> 0.0094 rad/s (core/sim/presets.cpp), plus quantisation (LSB/sqrt(12): 0.0026 m/s^2,
  // 8e-5 rad/s). A 5 s rest is ~1035 samples, so the sigma estimate scatters by 1/sqrt(2N) = 2.2 %;
  // 10 % is 4.5 of those. With the filter's converging estimates counted as noise it was 0.119.
  EXPECT_NEAR(r.accel_sigma_m_s2, 0.0361, 0.1 * 0.0361);
  EXPECT_NEAR(r.gyro_sigma_rad_s, 0.0094, 0.1 * 0.0094);
  // The residual statistic of a still sensor is chi2(6W)/W: mean 6 (it was 3 with the inflated noise,
  // which is what made the detector deaf to the start of a push). Its mean over 15 s of W = 31 windows
  // scatters far less than 0.5.
  EXPECT_NEAR(r.mean_statistic, 6.0, 0.75);
}
