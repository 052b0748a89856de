#pragma once
// Motion profiles: the defaults of the stationarity decision and of the filter for one kind of
// carrier. The profile sets options; whatever the operator then sets explicitly overrides them, and the
// detector that results is the one that drives ZUPT/ZARU and that the detector plot shows.
//
//  cart (default): today's behaviour for a hand-pushed or driven cart: the residual detector (sees
//      smooth pushes and steady turns), a GLRT second opinion held 1 s, a 0.5 s look-ahead, ZUPT and
//      ZARU. Stops last seconds, so the delays cost nothing. See docs/aiding.md. The residual detector
//      needs the navigation solution; where the operator picks a statistical detector instead (and in
//      `detect`), detectorDefaults(cart): the variance test on 17 samples with thresholds at a 1e-6
//      false-alarm rate per window and axis (a static record of minutes has 1e5 window-axes) over the
//      rest's noise plus a stop's vibration allowance: a vehicle at a stop
//      still vibrates (an idling engine, someone bumping the table): ~0.05 m/s^2 RMS at tens of Hz
//      moves it by well under a millimetre, so it is still for a ZUPT; rates ~0.1 deg/s. Hold 0.1 s.
//  foot: a foot-mounted IMU. A foot is still for only 0.1-0.6 s per step (x-io's walks: median
//      0.27 s), so no look-ahead and no hold longer than a fraction of a stance. Detector: a GLRT in
//      the style of Skog et al. (2010) / OpenShoe on a 20 ms window. In stance the foot rolls over its
//      contact point (heel to toe), so it is "still" only to within a stance speed v_s: with the sensor
//      r ~ 0.1 m above the pivot and v_s = 0.03 m/s the stance rates reach v_s / r = 0.3 rad/s, and over
//      the shortest stance (0.1 s) the specific force changes by v_s / 0.1 s = 0.3 m/s^2. These are the
//      GLRT's motion allowances (added to the rest's noise); the threshold gamma is the chi-square
//      quantile of a stated false-alarm rate (1e-3 per window). Enter at 0.8 gamma, leave above gamma,
//      hold 0.04 s (below half the shortest stance). ZUPT noise per axis v_s / sqrt(3) (the rolling
//      speed spread over three axes), no creeping onset (a foot lands, it does not creep). ZARU only
//      after 1 s still (kStanding_s, longer than any stance): a rolling foot is not at zero rate, a
//      planted one is, and a long rest is where the gyro bias can be followed (x-io's NGIMU: 0.04-0.07
//      deg/s along gravity over its first 13 s still). Filter noise: the rest's white noise plus what a swing
//      adds that the filter does not model: accelerometer scale and cross-axis errors of ~1 % on a swing's
//      ~20 m/s^2 RMS (0.2 m/s^2, correlated over a 0.5 s swing: 0.14 m/s^2/sqrt(Hz)) and gyro errors of
//      ~0.5 % on ~5 rad/s (0.025 rad/s over 0.5 s: 0.018 rad/s/sqrt(Hz)). A start rest too short to be
//      still may sway as a standing person does (StartRestSway::standingFoot).

#include <optional>
#include <string_view>

#include "core/pipeline/pipeline.hpp"

namespace sd {

enum class MotionProfile { Cart, Foot };
std::string_view toString(MotionProfile p);
std::optional<MotionProfile> motionProfileFromString(std::string_view name);

namespace foot {
inline constexpr double kStanceSpeed_m_s = 0.03;
inline constexpr double kPivotLever_m = 0.1;
inline constexpr double kShortestStance_s = 0.1;
inline constexpr double kSwingAccelRms_m_s2 = 20.0;
inline constexpr double kAccelScaleError = 0.01;
inline constexpr double kSwingRateRms_rad_s = 5.0;
inline constexpr double kGyroScaleError = 0.005;
inline constexpr double kSwing_s = 0.5;
inline constexpr double kStanding_s = 1.0;
}  // namespace foot
namespace cart {
inline constexpr double kStopVibration_m_s2 = 0.05;
inline constexpr double kStopRockRate_rad_s = 0.1 * 3.14159265358979323846 / 180.0;
}  // namespace cart

// The statistical detector of a profile (thresholds completed from a rest by optionsFromRest).
DetectorOptions detectorDefaults(MotionProfile profile);
// Where the profile's still start is too short: the sway it may have (a standing foot's), or none.
std::optional<StartRestSway> restSwayFallback(MotionProfile profile);

// Sets the profile's defaults on `o` (detector, look-ahead, second opinion, ZUPT/ZARU noise, the
// dynamic noise added to the rest's). Call before the operator's explicit settings.
void applyMotionProfile(MotionProfile profile, PipelineOptions& o);

}  // namespace sd
