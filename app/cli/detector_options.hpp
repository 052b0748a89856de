#pragma once
// The stationarity options of `process` (and `export`): the motion profile and the detector the
// operator selects and tunes. They are exactly what drives ZUPT/ZARU, and what the "statistic" and
// "threshold" output columns show. The same names as `detect`'s options, plus --profile and the
// residual detector (the cart's default, which needs the navigation solution).

#include <set>
#include <string>

#include "app/cli/args.hpp"
#include "core/pipeline/motion_profile.hpp"
#include "core/pipeline/pipeline.hpp"

namespace sd::cli {

inline const std::set<std::string> kStationarityOptions = {"profile", "detector", "detector-window", "multiplier",
                                                            "gamma",   "hold",     "false-alarm",     "enter-factor"};

inline constexpr const char* kStationarityOptionsHelp =
    R"(stationarity options (what drives ZUPT/ZARU; the output's statistic/threshold columns show it):
  --profile NAME       cart (default: residual detector, GLRT second opinion, 0.5 s look-ahead, ZUPT and
                       ZARU) or foot (stances of 0.1-0.6 s: GLRT on 20 ms with a stance-motion allowance,
                       no look-ahead, ZUPT only; see docs/aiding.md)
  --detector NAME      residual (the cart's), glrt (the foot's), variance or seed
  --detector-window N  samples in the detector's window
  --false-alarm P      per-window probability that a still sensor is called moving; sets the threshold
                       from the chi-square quantile (residual and foot 1e-3; cart's statistical
                       detectors 1e-6 per window and axis)
  --multiplier M       variance: threshold = M x rest variance per axis
  --gamma G            glrt threshold
  --hold S             the verdict must hold S seconds before 'stationary' (cart 0.1 s, foot 0.04 s)
  --enter-factor F     hysteresis: enter below F x threshold, leave above the threshold (foot 0.8)
)";

inline std::set<std::string> withStationarityOptions(std::set<std::string> own) {
  own.insert(kStationarityOptions.begin(), kStationarityOptions.end());
  return own;
}

// The profile's defaults, then the operator's explicit settings on top.
inline void stationarityOptionsFrom(const Args& args, PipelineOptions& o) {
  // A run's journal may have set the profile already (the window's choice); --profile overrides it.
  MotionProfile profile = motionProfileFromString(o.profile_name).value_or(MotionProfile::Cart);
  if (const auto p = args.value("profile")) {
    const auto m = motionProfileFromString(*p);
    if (!m) throw UsageError("--profile: expected cart or foot, got '" + *p + "'");
    profile = *m;
    applyMotionProfile(profile, o);
  }
  if (const auto d = args.value("detector")) {
    if (*d == "residual") {
      o.residual_detector = true;
    } else {
      const auto k = detectorKindFromString(*d);
      if (!k) throw UsageError("--detector: expected residual, glrt, variance or seed, got '" + *d + "'");
      o.residual_detector = false;
      if (profile == MotionProfile::Cart) o.detector = detectorDefaults(MotionProfile::Cart);
      o.detector.kind = *k;
    }
  }
  if (args.has("detector-window")) {
    const long w = args.integer("detector-window", 0);
    if (w < 2 || w > 100000) throw UsageError("--detector-window: expected 2..100000 samples, got " + std::to_string(w));
    o.detector.window = static_cast<int>(w);
    o.detector.seed_range = static_cast<int>(w) - 1;
    o.detector.window_s = 0.0;
    o.residual.window = static_cast<int>(w);
  }
  if (args.has("false-alarm")) {
    const double p = args.number("false-alarm", 0.0);
    if (!(p > 0.0 && p < 0.5)) throw UsageError("--false-alarm: expected a probability in (0, 0.5)");
    o.detector.false_alarm = p;
    o.residual.false_alarm = p;
  }
  if (args.has("multiplier")) {
    o.detector.multiplier = args.number("multiplier", 0.0);
    if (!(o.detector.multiplier > 0.0)) throw UsageError("--multiplier: must be positive");
    o.detector.false_alarm = 0.0;  // an explicit threshold wins over the false-alarm rate
    o.detector.glrt_motion_sigma_accel_m_s2 = o.detector.glrt_motion_sigma_gyro_rad_s = 0.0;  // and means what it says
  }
  if (args.has("gamma")) {
    o.detector.glrt_gamma = args.number("gamma", 0.0);
    if (!(o.detector.glrt_gamma > 0.0)) throw UsageError("--gamma: must be positive");
    o.detector.false_alarm = 0.0;
    o.detector.glrt_motion_sigma_accel_m_s2 = o.detector.glrt_motion_sigma_gyro_rad_s = 0.0;
  }
  if (args.has("hold")) {
    const double h = args.number("hold", 0.0);
    if (!(h >= 0.0)) throw UsageError("--hold: must not be negative");
    o.detector.min_hold_s = h;
    o.residual.min_hold_s = h;
  }
  if (args.has("enter-factor")) {
    const double f = args.number("enter-factor", 1.0);
    if (!(f > 0.0 && f <= 1.0)) throw UsageError("--enter-factor: expected (0, 1]");
    o.detector.enter_factor = f;
  }
}

}  // namespace sd::cli
