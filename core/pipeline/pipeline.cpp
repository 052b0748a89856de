#include "core/pipeline/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/calib/alignment.hpp"
#include "core/nav/earth.hpp"
#include "core/nav/gravity.hpp"
#include "core/nav/rotation.hpp"

namespace sd {

namespace {
ImuNoise provisionalNoise(const PipelineOptions& o) { return o.noise.value_or(ImuNoise{}); }

double holdHeight(const PipelineOptions& o) {
  return std::isnan(o.strapdown.hold_height_m) ? o.initial.height_m : o.strapdown.hold_height_m;
}

double correlation(double cov, double sigma_a, double sigma_b) {
  return sigma_a > 0.0 && sigma_b > 0.0 ? std::clamp(cov / (sigma_a * sigma_b), -1.0, 1.0) : 0.0;
}

// The second opinion is a GLRT whatever detector the operator chose: its |w|^2 term sees a steady
// turn on the spot, which a variance test (and so a ZARU) would take for rest.
DetectorOptions secondOpinionOptions(DetectorOptions o) {
  o.kind = DetectorKind::Glrt;
  return o;
}

// The aiding mode decides which measurements the filter uses.
PipelineOptions normalized(PipelineOptions o) {
  o.aiding_options.nhc = o.aiding == AidingMode::ZuptNhc;
  // Only the NHC observes the mount.
  o.aiding_options.estimate_mount = o.aiding_options.estimate_mount && o.aiding_options.nhc;
  return o;
}

bool isAligned(const EulerAngles& e) { return e.roll_rad == 0.0 && e.pitch_rad == 0.0 && e.yaw_rad == 0.0; }

// The mechanization runs in the IMU's frame: its start attitude is C_n_b = C_n_v C_v_b.
NavState imuInitial(const PipelineOptions& o) {
  NavState nav = o.initial;
  if (isAligned(o.mount)) return nav;
  nav.q_n_b = (o.initial.q_n_b * quatFromEuler(o.mount)).normalized();
  nav.C_n_b = nav.q_n_b.toRotationMatrix();
  return nav;
}
}  // namespace

Pipeline::Pipeline(const PipelineOptions& options)
    : options_(normalized(options)),
      strapdown_(options_.strapdown, imuInitial(options_)),
      filter_(options_.aiding_options, provisionalNoise(options_), options_.initial_sigma, options_.initial.position(),
              holdHeight(options_)),
      residual_(options_.residual),
      gap_guard_(options_.gaps) {
  start_time_s_ = options_.initial.time_s;
  mounted_ = !isAligned(options_.mount) || options_.aiding_options.estimate_mount;
  filter_.setMount(dcmFromEuler(options_.mount));
  filter_.initMountPrior(options_.initial.C_n_b);
  rest_report_.declared_s = options_.rest_capture_s;
  rest_report_.needed = options_.level_from_rest || (options_.aiding != AidingMode::None && !options_.noise);
  const bool need_rest = options_.detector_from_rest || rest_report_.needed;
  const ImuNoise provisional = provisionalNoise(options_);
  filter_.setNoise(withDynamic(provisional), provisional.gyro_white_rad_s_sqrt_hz);
  if (need_rest) {
    StartRestOptions ro;
    ro.max_s = options_.rest_capture_s;
    ro.min_still_s = options_.min_rest_s;
    ro.fallback_sway = options_.rest_sway_fallback;
    // 20 blocks x 6 axes x 3 tests a run: a false cut of a truly still rest in ~1 run of 3000.
    ro.false_alarm = 1e-6;
    rest_check_.emplace(ro, start_time_s_);
  } else {
    rest_done_ = true;
    detector_.emplace(options_.detector);
    if (useResidual() && options_.statistical_second_opinion) second_opinion_.emplace(secondOpinionOptions(options_.detector));
  }
  if (options_.record_for_smoothing && options_.aiding != AidingMode::None) {
    smoother_.emplace();
  }
  if (options_.aiding != AidingMode::None) lookahead_s_ = std::max(0.0, options_.zupt_lookahead_s);
  out_.nav = vehicleNav(strapdown_.state());
  out_.gyro_bias_rad_s = options_.gyro_bias_rad_s;
  out_.accel_bias_m_s2 = options_.accel_bias_m_s2;
  if (options_.aiding != AidingMode::None) fillSigmas();
  if (smoother_) smoother_->add(filter_.lastRecord());
  initial_out_ = out_;
}

ImuNoise Pipeline::withDynamic(ImuNoise n) const {
  const double a = options_.dynamic_accel_white_m_s2_sqrt_hz, g = options_.dynamic_gyro_white_rad_s_sqrt_hz;
  n.accel_white_m_s2_sqrt_hz = (n.accel_white_m_s2_sqrt_hz.cwiseAbs2().array() + a * a).sqrt().matrix();
  n.gyro_white_rad_s_sqrt_hz = (n.gyro_white_rad_s_sqrt_hz.cwiseAbs2().array() + g * g).sqrt().matrix();
  return n;
}

void Pipeline::levelFromRest() {
  RestReport& r = rest_report_;
  Eigen::Vector3d sum_dv = Eigen::Vector3d::Zero();
  double sum_dt = 0.0;
  for (const auto& s : rest_) {
    sum_dv += s.dvel_m_s;
    sum_dt += s.dt_s;
  }
  if (!(sum_dt > 0.0)) return;
  r.mean_f_b_m_s2 = sum_dv / sum_dt;
  r.gravity_advice = gravityAxesAdvice(r.mean_f_b_m_s2);
  // Gravity's direction as the initial attitude expects it (f_b = C_b_n (0, 0, -g)) against the rest's.
  const Eigen::Vector3d expected = -options_.initial.C_n_b.transpose().col(2);
  r.tilt_vs_initial_rad = std::acos(std::clamp(expected.dot(r.mean_f_b_m_s2.normalized()), -1.0, 1.0));
  // Reported as the user reads attitudes: the vehicle's (with a mount); options_.initial is the IMU's.
  r.attitude = eulerFromDcm(vehicleNav(options_.initial).C_n_b);
  if (!options_.level_from_rest || rest_.size() < 2) return;
  AlignmentOptions ao;
  ao.lat_rad = options_.initial.lat_rad;
  ao.height_m = options_.initial.height_m;
  ao.user_yaw_rad = eulerFromDcm(options_.initial.C_n_b).yaw_rad;
  ao.gyrocompass = !options_.user_yaw;
  const AlignmentResult a = alignWindow(rest_, 0, rest_.size(), ao);
  r.levelled = a.level_ok;
  r.levelling = a.verdict;
  options_.initial.setAttitude(a.euler);
  // No sample has been processed yet (outputs are held during the rest): restart from the level state.
  NavState start = strapdown_.state();
  start.setAttitude(a.euler);
  strapdown_.setState(start);
  out_.nav = vehicleNav(strapdown_.state());
  initial_out_.nav = out_.nav;
  r.attitude = eulerFromDcm(out_.nav.C_n_b);
  if (a.level_ok && options_.aiding != AidingMode::None && options_.levelled_tilt_prior) {
    // The levelled tilt is as good as the accelerometer bias: tell the filter so (its noise part is
    // the mean's standard error). Without it the first turns split a tilt/bias error by their priors;
    // x-io's long walk climbed 0.21 m, 0.05 m with it (docs/validation.md). With the mount estimated
    // the IMU's tilt is still what levelling measured: the mount's pitch prior stays with the mount.
    // Not for a wheeled vehicle (PipelineOptions::levelled_tilt_prior).
    Eigen::Vector3d sq = Eigen::Vector3d::Zero();
    for (const auto& s : rest_) sq += (s.dvel_m_s / s.dt_s - r.mean_f_b_m_s2).cwiseAbs2();
    const double n = static_cast<double>(rest_.size());
    // The gravity of the filter's error model (its -[g x] phi), not the measured |f|: with the
    // measured one (an accelerometer scale error or z bias puts it 0.1-1 % off) the prior's
    // unobservable tilt/bias direction is not the dynamics' one, the ZUPTs at rest then "learn" the
    // split from noise, the tilt wanders 1-3 deg while still, and a turn after it shows the wrong
    // split as a 1 m/s^2 residual: a robot turning 180 deg on the spot never stopped again.
    const double g = normalGravity(std::sin(start.lat_rad), start.height_m, options_.strapdown.gravity);
    filter_.levelledTiltPrior(start.C_n_b, g, std::sqrt(sq.sum() / 3.0 / ((n - 1.0) * n)) / g);
    if (smoother_) smoother_->setStartCovariance(filter_.covariance());
  }
}

void Pipeline::finishRest() {
  rest_done_ = true;
  // Only the still part counts; the samples after it (at most two blocks) are motion.
  const std::size_t seen = rest_check_ ? rest_check_->samplesSeen() : rest_.size();
  const bool motion = rest_check_ && rest_check_->motion();
  const std::size_t still = motion ? std::min(rest_check_->stillSamples(), rest_.size()) : rest_.size();
  RestReport& rr = rest_report_;
  rr.ended = true;
  rr.motion = motion;
  rr.still_samples = still;
  rr.still_s = still > 0 ? rest_[still - 1].time_s - (rest_.front().time_s - rest_.front().dt_s) : 0.0;
  rr.reason = rest_check_ ? rest_check_->reason() : std::string();
  // Refused only when motion cut it short: an input that ends inside a still rest keeps what it has.
  rr.refused = rr.needed && motion && (rr.still_s < options_.min_rest_s - 1e-9 || still < 2);
  rest_.resize(still);
  levelFromRest();
  const bool zaru_at_stops = options_.aiding_options.zaru && options_.aiding_options.zaru_after_s <= 0.0;
  if (!zaru_at_stops && options_.aiding != AidingMode::None && rest_.size() >= 2) {
    // Without ZARU at every stop (a foot rolls in its stances) only the long rests tell the filter the
    // gyro bias, and ZUPT does not observe the vertical one at all: heading would drift with it. The rest's
    // mean rate, less the earth's rate at the levelled attitude, is taken as the bias.
    Eigen::Vector3d sum_dth = Eigen::Vector3d::Zero();
    double sum_dt = 0.0;
    for (const auto& s : rest_) {
      sum_dth += s.dtheta_rad;
      sum_dt += s.dt_s;
    }
    const Eigen::Vector3d w_ie_n = earthRateNed(std::sin(options_.initial.lat_rad), std::cos(options_.initial.lat_rad));
    const Eigen::Vector3d bias = sum_dth / sum_dt - strapdown_.state().C_n_b.transpose() * w_ie_n;
    // The rest has measured the bias to its mean's standard error (restMeanRateError: a standing
    // person's sway included); the filter is told so. Left at the 1 deg/s prior, the ZUPTs took the
    // swing's unmodelled errors (scale, g-sensitivity) for bias: on x-io's long walk the estimate moved
    // by 0.3-0.5 deg/s, while the raw end rest shows the bias unchanged to 0.02 deg/s, and heading ran
    // off with it (docs/validation.md).
    filter_.setGyroBiasSigma(restMeanRateError(rest_));
    if (smoother_) smoother_->setStartCovariance(filter_.covariance());
    options_.gyro_bias_rad_s += bias;
    for (auto& s : rest_) s.dtheta_rad -= bias * s.dt_s;
    out_.gyro_bias_rad_s = options_.gyro_bias_rad_s;
    initial_out_.gyro_bias_rad_s = options_.gyro_bias_rad_s;
  }
  const DetectorOptions det = options_.detector_from_rest ? optionsFromRest(rest_, options_.detector) : options_.detector;
  detector_.emplace(det);
  if (useResidual() && options_.statistical_second_opinion)
    second_opinion_.emplace(optionsFromRest(rest_, secondOpinionOptions(options_.detector)));
  // Prime the detectors' windows with the end of the rest so they have a verdict at once.
  const std::size_t w = static_cast<std::size_t>(std::max(det.window, det.seed_range + 1));
  for (std::size_t i = rest_.size() > w ? rest_.size() - w : 0; i < rest_.size(); ++i) {
    detector_->update(rest_[i]);
    if (second_opinion_) second_opinion_->update(rest_[i]);
  }
  if (!options_.noise && rest_.size() >= 2) {
    Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero(), var = mean;
    for (const auto& s : rest_) mean += sampleRates(s);
    mean /= static_cast<double>(rest_.size());
    for (const auto& s : rest_) var += (sampleRates(s) - mean).cwiseAbs2();
    var /= static_cast<double>(rest_.size() - 1);
    const double dt = (rest_.back().time_s - (rest_.front().time_s - rest_.front().dt_s)) / static_cast<double>(rest_.size());
    const ImuNoise measured = ImuNoise::fromSampleVariance(var.head<3>(), var.tail<3>(), dt);
    filter_.setNoise(withDynamic(measured), measured.gyro_white_rad_s_sqrt_hz);
  }
  rest_.clear();
  rest_.shrink_to_fit();
  // The held rest samples: still up to the cut, then what the detector says of the motion after it.
  std::size_t k = 0;
  moving_times_s_.clear();
  for (Pending& p : lookahead_) {
    if (k < seen) {
      p.stationary = k < still;
      if (k >= still && !useResidual()) p.detection = detector_->update(calibrated(p.raw, true));
    }
    if (!p.stationary) moving_times_s_.push_back(p.raw.time_s);
    ++k;
  }
}

void Pipeline::fillSigmas() {
  const ErrorCovariance& p = filter_.covariance();
  const PositionUncertainty u = positionUncertainty(posAttBlock(p), filter_.lastRecord().r_n_m);
  out_.sigma_pos_ned_m = u.sigma_ned_m;
  out_.corr_ne = correlation(u.cov_ne_m2, out_.sigma_pos_ned_m.x(), out_.sigma_pos_ned_m.y());
  out_.sigma_yaw_rad = std::sqrt(std::max(filter_.vehicleYawVariance(), 0.0));
}

NavState Pipeline::vehicleNav(const NavState& imu) const {
  NavState v = imu;
  if (!mounted_) return v;
  const Eigen::Matrix3d& c_v_b = filter_.mount();
  v.C_n_b = imu.C_n_b * c_v_b.transpose();
  v.q_n_b = Eigen::Quaterniond(v.C_n_b).normalized();
  return v;
}

MountEstimate Pipeline::mountEstimate() const {
  MountEstimate m;
  m.rpy = eulerFromDcm(filter_.mount());
  m.estimated = options_.aiding_options.estimate_mount;
  if (m.estimated) {
    const Eigen::Vector2d sigma = filter_.mountSigma_rad();
    m.sigma_pitch_rad = sigma(0);
    m.sigma_yaw_rad = sigma(1);
  }
  return m;
}

ImuSample Pipeline::calibrated(const ImuSample& raw, bool with_filter) const {
  ImuSample s = raw;
  s.dtheta_rad -= options_.gyro_bias_rad_s * s.dt_s;
  s.dvel_m_s -= options_.accel_bias_m_s2 * s.dt_s;
  if (with_filter) filter_.compensate(s);
  incrementToRate(s);
  return s;
}

Pipeline::Pending Pipeline::detect(const ImuSample& raw) {
  Pending p{raw, {}, false, 0.0, {}};
  if (!rest_done_) {
    // The rest's statistics from the fixed calibration only: the filter's estimates move while it
    // converges (a tilt error is taken for an accelerometer bias first), and that movement would count
    // as sensor noise (3x the imu300cc's accelerometer sigma with a 0.5 deg initial tilt error).
    // Its samples are held (see push) and marked when it ends.
    const ImuSample s = calibrated(raw, false);
    rest_.push_back(s);
    p.stationary = true;
    rest_ended_ = rest_check_->add(s);  // push() finishes the rest once this sample is held too
  } else if (useResidual()) {
    // Detection sees the sample corrected with the sensor errors known now.
    const ImuSample s = calibrated(raw, true);
    const EpochEarth& e = strapdown_.lastEarth();
    const NavState& nav = strapdown_.state();
    const ImuNoise& n = filter_.noise();
    p.detection = residual_.update(s, nav, e.gravity_m_s2, e.omega_ie_n,
                                   {filter_.stillAccelFilterCov(nav, e.gravity_m_s2),
                                    n.accel_white_m_s2_sqrt_hz.cwiseAbs2() / s.dt_s},
                                   {filter_.stillGyroFilterCov(), n.gyro_white_rad_s_sqrt_hz.cwiseAbs2() / s.dt_s});
    p.stationary = p.detection.stationary;
    if (second_opinion_) {
      // Fed with the fixed calibration only, like the rest its thresholds came from.
      const bool near_still = p.detection.statistic < options_.second_opinion_max_ratio * p.detection.threshold;
      const bool still = second_opinion_->update(calibrated(raw, false)).stationary && near_still;
      if (still && !second_still_) second_still_since_s_ = s.time_s;
      second_still_ = still;
      p.stationary = p.stationary || (still && s.time_s - second_still_since_s_ >= options_.second_opinion_hold_s);
    }
  } else {
    p.detection = detector_->update(calibrated(raw, true));
    p.stationary = p.detection.stationary;
  }
  return p;
}

void Pipeline::process(const Pending& p, bool zupt) {
  // 1. Calibration: the applied bias window, then the filter's running sensor estimates.
  const ImuSample s = calibrated(p.raw, true);
  // 2. Mechanization, first across any dropped samples (bridged: no outputs of their own).
  const bool aiding = options_.aiding != AidingMode::None;
  for (const ImuSample& b : p.bridge) {
    const ImuSample cb = calibrated(b, true);
    const NavState& within = strapdown_.step(cb);
    if (aiding) filter_.stepWithin(within, cb);
  }
  NavState nav = strapdown_.step(s);
  const EpochEarth& earth = strapdown_.lastEarth();
  // 3. Aiding (closed loop), once per covariance epoch.
  out_.aided = false;
  if (aiding && filter_.step(nav, earth, s, zupt)) {
    if (filter_.corrected()) {
      strapdown_.correct(nav);
      out_.aided = true;
    }
    fillSigmas();
    if (smoother_) smoother_->add(filter_.lastRecord());
  }
  out_.nav = mounted_ ? vehicleNav(strapdown_.state()) : strapdown_.state();
  out_.detection = p.detection;
  out_.stationary = p.stationary;
  out_.gap_before_s = p.gap_before_s;
  out_.zupt = zupt && options_.aiding != AidingMode::None;
  out_.gyro_bias_rad_s = options_.gyro_bias_rad_s + filter_.gyroBias_rad_s();
  out_.accel_bias_m_s2 = options_.accel_bias_m_s2 + filter_.accelBias_m_s2();
  ready_.push_back(out_);
}

void Pipeline::drain(bool all) {
  // Process every sample the look-ahead no longer needs: those more than lookahead_s_ older than the
  // newest (all of them at the end of input). Nothing while the start rest is still open: its samples
  // wait for its verdict (and the levelled attitude).
  if (!rest_done_ && !all) return;
  while (!lookahead_.empty() &&
         (all || lookahead_.back().raw.time_s - lookahead_.front().raw.time_s >= lookahead_s_)) {
    const Pending p = std::move(lookahead_.front());  // only its bridge moves: the time stays for the search
    if (!p.stationary) moving_times_s_.pop_front();
    // ZUPT only when this sample and the look-ahead after it are still: up to the first sample
    // lookahead_s_ later (everything held, when none is that late). Not the whole queue: a start rest
    // drains at once with the motion that ended it queued behind, and its still samples get ZUPT.
    bool zupt = p.stationary;
    if (zupt && !moving_times_s_.empty()) {
      const auto horizon = std::lower_bound(lookahead_.begin(), lookahead_.end(), p.raw.time_s + lookahead_s_,
                                            [](const Pending& q, double t) { return q.raw.time_s < t; });
      zupt = horizon != lookahead_.end() && moving_times_s_.front() > horizon->raw.time_s;
    }
    process(p, zupt);
    lookahead_.pop_front();
  }
}

const std::vector<PipelineOutput>& Pipeline::push(const ImuSample& raw) {
  ready_.clear();
  if (!(raw.dt_s > 0.0)) return ready_;
  admit(raw);  // gaps first: pipeline_gaps.cpp
  return ready_;
}

void Pipeline::pushOne(const GapCheck& c, double gap_before_s, bool still) {
  Pending p = detect(c.sample);
  p.gap_before_s = gap_before_s;
  p.bridge = c.bridge;
  if (!c.bridge.empty()) {
    ++bridged_holes_;
    bridged_samples_ += c.bridge.size();
  }
  if (still) p.stationary = true;  // a still window after a gap: ZUPT at once
  if (!p.stationary) moving_times_s_.push_back(p.raw.time_s);
  lookahead_.push_back(std::move(p));
  if (rest_ended_) {
    rest_ended_ = false;
    finishRest();
  }
  drain(false);
}

const std::vector<PipelineOutput>& Pipeline::finish() {
  ready_.clear();
  releaseHeld();
  if (!rest_done_) finishRest();  // the input ended inside the declared rest
  drain(true);
  // The last partial covariance epoch, so the smoother's records cover every output.
  if (options_.aiding != AidingMode::None && filter_.close() && smoother_) smoother_->add(filter_.lastRecord());
  return ready_;
}

bool Pipeline::smooth(std::vector<PipelineOutput>& outputs) const {
  // Across a gap each stretch is smoothed on its own (RtsSmoother::restart).
  if (!smoother_ || smoother_->outputs() != outputs.size()) return false;
  const std::vector<SmoothedEpoch> sm = smoother_->smooth();
  // Radii for the position correction: metre-scale carts, the start's radii are exact enough.
  EpochEarth earth;
  const double sl = std::sin(options_.initial.lat_rad);
  const EarthRadii r = earthRadii(sl);
  earth.meridian_radius_m = r.meridian_m;
  earth.prime_vertical_radius_m = r.prime_vertical_m;
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    applyCorrection(outputs[k].nav, sm[k].error, earth, filter_.origin());
    outputs[k].gyro_bias_rad_s += sm[k].error.segment<3>(es::kGyroBias);
    outputs[k].accel_bias_m_s2 += sm[k].error.segment<3>(es::kAccelBias);
    outputs[k].sigma_pos_ned_m = sm[k].position.sigma_ned_m;
    outputs[k].corr_ne = correlation(sm[k].position.cov_ne_m2, outputs[k].sigma_pos_ned_m.x(), outputs[k].sigma_pos_ned_m.y());
    outputs[k].sigma_yaw_rad = sm[k].sigma(8);
  }
  return true;
}

}  // namespace sd
