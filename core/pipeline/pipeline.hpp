#pragma once
// The one processing path used by live sessions, replay, the command line and the tests:
//   sample -> calibration (bias) -> stationary detection -> mechanization -> aiding -> output.
// Every tunable lives in PipelineOptions so a run records exactly how it was processed and can be
// re-processed with other options. Causal and deterministic: the same samples give bit-identical
// outputs whoever feeds them.
//
// Zero-velocity look-ahead: a detector sees a gentle start from rest only after the cart has moved a
// little, and a ZUPT in that moment teaches the filter a false tilt. So with aiding, a sample gets
// ZUPT/ZARU only when the detector also calls the next `zupt_lookahead_s` still, and outputs are
// published that much behind the newest sample: push() returns the outputs that became final (none
// while the look-ahead fills, then one per sample) and finish() flushes the rest at the end of input.
//
// Start-of-run rest: unless thresholds and noise figures are given, the run starts with the operator's
// still start (the seed's stationary bias window), at most `rest_capture_s` long. It is checked, not
// assumed (StartRestCheck, core/calib/start_rest.hpp): it ends at the first motion, and only its still
// part counts. Outputs are held until it has ended; then its still part counts as stationary, the
// detector thresholds and, when no noise figures were given, the filter's noise densities (per-axis
// variance at the sample rate) come from it, and with `level_from_rest` so do roll and pitch (and
// yaw by gyrocompassing when that is feasible and no yaw was given). restReport() says what happened;
// a still part shorter than `min_rest_s` where the run needs one (levelling, noise) is "refused" there.

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "core/aiding/error_state_filter.hpp"
#include "core/aiding/residual_detector.hpp"
#include "core/aiding/rts_smoother.hpp"
#include "core/calib/start_rest.hpp"
#include "core/calib/stationary_detector.hpp"
#include "core/nav/imu_sample.hpp"
#include "core/nav/nav_state.hpp"
#include "core/nav/strapdown.hpp"
#include "core/pipeline/gap_guard.hpp"

namespace sd {

enum class AidingMode { None, Zupt, ZuptNhc };

struct PipelineOptions {
  StrapdownOptions strapdown;
  NavState initial;  // time, position, velocity and attitude (the vehicle's, see mount) at the start

  // The IMU body frame's attitude on the vehicle (both FRD): C_v_b = dcmFromEuler(mount), vehicle <-
  // IMU. With a mount, `initial` and every output's attitude are the vehicle's, and the NHC acts in
  // the vehicle frame; mechanization, detection and the sensor errors stay in the IMU's own frame.
  // aiding_options.estimate_mount (zupt+nhc only) estimates its pitch and yaw from the drive, starting
  // from this value (mountEstimate()).
  EulerAngles mount;

  // Calibration applied to every sample before anything else (e.g. a captured bias window).
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();

  // With aiding, zero velocity is detected by the ResidualDetector (it sees smooth pushes and steady
  // turns); without aiding, or with residual_detector off, by the statistical detector `detector`.
  bool residual_detector = true;
  ResidualDetectorOptions residual;
  // The residual detector judges rest against the current attitude: once the tilt has gone wrong
  // (a long leg on a noisy gyro) a real stop looks like motion, gets no ZUPT, and the tilt never
  // recovers. A GLRT (Skog et al. 2010) needs no attitude, so with this on, a stop either detector
  // sees counts, guarded because a GLRT is blind to smooth pushes (a ZUPT in one teaches a false tilt):
  // the residual statistic must also be within `second_opinion_max_ratio` of its threshold (a stop
  // judged against a wrong tilt sits at 1-2x, a rolling cart at 10-1000x), and both must have held
  // for `second_opinion_hold_s`, longer than the slow creep at the ends of a push (without the joint
  // hold, a cart pushed without wheel vibration drifted 2 m vertically in 5 minutes). The filter's
  // ZUPT innovation gate still rejects a "stop" at speed.
  bool statistical_second_opinion = true;
  double second_opinion_hold_s = 1.0;
  double second_opinion_max_ratio = 3.0;
  DetectorOptions detector;
  bool detector_from_rest = true;  // derive the statistical detector's thresholds from the start-of-run rest
  double rest_capture_s = 5.0;     // the declared rest: its longest (its end is detected)
  double min_rest_s = 1.0;         // a shorter still part is refused where the run needs a rest
  // Where the still start is shorter than min_rest_s: the sway it may have (a standing foot's).
  std::optional<StartRestSway> rest_sway_fallback;
  // Attitude from the rest: roll and pitch by levelling; yaw by gyrocompassing when feasible unless
  // `user_yaw` (then, and when infeasible, the initial yaw is kept).
  bool level_from_rest = false;
  bool user_yaw = false;
  // After levelling, tell the filter that the levelled tilt and the accelerometer bias are one error
  // (ErrorStateFilter::levelledTiltPrior: the split is unobservable until the body turns or tilts,
  // with the bias prior's full range, 2.9 deg for 50 mg). Kept for a foot, which pitches tens of
  // degrees every stride and so resolves it within the first strides. Not for a wheeled vehicle:
  // level, it resolves the split only by turning, while its EKF, linearised about an attitude its
  // own corrections keep moving, "learns" the split from noise at the stops (the tilt wandered
  // 1-3 deg while still) and a turn of 180 deg then doubled the error into a ~1 m/s^2 residual that
  // no stop passed again (robot scenario, 1 of 10 seeds ended 560 m off; rectangle, 1 of 10 58 m).
  // With independent priors (InitialUncertainty) both are 10 of 10 (docs/aiding.md).
  bool levelled_tilt_prior = false;
  std::string profile_name = "cart";  // the motion profile that set the defaults (motion_profile.hpp)
  // Added in quadrature to the filter's white-noise densities (measured or given): errors the profile's
  // motion adds that the filter does not model (e.g. scale errors on a foot's swing).
  double dynamic_accel_white_m_s2_sqrt_hz = 0.0;
  double dynamic_gyro_white_rad_s_sqrt_hz = 0.0;

  AidingMode aiding = AidingMode::None;
  AidingOptions aiding_options;
  std::optional<ImuNoise> noise;  // none: from the start-of-run rest
  InitialUncertainty initial_sigma;
  bool record_for_smoothing = false;  // keep what the RTS smoother needs (~5 kB per covariance epoch)
  double zupt_lookahead_s = 0.5;      // with aiding only
  // Link gaps (lost packets, link loss, time jumps): never integrated as one step; the motion profile's
  // worst case bounds the uncertainty across them (core/pipeline/gap_guard.hpp, docs/live.md).
  GapOptions gaps;
};

// The mount in use: as given, or the filter's estimate so far with its 1-sigma (NaN when not estimated).
struct MountEstimate {
  EulerAngles rpy;  // the IMU's attitude on the vehicle
  bool estimated = false;
  double sigma_pitch_rad = std::nan("");
  double sigma_yaw_rad = std::nan("");
};

struct PipelineOutput {
  NavState nav;
  DetectorOutput detection;
  bool stationary = false;  // what the pipeline acted on (the rest window counts as stationary)
  bool aided = false;       // a measurement corrected this epoch
  bool zupt = false;        // zero-velocity updates were applied (stationary and the look-ahead agreed)
  Eigen::Vector3d sigma_pos_ned_m = Eigen::Vector3d::Constant(std::nan(""));  // NaN without aiding
  // Correlation coefficient of the north and east position errors: with the sigmas, the horizontal
  // error ellipse (a heading error moves position across the track, so N and E are far from independent).
  double corr_ne = std::nan("");
  double sigma_yaw_rad = std::nan("");
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();  // total bias removed (calibration + filter)
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
  // Time no sample covered just before this output's sample (a link gap); 0 when none. Plots break
  // their lines here, exports mark it.
  double gap_before_s = 0.0;
};

// What the start rest was, once it has ended.
struct RestReport {
  bool ended = false;
  double declared_s = 0.0;      // rest_capture_s
  double still_s = 0.0;         // the still part used
  std::size_t still_samples = 0;
  bool motion = false;          // ended by motion before declared_s
  bool needed = false;          // levelling or noise figures come from it
  bool refused = false;         // needed, and its still part is shorter than min_rest_s
  std::string reason;           // the motion that ended it
  Eigen::Vector3d mean_f_b_m_s2 = Eigen::Vector3d::Zero();  // body frame, after the calibration
  std::string gravity_advice;   // gravityAxesAdvice(): empty when gravity looks forward-right-down
  double tilt_vs_initial_rad = 0.0;  // angle between the measured and the initial attitude's gravity
  bool levelled = false;
  std::string levelling;        // the alignment verdict
  EulerAngles attitude;         // the start attitude after the rest
};

class Pipeline {
 public:
  explicit Pipeline(const PipelineOptions& options);

  // Feeds one sample; returns the outputs that became final with it, oldest first (valid until the
  // next call). Samples with dt_s <= 0 are ignored.
  const std::vector<PipelineOutput>& push(const ImuSample& sample);
  // End of input: processes what the look-ahead still holds.
  const std::vector<PipelineOutput>& finish();
  // The latest final output (the initial state before any).
  const PipelineOutput& current() const { return out_; }
  const PipelineOptions& options() const { return options_; }
  bool restCaptured() const { return rest_done_; }
  const RestReport& restReport() const { return rest_report_; }
  // The start state's output (current() before any sample), levelled once the rest has ended: what a
  // solution file's first row shows.
  const PipelineOutput& initialOutput() const { return initial_out_; }
  // The statistical detector in use (null before the rest has ended or with the residual detector alone).
  const StationaryDetector* detector() const { return detector_ ? &*detector_ : nullptr; }
  const ImuNoise& noise() const { return filter_.noise(); }
  const ErrorStateFilter& filter() const { return filter_; }
  MountEstimate mountEstimate() const;

  // RTS smoothing of a recorded run (needs record_for_smoothing): `outputs` holds every output of this
  // pipeline in order, the initial one first (current() right after construction). Corrects them in
  // place (position, velocity, attitude, sigmas). Returns false when nothing was recorded.
  bool smooth(std::vector<PipelineOutput>& outputs) const;
  // Gaps met so far (each left its mark on one output's gap_before_s).
  std::size_t gaps() const { return gap_count_; }
  // Dropped samples bridged so far (GapCheck::bridge), and the holes they were in.
  std::size_t bridgedSamples() const { return bridged_samples_; }
  std::size_t bridgedHoles() const { return bridged_holes_; }

 private:
  struct Pending {
    ImuSample raw;
    DetectorOutput detection;
    bool stationary = false;
    double gap_before_s = 0.0;
    std::vector<ImuSample> bridge;  // dropped samples bridged before `raw` (GapCheck::bridge): no outputs
  };
  // The applied calibration, and with `with_filter` the filter's running sensor estimates.
  ImuSample calibrated(const ImuSample& raw, bool with_filter) const;
  Pending detect(const ImuSample& raw);
  void process(const Pending& p, bool zupt);
  void drain(bool all);
  void finishRest();
  void levelFromRest();
  ImuNoise withDynamic(ImuNoise n) const;
  void fillSigmas();
  // Gaps (pipeline_gaps.cpp): admit() routes every sample; pushOne() is detection and the look-ahead.
  void admit(const ImuSample& raw);
  void pushOne(const GapCheck& c, double gap_before_s, bool still);
  void crossGap(const GapCheck& gap);
  void releaseHeld();
  // The IMU's navigation state as the vehicle's (attitude C_n_v = C_n_b C_b_v); a copy when aligned.
  NavState vehicleNav(const NavState& imu) const;

  PipelineOptions options_;
  Strapdown strapdown_;
  ErrorStateFilter filter_;
  bool mounted_ = false;  // a mount other than identity, or estimated
  bool useResidual() const { return options_.residual_detector && options_.aiding != AidingMode::None; }

  std::optional<StationaryDetector> detector_;
  std::optional<StationaryDetector> second_opinion_;
  bool second_still_ = false;
  double second_still_since_s_ = 0.0;
  ResidualDetector residual_;
  std::vector<ImuSample> rest_;
  std::optional<StartRestCheck> rest_check_;
  RestReport rest_report_;
  PipelineOutput initial_out_;
  bool rest_done_ = false;
  bool rest_ended_ = false;
  double start_time_s_ = 0.0;
  std::optional<RtsSmoother> smoother_;
  std::deque<Pending> lookahead_;
  double lookahead_s_ = 0.0;
  std::deque<double> moving_times_s_;  // times of the moving samples in lookahead_, oldest first
  std::vector<PipelineOutput> ready_;
  PipelineOutput out_;
  GapGuard gap_guard_;
  std::vector<GapCheck> held_;  // after a long gap, until still or moving is known
  double held_gap_s_ = 0.0;
  std::size_t gap_count_ = 0;
  std::size_t bridged_samples_ = 0, bridged_holes_ = 0;
};

}  // namespace sd
