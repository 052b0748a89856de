// The mount in the pipeline: with an ideal unit turned on the vehicle (and reporting in a z-up sensor
// frame, mapped back by the axes rotation), the solution's attitude is the vehicle's, exactly.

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
struct Worst {
  double attitude_rad = 0.0;  // largest rotation between solution and truth
  double position_m = 0.0;
};

// The mixed scenario (pushes, arcs, a ramp, tilts, a pitch loop) with an ideal unit mounted `sim_mount`
// on the cart and reporting in `C_s_b`.
sim::Simulator mixedIdeal(const EulerAngles& sim_mount, const Eigen::Matrix3d& C_s_b) {
  std::string error;
  sim::SimOptions so;
  so.mount = sim_mount;
  so.C_s_b = C_s_b;
  return sim::Simulator(*sim::makeScenario("mixed", {}, error), *sim::imuPreset("ideal"), 1, so);
}

// Started at the truth (the vehicle's attitude), told the mount `told`, pure INS.
PipelineOptions fromTruth(const sim::Simulator& simulator, const EulerAngles& told) {
  PipelineOptions po;
  po.initial = simulator.initialTruth().nav;
  po.mount = told;
  po.detector_from_rest = false;
  return po;
}

Worst run(const EulerAngles& sim_mount, const Eigen::Matrix3d& C_s_b, const EulerAngles& told) {
  sim::Simulator simulator = mixedIdeal(sim_mount, C_s_b);
  Pipeline pipeline(fromTruth(simulator, told));
  Worst w;
  sim::SimSample s;
  std::vector<sim::TruthSample> truth;
  auto score = [&](const PipelineOutput& o, const sim::TruthSample& t) {
    w.attitude_rad = std::max(w.attitude_rad, rotationVectorFromDcm(o.nav.C_n_b * t.nav.C_n_b.transpose()).norm());
    w.position_m = std::max(w.position_m, nedFromGeodetic(o.nav.position(), t.nav.position()).norm());
  };
  score(pipeline.current(), simulator.initialTruth());
  std::size_t k = 0;
  while (simulator.next(s)) {
    s.imu.dtheta_rad = C_s_b.transpose() * s.imu.dtheta_rad;  // the axes map, sensor -> body
    s.imu.dvel_m_s = C_s_b.transpose() * s.imu.dvel_m_s;
    truth.push_back(s.truth);
    for (const auto& o : pipeline.push(s.imu)) score(o, truth[k++]);
  }
  for (const auto& o : pipeline.finish()) score(o, truth[k++]);
  return w;
}
}  // namespace

TEST(PipelineMount, AttitudeOutIsTheVehiclesExactly) {
  const EulerAngles mount{units::degToRad(10.0), units::degToRad(2.0), units::degToRad(5.0)};
  const Worst aligned = run({}, Eigen::Matrix3d::Identity(), {});
  const Worst mounted = run(mount, sim::zUpSensorFromBody(), mount);
  std::printf("ideal unit, mixed scenario, pure INS: worst attitude %.2e / %.2e rad, position %.2e / %.2e m "
              "(aligned / mounted 10,2,5 on a z-up sensor)\n",
              aligned.attitude_rad, mounted.attitude_rad, aligned.position_m, mounted.position_m);
  // The mount is a constant rotation applied exactly on both sides: what is left is the engine's own
  // error on this trajectory (and double rounding), the same as the aligned unit's.
  EXPECT_LT(mounted.attitude_rad, aligned.attitude_rad + 1e-9);
  EXPECT_LT(mounted.position_m, aligned.position_m + 1e-4);
  // Told nothing, the solution is the IMU's attitude, off by the mount's 11 deg.
  const Worst untold = run(mount, Eigen::Matrix3d::Identity(), {});
  EXPECT_GT(untold.attitude_rad, units::degToRad(10.0));
}

TEST(PipelineMount, TheLevelledStartIsSaidAsTheVehicles) {
  // Levelling measures the IMU's tilt; with a mount the first output and the rest report must say
  // the vehicle's, as every later output does. Before, both said the IMU's: roll -163.9 deg on a
  // z-up shoe sensor mounted 180,0,0, whose vehicle roll was 16.1 (x-io short walk).
  const EulerAngles mount{units::degToRad(180.0), units::degToRad(2.0), units::degToRad(5.0)};
  sim::Simulator simulator = mixedIdeal(mount, Eigen::Matrix3d::Identity());
  PipelineOptions po = fromTruth(simulator, mount);
  po.level_from_rest = true;
  Pipeline pipeline(po);
  sim::SimSample s;
  std::vector<PipelineOutput> out;
  while (simulator.next(s))
    for (const auto& o : pipeline.push(s.imu)) out.push_back(o);
  for (const auto& o : pipeline.finish()) out.push_back(o);
  ASSERT_TRUE(pipeline.restReport().levelled) << pipeline.restReport().levelling;
  const EulerAngles truth = eulerFromDcm(simulator.initialTruth().nav.C_n_b);
  const EulerAngles first = eulerFromDcm(pipeline.initialOutput().nav.C_n_b);
  const EulerAngles said = pipeline.restReport().attitude;
  // An ideal unit levels to the truth's tilt (0.01 deg covers the earth-rate and integration terms).
  EXPECT_NEAR(units::radToDeg(wrapPi(first.roll_rad - truth.roll_rad)), 0.0, 0.01);
  EXPECT_NEAR(units::radToDeg(first.pitch_rad - truth.pitch_rad), 0.0, 0.01);
  EXPECT_NEAR(wrapPi(said.roll_rad - first.roll_rad), 0.0, 1e-9);
  EXPECT_NEAR(said.pitch_rad - first.pitch_rad, 0.0, 1e-9);
  // And the next output continues from it: no 180 deg step after the first row.
  ASSERT_FALSE(out.empty());
  EXPECT_LT(
      rotationVectorFromDcm(out.front().nav.C_n_b * pipeline.initialOutput().nav.C_n_b.transpose()).norm(),
      units::degToRad(0.1));
}
