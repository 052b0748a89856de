#include "core/pipeline/motion_profile.hpp"

#include <cmath>

namespace sd {

std::string_view toString(MotionProfile p) { return p == MotionProfile::Foot ? "foot" : "cart"; }

std::optional<MotionProfile> motionProfileFromString(std::string_view name) {
  if (name == "cart") return MotionProfile::Cart;
  if (name == "foot") return MotionProfile::Foot;
  return std::nullopt;
}

DetectorOptions detectorDefaults(MotionProfile profile) {
  DetectorOptions d;
  if (profile == MotionProfile::Cart) {
    d.kind = DetectorKind::Variance;
    d.window = 17;
    // Per window and axis. A stop or a static record lasts minutes: at 100 Hz a 3-minute record has
    // 18,000 windows on 6 axes, so 1e-3 would break it ~100 times; 1e-6 ~0.1 times.
    d.false_alarm = 1e-6;
    d.glrt_motion_sigma_accel_m_s2 = cart::kStopVibration_m_s2;
    d.glrt_motion_sigma_gyro_rad_s = cart::kStopRockRate_rad_s;
    d.min_hold_s = 0.1;
    return d;
  }
  using namespace foot;
  d.kind = DetectorKind::Glrt;
  d.window_s = 0.02;
  d.false_alarm = 1e-3;
  d.glrt_motion_sigma_gyro_rad_s = kStanceSpeed_m_s / kPivotLever_m;
  d.glrt_motion_sigma_accel_m_s2 = kStanceSpeed_m_s / kShortestStance_s;
  d.enter_factor = 0.8;
  d.min_hold_s = 0.04;
  return d;
}

std::optional<StartRestSway> restSwayFallback(MotionProfile profile) {
  if (profile == MotionProfile::Foot) return StartRestSway::standingFoot();
  return std::nullopt;
}

void applyMotionProfile(MotionProfile profile, PipelineOptions& o) {
  o.profile_name = std::string(toString(profile));
  if (profile == MotionProfile::Cart) return;  // PipelineOptions' defaults are the cart's
  using namespace foot;
  o.residual_detector = false;
  o.statistical_second_opinion = false;
  o.zupt_lookahead_s = 0.0;
  o.detector = detectorDefaults(profile);
  o.detector_from_rest = true;
  o.levelled_tilt_prior = true;
  o.rest_sway_fallback = restSwayFallback(profile);
  o.aiding_options.zaru_after_s = kStanding_s;
  o.aiding_options.zupt_sigma_m_s = kStanceSpeed_m_s / std::sqrt(3.0);
  o.aiding_options.zupt_onset_sigma_m_s = 0.0;
  const double accel_dyn = kAccelScaleError * kSwingAccelRms_m_s2 * std::sqrt(kSwing_s);
  const double gyro_dyn = kGyroScaleError * kSwingRateRms_rad_s * std::sqrt(kSwing_s);
  o.dynamic_accel_white_m_s2_sqrt_hz = accel_dyn;
  o.dynamic_gyro_white_rad_s_sqrt_hz = gyro_dyn;
  o.gaps.bounds = MotionBounds::foot();  // what a foot can do across a link gap (gap_guard.hpp)
}

}  // namespace sd
