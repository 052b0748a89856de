#pragma once
// Link gaps: lost packets, a link loss (unplug, replug), a jump in a file's time stamps. Nothing was
// measured across one, so it must never be integrated as one increment (an 18 s interval multiplies
// one sample's noise and bias by 18 s: pitch -17 deg, 94 m off for a still unit). The pipeline instead
//   1. takes the sample after the gap over its own, typical interval (its rates are still valid);
//   2. coasts the solution across the missing time and grows the uncertainty by what the body can do
//      in that time (MotionBounds, a stated worst case per motion profile);
//   3. after a gap long enough for any speed to be reached, calls the velocity unknown, holds the next
//      `still_window_s` of samples and, when they show a still body, re-levels and applies ZUPTs at
//      once (the samples are then processed as stationary).
// This file holds the pure parts (finding gaps, the still test, the covariance operations); the calls
// into the Pipeline's state are in pipeline_gaps.cpp.

#include <optional>
#include <span>
#include <vector>

#include "core/aiding/error_state_filter.hpp"
#include "core/aiding/imu_noise.hpp"
#include "core/nav/imu_sample.hpp"

namespace sd {

// What a body may do while nobody watches. Each bound is taken as a 1-sigma (a uniform spread over
// +-bound has sigma bound / sqrt(3): the figures are conservative).
struct MotionBounds {
  double speed_m_s = 2.0;            // horizontal speed
  double vertical_speed_m_s = 0.2;   // up or down
  double accel_m_s2 = 2.0;           // how fast the velocity can change
  double turn_rate_rad_s = 1.5708;   // heading rate (90 deg/s)
  double tilt_rad = 0.0873;          // largest roll/pitch change over any gap (5 deg)

  // A hand-pushed test cart on a floor (the default): brisk walking pace, ramps only, a quarter turn
  // a second, the floor's slope within 5 deg.
  static MotionBounds cart() { return {}; }
  // A foot-mounted unit: running pace, stairs, a full turn a second, any tilt.
  static MotionBounds foot() { return {5.0, 1.0, 20.0, 6.2832, 1.5708}; }
};

struct GapOptions {
  MotionBounds bounds = MotionBounds::cart();
  // An interval without the gap flag longer than this many typical intervals is a gap too (a jump in a
  // file's time stamps); a flagged sample is a gap once its interval exceeds 1.5 typical intervals.
  double jump_factor = 3.0;
  // A few dropped samples are no link gap: shorter than this, an interval of more than 1.5 typical
  // ones is bridged when rates are known on both sides and the clock is the device's
  // (GapCheck::bridge), which costs less than restarting the detectors and the look-ahead (a
  // foot-mounted log drops 1-6 samples at 400 Hz about once a step). Otherwise it is integrated over
  // its whole interval.
  double min_gap_s = 0.05;
  double still_window_s = 0.5;     // samples held after a long gap to decide still or moving
  double still_false_alarm = 1e-3; // probability that a still body's window is called moving
};

// A gap found in front of a sample.
struct GapCheck {
  ImuSample sample;         // the sample, over its typical interval when a gap or a bridge precedes it
  double missing_s = 0.0;   // time not covered by any sample (0: no gap)
  bool gap() const { return missing_s > 0.0; }
  // Dropped samples shorter than a gap (an interval of m >= 2 typical ones, rates known on both
  // sides, device time): m - 1 samples interpolated linearly between the neighbours, each over
  // interval / m, in order; the sample itself then covers the last share. Holding one rate over the
  // whole interval instead errs by the rate's change over the hole, ~2 mrad a hole on a foot's
  // 10 rad/s swing at 400 Hz: x-io's short walk drops 241 samples in 163 holes and closed 19 mm
  // worse (docs/validation.md). A line is the best guess whether a row is an instantaneous sample or
  // an interval's mean. Host time stamps (kHostTime) jitter by arrival: nothing is bridged there.
  std::vector<ImuSample> bridge;
};

class GapGuard {
 public:
  explicit GapGuard(const GapOptions& options) : options_(options) {}
  const GapOptions& options() const { return options_; }

  // Classifies a sample (dt_s > 0) and, after a gap, trims it to the typical interval: with rates,
  // increments = rate x interval; increments only, scaled to the interval when they cover the whole
  // gap, kept when they cover one period (whichever makes the specific force nearer 1 g). After
  // dropped samples, bridges them (GapCheck::bridge); increments only are kept whole (an integrating
  // logger's increments cover the interval).
  GapCheck check(const ImuSample& s);
  double typicalInterval_s() const { return typical_dt_s_; }

  // True when a gap of `missing_s` leaves the velocity unknown: long enough to reach any speed.
  bool velocityUnknown(double missing_s) const {
    return options_.bounds.accel_m_s2 * missing_s >= options_.bounds.speed_m_s;
  }

 private:
  // Fills c.bridge across the samples dropped since `before` and trims c.sample to its share.
  void bridge(GapCheck& c, const ImuSample& before) const;

  GapOptions options_;
  double typical_dt_s_ = 0.0;  // running typical interval of the samples without a gap
  std::optional<ImuSample> last_;  // the previous sample as returned, for bridging
};

// GLRT-type still test (Skog et al. 2010) with known noise: over the window
//   S = sum_k sum_i (f_ki - g u_i)^2 / var_f_i + w_ki^2 / var_w_i,  u the mean specific force's direction,
// is chi-square with 6n - 2 degrees of freedom for a still body; still when S is below its
// (1 - false_alarm) quantile. Samples calibrated (biases removed); the variances are the per-sample
// white noise plus `gyro_bias_var` (what the filter does not know of the gyro bias).
bool stillWindow(std::span<const ImuSample> calibrated, const ImuNoise& noise, const Eigen::Vector3d& gyro_bias_var,
                 double gravity_m_s2, double false_alarm);

// Roll and pitch from the mean specific force of a still window, yaw kept.
void relevel(NavState& nav, std::span<const ImuSample> calibrated);

// The covariance across a gap of `missing_s`. `r_n_m` the position from the filter's origin and `v_n`
// the velocity before the gap. With `velocity_unknown`, velocity is reset (no correlations, the speed
// bounds as sigmas) and the position grows by speed x gap; otherwise the position is coasted (its error
// grows by the velocity error x gap) and grows by accel x gap^2 / 2, the velocity by accel x gap.
// Heading grows by turn rate x gap (the total held below the sigma of a uniform heading), roll and
// pitch by min(turn rate x gap, tilt); an attitude change during the gap moves no past position, so it
// enters with the e_r = dr - [r x] phi compensation. The sensor states random-walk as usual.
ErrorCovariance covarianceAcrossGap(const ErrorCovariance& P, double missing_s, const MotionBounds& bounds,
                                    const ImuNoise& noise, const Eigen::Vector3d& r_n_m, const Eigen::Vector3d& v_n,
                                    bool velocity_unknown);

// After relevel(): roll and pitch become what the still window's mean specific force says. The old
// tilt is forgotten (a wide prior added) and the levelling measurement r_f = dba - C_b_n [g x] phi = 0
// applied with the noise of the window's mean, so tilt ends as uncertain as the accelerometer bias and
// the noise allow, and correlated with the bias as levelling makes it.
ErrorCovariance covarianceAfterRelevel(const ErrorCovariance& P, const NavState& nav, double gravity_m_s2,
                                       const ImuNoise& noise, double dt_s, std::size_t samples,
                                       const Eigen::Vector3d& r_n_m);

}  // namespace sd
