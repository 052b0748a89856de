#pragma once
// The still start of a run ("start rest"), checked instead of assumed. The run's first `max_s` seconds
// are the declared rest (--rest-capture-s); they are cut in blocks of `block_s`, and each new block is
// tested against the blocks before it, per axis: its variance (chi-square, with a floor on the ratio
// because a real sensor's block variance moves by 3-10 % from block to block) and its mean (a slow tilt
// or a turn moves the mean with little variance). The first block that fails ends the rest; the block
// before it is dropped too (a motion starts before it is detectable), so the still part is what the
// levelling, the noise figures and the detector thresholds see. A rest whose still part is shorter
// than `min_still_s` is refused by the callers that need it (see Pipeline::restReport()).
//
// Gravity's direction at the rest: forward-right-down reads f = (0, 0, -g) level. When the specific
// force points to +z the sensor is most likely z-up (most IMUs are); gravityAxesAdvice() names the
// --axes map that reads it as forward-right-down.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/nav/imu_sample.hpp"

namespace sd {

// What a rest may do and still be a rest for levelling and noise figures: a block mean must move by
// more than the floor, and the scatter is compared with the allowance added to the reference's.
struct StartRestSway {
  // A unit on a table or a parked cart (the default). x-io's walks' first 2 s, a person standing
  // still: rates up to 1 deg/s RMS with block means moving by 0.5-1 deg/s, specific force up to 0.1
  // m/s^2 RMS; a table is bumped. None of it moves the levelling by more than ~0.3 deg. 2 deg/s is
  // 0.5 deg of rotation over a block; 0.1 m/s^2 is 0.6 deg of tilt. A pick-up or a push (rates of
  // 10-100 deg/s, 0.5-5 m/s^2) is far beyond both.
  double accel_mean_floor_m_s2 = 0.1;
  double gyro_mean_floor_rad_s = 2.0 * 3.14159265358979323846 / 180.0;
  double accel_allowance_m_s2 = 0.1;
  double gyro_allowance_rad_s = 1.0 * 3.14159265358979323846 / 180.0;
  // A foot-mounted unit: a standing person shifts weight, and the shoe rolls 1-2 deg (x-io's short
  // walk from 13 s: 0.107 m/s^2 within 0.75 s). A foot pitches tens of degrees every stride, which
  // resolves a levelling error of this size within the first strides (PipelineOptions::
  // levelled_tilt_prior), and the standing ZARU refines the gyro bias. A step is still far beyond.
  // Only a fallback (StartRestOptions::fallback_sway): a longer rest with sway in it levelled worse
  // than the still part before it (the short walk from 12 / 12.5 s: 0.113 / 0.172 m against 0.103 /
  // 0.122 m), since the sway's rotation enters the gyro bias.
  static StartRestSway standingFoot() {
    constexpr double deg = 3.14159265358979323846 / 180.0;
    return {0.3, 4.0 * deg, 0.2, 2.0 * deg};
  }
};

struct StartRestOptions {
  double max_s = 5.0;               // the declared rest
  double block_s = 0.25;            // test unit (at least 8 samples)
  double min_still_s = 1.0;         // a shorter still part is refused where a rest is needed
  double false_alarm = 1e-4;        // per block and axis, variance and mean tests each
  // The variance tests never fire below this ratio (2x in RMS): real motion at the start (a pick-up, a
  // push) raises the scatter far more, a person standing still reaches 1.7x in RMS (x-io walks).
  double min_variance_ratio = 4.0;
  StartRestSway sway;
  // Where the still part under `sway` would be shorter than min_still_s: the motion this one allows
  // is taken too, from that block on (a standing foot), instead of refusing the rest.
  std::optional<StartRestSway> fallback_sway;
};

class StartRestCheck {
 public:
  StartRestCheck(const StartRestOptions& options, double start_time_s);
  // Feeds the next sample (rates or increments); true when the rest ended with it: motion was found or
  // the declared length was reached.
  bool add(const ImuSample& s);
  bool ended() const { return ended_; }
  bool motion() const { return motion_; }              // ended by motion, not by max_s
  std::size_t stillSamples() const { return still_samples_; }  // the still part: the first N samples
  double stillSeconds() const { return still_s_; }
  std::size_t samplesSeen() const { return seen_; }
  const std::string& reason() const { return reason_; }  // which axis moved at what time

 private:
  void closeBlock(double block_end_s);
  // The first axis of the block that moved against the blocks before it under `sway`, with the
  // reason; -1 when none did. var_down: the block is far quieter (the start itself moved).
  int moved(const StartRestSway& sway, bool& var_down, std::string& reason) const;
  void finish(bool motion, std::size_t blocks_kept);

  StartRestOptions options_;
  double start_s_;
  bool ended_ = false, motion_ = false;
  std::size_t seen_ = 0, still_samples_ = 0;
  double still_s_ = 0.0;
  std::string reason_;
  bool fallback_ = false;  // fallback_sway in force
  // Current block.
  std::size_t block_n_ = 0;
  double block_t0_s_ = 0.0;
  Eigen::Matrix<double, 6, 1> shift_, b_sum_, b_sq_;
  bool shift_set_ = false;
  // Accepted blocks: sample counts and end times, pooled within-block sum of squares and totals.
  std::vector<std::size_t> block_samples_;
  std::vector<double> block_end_s_;
  std::size_t ref_n_ = 0;
  Eigen::Matrix<double, 6, 1> ref_sum_, ref_ss_;
};

// Empty when f (the rest's mean specific force in the body frame) looks forward-right-down, i.e. its
// z component is not positive; otherwise one sentence naming the --axes SPEC that reads the sensor
// as forward-right-down (e.g. x,-y,-z for a z-up sensor).
std::string gravityAxesAdvice(const Eigen::Vector3d& mean_f_body_m_s2);

// Standard error of a rest's mean angular rate per axis [rad/s]: the larger of the white-noise figure
// (scatter / sqrt(N)) and the scatter of `block_s` block means over sqrt(blocks). A person standing
// still sways at ~1 Hz, which white-noise statistics do not see: in x-io's walks the two halves of the
// first 5 s differ by up to 0.074 deg/s, 17x the white figure; 0.5 s blocks give 4-10x it. Sway
// correlated over ~0.2 s (0.5 s) is still read 25 % (45 %) low: ten block means are few and correlated.
Eigen::Vector3d restMeanRateError(const std::vector<ImuSample>& rest, double block_s = 0.5);

}  // namespace sd
