#include "core/sim/simulate.hpp"

#include <cmath>

#include "core/sim/increments.hpp"

namespace sd::sim {

TruthSample truthAt(const Trajectory& trajectory, double t_s) {
  const TrajectoryPoint p = trajectory.at(t_s);
  TruthSample t;
  t.nav.time_s = t_s;
  t.nav.lat_rad = p.position.lat_rad;
  t.nav.lon_rad = p.position.lon_rad;
  t.nav.height_m = p.position.height_m;
  t.nav.vel_n_m_s = p.vel_n_m_s;
  t.nav.C_n_b = p.C_n_b;
  t.nav.q_n_b = Eigen::Quaterniond(p.C_n_b).normalized();
  t.stationary = p.stationary;
  t.zero_velocity = p.zero_velocity;
  return t;
}

Simulator::Simulator(const Scenario& scenario, const ImuErrorModel& errors, std::uint64_t seed,
                     const SimOptions& options)
    : scenario_(scenario), options_(options), errors_(errors, seed) {
  C_s_v_ = options_.C_s_b * dcmFromEuler(options_.mount).transpose();
  turned_ = !C_s_v_.isIdentity(0.0);
  if (scenario_.trajectory && options_.rate_hz > 0.0 && std::isfinite(options_.rate_hz)) {
    // The 1e-9 guards against duration * rate landing a rounding error below an integer.
    count_ =
        static_cast<std::uint64_t>(std::floor(scenario_.trajectory->duration_s() * options_.rate_hz + 1e-9));
  }
}

TruthSample Simulator::initialTruth() const {
  return scenario_.trajectory ? truthAt(*scenario_.trajectory, 0.0) : TruthSample{};
}

bool Simulator::next(SimSample& out) {
  if (k_ >= count_) return false;
  ++k_;
  const double t0 = static_cast<double>(k_ - 1) / options_.rate_hz;
  const double t1 = static_cast<double>(k_) / options_.rate_hz;
  const ExactIncrement inc = exactIncrement(*scenario_.trajectory, t0, t1, options_.gravity);
  out.imu = ImuSample{};
  out.imu.time_s = t1;
  out.imu.dt_s = t1 - t0;
  out.imu.dtheta_rad = inc.dtheta_rad;
  out.imu.dvel_m_s = inc.dvel_m_s;
  if (turned_) {
    // The unit's own axes; its errors (applied next) are its own too.
    out.imu.dtheta_rad = C_s_v_ * inc.dtheta_rad;
    out.imu.dvel_m_s = C_s_v_ * inc.dvel_m_s;
  }
  errors_.apply(out.imu);
  out.truth = truthAt(*scenario_.trajectory, t1);
  out.truth.gyro_bias_rad_s = errors_.gyroBias_rad_s();
  out.truth.accel_bias_m_s2 = errors_.accelBias_m_s2();
  return true;
}

std::vector<SimSample> simulate(const Scenario& scenario, const ImuErrorModel& errors, std::uint64_t seed,
                                const SimOptions& options) {
  Simulator sim(scenario, errors, seed, options);
  std::vector<SimSample> out(sim.sampleCount());
  for (auto& s : out) sim.next(s);
  return out;
}

}  // namespace sd::sim
