#pragma once
// Runs a simulated scenario through the Pipeline and scores it against truth (shared by the aiding
// tests and the aiding benchmark).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/calib/chi_square.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/pipeline.hpp"
#include "core/sim/noise_figures.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/random.hpp"
#include "core/sim/scenarios.hpp"
#include "core/sim/simulate.hpp"
#include "core/sim/vibration.hpp"

namespace sd::test {

struct ZuptRun {
  double final_horizontal_m = 0.0;  // |solution - truth| horizontally at the end
  double max_horizontal_m = 0.0;
  double max_vertical_m = 0.0;
  double mean_horizontal_m = 0.0;   // mean over the run
  double mean_sigma_horizontal_m = 0.0;  // mean over the run of the horizontal 1-sigma
  double path_length_m = 0.0;       // travelled distance (truth)
  double final_sigma_horizontal_m = 0.0;
  double mean_nees_position = 0.0;  // mean over samples of the horizontal position NEES (2 dof)
  double final_yaw_error_deg = 0.0;
  std::size_t samples = 0;
  double false_stationary = 0.0;  // fraction of moving samples (truth) the pipeline called stationary
  double missed_stationary = 0.0; // fraction of still samples it called moving
  // Fraction of slowly rolling samples (truth speed 2-50 cm/s: the creeping ends of a push, where the
  // ZUPT gate cannot tell a stop from motion) that the pipeline gave a ZUPT.
  double creep_zupt = 0.0;
  double max_stop_yaw_drift_deg = 0.0;  // largest heading-error change across one truly still stretch
  double max_stop_yaw_growth_deg = 0.0;  // largest growth of |heading error| across one (corrections shrink it)
  // Per output sample (after the start-of-run rest): horizontal position NEES (2 dof) and yaw NEES (1 dof).
  std::vector<double> nees_horizontal, nees_yaw;
  // The same samples: time [s], horizontal error (N, E) [m], its covariance (nn, ee, ne) [m^2], truth yaw
  // [rad] and truth stationary flag (for per-leg diagnostics of the consistency).
  std::vector<double> time_s, truth_yaw_rad;
  std::vector<Eigen::Vector2d> err_ne_m;
  std::vector<Eigen::Vector3d> cov_ne_m2;
  std::vector<char> truth_still;
  ErrorCovariance final_P;  // the filter's covariance at the end of the run
  Eigen::Vector3d final_r_n_m = Eigen::Vector3d::Zero();  // and its position from the origin (dr = e_r + [r x] phi)
  double drawn_gyro_scale_z = 0.0;  // the Monte-Carlo z scale factor of the truth (monte_carlo only)
  MountEstimate mount;              // the pipeline's mount at the end (estimated with estimate_mount)
  Eigen::Matrix3d accel_misalignment = Eigen::Matrix3d::Zero();  // the simulated unit's (sensor axes)
};

struct ZuptConfig {
  std::string scenario = "seed_push";
  std::string imu = "imu300cc";
  std::uint64_t seed = 1;
  AidingMode aiding = AidingMode::Zupt;
  bool smooth = false;
  int laps = 5;  // the scenario default: ~5 minutes
  double duration_s = 60.0;
  bool preset_noise = false;  // noise figures from the preset instead of the start-of-run rest
  DetectorKind detector = DetectorKind::Glrt;
  bool vibration = true;  // the rolling cart shakes while it moves (core/sim/vibration.hpp)
  // Monte-Carlo truth for consistency checks: the filter's prior must describe how truth is drawn, so
  // per seed the initial attitude error is drawn from the filter's initial sigma, the gyro scale
  // factors and misalignments from its dK prior, and the bias priors come from the preset.
  bool monte_carlo = false;
  double covariance_interval_s = AidingOptions{}.covariance_interval_s;
  double zupt_sigma = AidingOptions{}.zupt_sigma_m_s;
  double zupt_onset_sigma = AidingOptions{}.zupt_onset_sigma_m_s;
  bool second_opinion = PipelineOptions{}.statistical_second_opinion;
  double second_opinion_hold_s = PipelineOptions{}.second_opinion_hold_s;
  std::optional<ImuNoise> noise_override;  // replaces the preset's or the rest's noise figures
  std::optional<double> nhc_sigma;
  std::optional<double> yaw_sigma_rad;
  std::function<void(sim::ImuErrorModel&)> edit_model;  // applied to the preset before the draws
  // How the simulated unit sits (issue 20 item 6) and what the pipeline is told about it: the unit's
  // attitude on the vehicle and its sensor frame; the sensor -> body map the harness applies before
  // the pipeline (what --axes does), and the mount the pipeline is given or estimates.
  EulerAngles sim_mount;
  Eigen::Matrix3d sim_C_s_b = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d axes_C_b_s = Eigen::Matrix3d::Identity();
  EulerAngles mount;
  bool estimate_mount = false;
};

// The Monte-Carlo draws of one seed (ZuptConfig::monte_carlo): the truth's gyro scale factors and
// misalignments, and the filter's initial errors, all from the filter's prior.
struct InitialError {
  Eigen::Vector3d phi_rad = Eigen::Vector3d::Zero();  // C_est = (I - [phi x]) C_true
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_m_s = Eigen::Vector3d::Zero();
};

inline InitialError drawMonteCarloTruth(std::uint64_t seed, double scale_sigma, const InitialUncertainty& sigma,
                                        sim::ImuErrorModel& model) {
  sim::NormalRng rng(seed, 0x6d63);  // a stream of its own
  for (int i = 0; i < 3; ++i) model.gyro.scale_factor(i) = scale_sigma * rng.next();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) model.gyro.misalignment(i, j) = i == j ? 0.0 : scale_sigma * rng.next();
  // The filter starts at C_est = (I - [phi x]) C_true with phi ~ N(0, diag(rp, rp, yaw)^2).
  InitialError e;
  e.phi_rad = Eigen::Vector3d(sigma.roll_pitch_rad * rng.next(), sigma.roll_pitch_rad * rng.next(),
                              sigma.yaw_rad * rng.next());
  for (int i = 0; i < 3; ++i) e.position_ned_m(i) = sigma.position_m * rng.next();
  for (int i = 0; i < 3; ++i) e.velocity_ned_m_s(i) = sigma.velocity_m_s * rng.next();
  return e;
}

// The filter's start: the truth's with the drawn errors.
inline NavState withInitialError(NavState nav, const InitialError& e) {
  nav.q_n_b = (quatFromRotationVector(-e.phi_rad) * nav.q_n_b).normalized();
  nav.C_n_b = nav.q_n_b.toRotationMatrix();
  const Geodetic p = geodeticFromNed(e.position_ned_m, nav.position());
  nav.lat_rad = p.lat_rad;
  nav.lon_rad = p.lon_rad;
  nav.height_m = p.height_m;
  nav.vel_n_m_s += e.velocity_ned_m_s;
  return nav;
}

// The start-of-run rest (5 s) is excluded from the consistency series: the filter is still learning
// its noise figures there.
constexpr double kRestSkip_s = 5.0;

inline double horizontal(const NavState& a, const NavState& b) {
  const Eigen::Vector3d d = nedFromGeodetic(a.position(), b.position());
  return std::hypot(d.x(), d.y());
}

inline ZuptRun runZupt(const ZuptConfig& c) {
  std::string error;
  sim::ScenarioOptions so;
  so.laps = c.laps;
  so.duration_s = c.duration_s;
  const auto scenario = sim::makeScenario(c.scenario, so, error);
  auto model = sim::imuPreset(c.imu);
  if (c.edit_model) c.edit_model(*model);
  PipelineOptions po;
  if (c.preset_noise) po.noise = sim::noiseFromModel(*model);
  if (c.noise_override) po.noise = c.noise_override;
  if (c.nhc_sigma) po.aiding_options.nhc_sigma_m_s = *c.nhc_sigma;
  InitialError initial_error;
  if (c.monte_carlo) {
    po.initial_sigma = sim::initialUncertaintyFromModel(*model);
    if (c.yaw_sigma_rad) po.initial_sigma.yaw_rad = *c.yaw_sigma_rad;
    const double scale_sigma = po.noise.value_or(ImuNoise{}).gyro_scale_misalignment;
    initial_error = drawMonteCarloTruth(c.seed, scale_sigma, po.initial_sigma, *model);
  }
  sim::SimOptions sim_options;
  sim_options.mount = c.sim_mount;
  sim_options.C_s_b = c.sim_C_s_b;
  sim::Simulator simulator(*scenario, *model, c.seed, sim_options);
  po.initial = withInitialError(simulator.initialTruth().nav, initial_error);
  po.aiding = c.aiding;
  po.aiding_options.covariance_interval_s = c.covariance_interval_s;
  po.aiding_options.zupt_sigma_m_s = c.zupt_sigma;
  po.aiding_options.zupt_onset_sigma_m_s = c.zupt_onset_sigma;
  po.record_for_smoothing = c.smooth;
  po.mount = c.mount;
  po.aiding_options.estimate_mount = c.estimate_mount;
  po.detector.kind = c.detector;
  po.statistical_second_opinion = c.second_opinion;
  po.second_opinion_hold_s = c.second_opinion_hold_s;
  Pipeline pipeline(po);

  std::vector<PipelineOutput> outputs;
  std::vector<sim::TruthSample> truths;
  const bool keep = true;
  if (keep) {
    outputs.reserve(simulator.sampleCount() + 1);
    truths.reserve(simulator.sampleCount() + 1);
    outputs.push_back(pipeline.current());
    truths.push_back(simulator.initialTruth());
  }
  const sim::Vibration vibration(c.vibration ? sim::cartVibration() : sim::VibrationOptions{}, c.seed);
  sim::SimSample s;
  while (simulator.next(s)) {
    vibration.apply(s.imu, s.truth.nav.vel_n_m_s.norm());
    if (!c.axes_C_b_s.isIdentity(0.0)) {
      s.imu.dtheta_rad = c.axes_C_b_s * s.imu.dtheta_rad;
      s.imu.dvel_m_s = c.axes_C_b_s * s.imu.dvel_m_s;
    }
    for (const auto& o : pipeline.push(s.imu)) outputs.push_back(o);
    truths.push_back(s.truth);
  }
  for (const auto& o : pipeline.finish()) outputs.push_back(o);
  if (c.smooth) pipeline.smooth(outputs);

  if (const char* dump = std::getenv("STRAPDOWN_ZUPT_DUMP")) {  // debugging aid: aligned trace as CSV
    std::FILE* f = std::fopen(dump, "w");
    for (std::size_t k = 0; k < outputs.size() && f; k += 4) {
      const auto& o = outputs[k];
      const auto& t = truths[k];
      const Eigen::Vector3d d = nedFromGeodetic(o.nav.position(), t.nav.position());
      const EulerAngles e = eulerFromDcm(o.nav.C_n_b), et = eulerFromDcm(t.nav.C_n_b);
      std::fprintf(f, "%.3f %.2f %d %d %d %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.4f %.4f %.4f %.4f %.4f %.4f %.4f\n", t.nav.time_s,
                   o.detection.statistic, o.stationary, o.zupt, t.stationary, d.x(), d.y(), t.nav.vel_n_m_s.x(),
                   t.nav.vel_n_m_s.y(), o.nav.vel_n_m_s.x(), o.nav.vel_n_m_s.y(),
                   units::radToDeg(wrapPi(e.roll_rad - et.roll_rad)), units::radToDeg(wrapPi(e.pitch_rad - et.pitch_rad)),
                   units::radToDeg(wrapPi(e.yaw_rad - et.yaw_rad)), units::radToDeg(o.gyro_bias_rad_s.y() - t.gyro_bias_rad_s.y()),
                   o.accel_bias_m_s2.x() - t.accel_bias_m_s2.x(), o.accel_bias_m_s2.y() - t.accel_bias_m_s2.y(), o.sigma_pos_ned_m.x(), o.sigma_pos_ned_m.y(), d.z());
    }
    if (f) std::fclose(f);
  }
  ZuptRun r;
  r.samples = outputs.size();
  r.final_P = pipeline.filter().covariance();
  r.final_r_n_m = pipeline.filter().lastRecord().r_n_m;
  r.drawn_gyro_scale_z = model->gyro.scale_factor(2);
  r.mount = pipeline.mountEstimate();
  r.accel_misalignment = model->accel.misalignment;
  double nees_sum = 0.0;
  double moving = 0, still = 0, creeping = 0;
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const double speed = truths[k].nav.vel_n_m_s.norm();
    if (speed > 0.02 && speed < 0.5) {
      creeping += 1;
      r.creep_zupt += outputs[k].zupt ? 1.0 : 0.0;
    }
    if (truths[k].stationary) {
      still += 1;
      r.missed_stationary += outputs[k].stationary ? 0.0 : 1.0;
    } else {
      moving += 1;
      r.false_stationary += outputs[k].stationary ? 1.0 : 0.0;
    }
    const Eigen::Vector3d d = nedFromGeodetic(outputs[k].nav.position(), truths[k].nav.position());
    const double h = std::hypot(d.x(), d.y());
    r.max_horizontal_m = std::max(r.max_horizontal_m, h);
    r.max_vertical_m = std::max(r.max_vertical_m, std::abs(d.z()));
    r.mean_horizontal_m += h / static_cast<double>(outputs.size());
    if (k > 0) r.path_length_m += horizontal(truths[k].nav, truths[k - 1].nav);
    const Eigen::Vector3d sg = outputs[k].sigma_pos_ned_m;
    if (std::isfinite(sg.x()) && sg.x() > 0 && sg.y() > 0) {
      // d^T P^-1 d with the 2x2 horizontal covariance (its correlation matters: see PipelineOutput).
      const double rho = std::isfinite(outputs[k].corr_ne) ? outputs[k].corr_ne : 0.0;
      const double zn = d.x() / sg.x(), ze = d.y() / sg.y();
      const double nees = (zn * zn - 2.0 * rho * zn * ze + ze * ze) / std::max(1.0 - rho * rho, 1e-9);
      nees_sum += nees;
      r.mean_sigma_horizontal_m += std::hypot(sg.x(), sg.y()) / static_cast<double>(outputs.size());
      const double yaw_err = wrapPi(eulerFromDcm(outputs[k].nav.C_n_b).yaw_rad - eulerFromDcm(truths[k].nav.C_n_b).yaw_rad);
      if (truths[k].nav.time_s - truths.front().nav.time_s > kRestSkip_s) {
        r.nees_horizontal.push_back(nees);
        r.nees_yaw.push_back(yaw_err * yaw_err / (outputs[k].sigma_yaw_rad * outputs[k].sigma_yaw_rad));
        r.time_s.push_back(truths[k].nav.time_s);
        r.truth_yaw_rad.push_back(eulerFromDcm(truths[k].nav.C_n_b).yaw_rad);
        r.err_ne_m.emplace_back(d.x(), d.y());
        r.cov_ne_m2.emplace_back(sg.x() * sg.x(), sg.y() * sg.y(), rho * sg.x() * sg.y());
        r.truth_still.push_back(truths[k].stationary ? 1 : 0);
      }
    }
  }
  // Heading drift during stops: the change of (solution yaw - truth yaw) from the start to the end of
  // every truly still stretch of at least 1 s.
  std::size_t stop_start = 0;
  bool in_stop = false;
  auto yawError = [&](std::size_t k) {
    return wrapPi(eulerFromDcm(outputs[k].nav.C_n_b).yaw_rad - eulerFromDcm(truths[k].nav.C_n_b).yaw_rad);
  };
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const bool at_rest = truths[k].stationary;
    if (at_rest && !in_stop) stop_start = k;
    if (!at_rest && in_stop && truths[k - 1].nav.time_s - truths[stop_start].nav.time_s >= 1.0) {
      const double drift = units::radToDeg(std::abs(wrapPi(yawError(k - 1) - yawError(stop_start))));
      r.max_stop_yaw_drift_deg = std::max(r.max_stop_yaw_drift_deg, drift);
      const double growth = units::radToDeg(std::abs(yawError(k - 1)) - std::abs(yawError(stop_start)));
      r.max_stop_yaw_growth_deg = std::max(r.max_stop_yaw_growth_deg, growth);
    }
    in_stop = at_rest;
  }
  const auto& last = outputs.back();
  const Eigen::Vector3d d = nedFromGeodetic(last.nav.position(), truths.back().nav.position());
  r.final_horizontal_m = std::hypot(d.x(), d.y());
  r.final_sigma_horizontal_m = std::hypot(last.sigma_pos_ned_m.x(), last.sigma_pos_ned_m.y());
  r.mean_nees_position = nees_sum / static_cast<double>(outputs.size());
  r.false_stationary /= std::max(moving, 1.0);
  r.missed_stationary /= std::max(still, 1.0);
  r.creep_zupt /= std::max(creeping, 1.0);
  const EulerAngles e = eulerFromDcm(last.nav.C_n_b), et = eulerFromDcm(truths.back().nav.C_n_b);
  r.final_yaw_error_deg = units::radToDeg(wrapPi(e.yaw_rad - et.yaw_rad));
  return r;
}

// Monte-Carlo consistency (Bar-Shalom, Li & Kirubarajan 2001, Sec. 5.4.2): at each time step the
// NEES averaged over M runs, times M, is chi-square with M * dof degrees of freedom when the filter is
// consistent, so the average lies in [chi2inv(0.025, M dof), chi2inv(0.975, M dof)] / M 95 % of the time.
struct Consistency {
  double lower = 0.0, upper = 0.0;  // the 95 % band of the average NEES
  double mean = 0.0;                // time mean of the average NEES (dof when consistent)
  double inside = 0.0;              // fraction of time steps whose average lies in the band
  double below = 0.0, above = 0.0;  // fractions below (conservative) and above (over-confident)
};

inline Consistency consistency(const std::vector<std::vector<double>>& runs, double dof) {
  Consistency c;
  if (runs.empty()) return c;
  const double m = static_cast<double>(runs.size());
  c.lower = chiSquareQuantile(0.025, m * dof) / m;
  c.upper = chiSquareQuantile(0.975, m * dof) / m;
  std::size_t n = runs.front().size();
  for (const auto& r : runs) n = std::min(n, r.size());
  for (std::size_t k = 0; k < n; ++k) {
    double a = 0.0;
    for (const auto& r : runs) a += r[k] / m;
    c.mean += a / static_cast<double>(n);
    c.inside += (a >= c.lower && a <= c.upper) ? 1.0 : 0.0;
    c.below += a < c.lower ? 1.0 : 0.0;
    c.above += a > c.upper ? 1.0 : 0.0;
  }
  c.inside /= static_cast<double>(std::max<std::size_t>(n, 1));
  c.below /= static_cast<double>(std::max<std::size_t>(n, 1));
  c.above /= static_cast<double>(std::max<std::size_t>(n, 1));
  return c;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(idx));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace sd::test
