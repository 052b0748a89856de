#pragma once
// The simulator: a scenario's exact increments through an error model, with truth at every sample.
//
// Sample k = 1..N lies at time k / rate_hz and covers ((k-1)/rate_hz, k/rate_hz]; N = floor(duration *
// rate). initialTruth() is the state at t = 0, the state to start an engine from. Streaming (next())
// for long runs or files; simulate() collects a whole run for tests.

#include <cstdint>
#include <vector>

#include "core/nav/gravity.hpp"
#include "core/nav/imu_sample.hpp"
#include "core/nav/nav_state.hpp"
#include "core/nav/rotation.hpp"
#include "core/sim/error_model.hpp"
#include "core/sim/scenarios.hpp"

namespace sd::sim {

struct TruthSample {
  NavState nav;                // time, position, NED velocity, attitude (q_n_b and C_n_b)
  bool stationary = false;     // no translation and no rotation relative to the earth
  bool zero_velocity = false;  // no translation (turning on the spot counts)
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();  // total additive bias in this sample
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
};

struct SimSample {
  ImuSample imu;
  TruthSample truth;
};

struct SimOptions {
  double rate_hz = 207.0;
  GravityModel gravity = GravityModel::Wgs84Somigliana;  // the model the specific force is built with
  // How the IMU sits: the trajectory (and the truth) is the vehicle's. The IMU body frame has the
  // attitude `mount` on the vehicle (C_v_b, both FRD), and the unit reports in its own sensor frame,
  // sensor <- body `C_s_b`: identity for a forward-right-down unit, diag(1, -1, -1) for a z-up one
  // (a level unit then reads +g on z). A constant rotation of exact increments is exact.
  EulerAngles mount;
  Eigen::Matrix3d C_s_b = Eigen::Matrix3d::Identity();
};

// The sensor frame of most modern units: x forward, y left, z up (180 deg about x from FRD).
inline Eigen::Matrix3d zUpSensorFromBody() { return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal(); }

class Simulator {
 public:
  Simulator(const Scenario& scenario, const ImuErrorModel& errors, std::uint64_t seed,
            const SimOptions& options = {});

  TruthSample initialTruth() const;
  std::uint64_t sampleCount() const { return count_; }
  // The next sample; false after the last one.
  bool next(SimSample& out);
  const ImuErrorProcess& errors() const { return errors_; }

 private:
  Scenario scenario_;
  SimOptions options_;
  ImuErrorProcess errors_;
  std::uint64_t count_ = 0;
  std::uint64_t k_ = 0;
  Eigen::Matrix3d C_s_v_ = Eigen::Matrix3d::Identity();  // sensor <- vehicle
  bool turned_ = false;                                  // C_s_v_ is not the identity
};

// Truth of a trajectory point as the engine's state type.
TruthSample truthAt(const Trajectory& trajectory, double t_s);

std::vector<SimSample> simulate(const Scenario& scenario, const ImuErrorModel& errors, std::uint64_t seed,
                                const SimOptions& options = {});

}  // namespace sd::sim
