// strapdown detect: runs a stationary detector over a recording and writes its per-sample verdicts.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>

#include "app/cli/cmd_calib_common.hpp"
#include "app/cli/output_check.hpp"
#include "core/calib/bias_capture.hpp"
#include "core/calib/start_rest.hpp"
#include "core/pipeline/motion_profile.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown detect INPUT [--profile cart|foot] [--detector variance|glrt|seed] [--output FLAGS.csv] [options]

Runs a stationary detector over a recorded IMU file. Prints the thresholds, the false-alarm rate they
imply for white noise (chi-square) and the stationary segments; --output writes one row per sample:
  time_s,statistic,threshold,stationary
(statistic is 'nan' until the first window is full; stationary is 0 or 1).

The thresholds come from a stated false-alarm rate over the noise of the declared rest: --rest T0:T1,
else the start rest (the first --rest-capture-s, cut at its first motion), else (no still start) the
quietest 10 s block, said so. The profile sets the defaults `process --profile` uses for the same
detector: cart (variance on 17 samples at 1e-6, a stop's vibration allowed, hold 0.1 s) or foot (GLRT on 20 ms
with the stance-motion allowance, enter at 0.8 x the threshold, hold 0.04 s); see docs/aiding.md.

options:
%s  --profile NAME       cart (default) or foot
  --false-alarm P      per-window probability that a still sensor is called moving (cart 1e-6, foot 1e-3):
                       the threshold is its chi-square quantile
  --enter-factor F     hysteresis: enter below F x threshold, leave above it (cart 1, foot 0.8)
  --rest-capture-s S   the declared still start (default 5 s)
  --min-segment S      shortest segment listed, seconds (default 1)
  --output FILE        per-sample CSV
  --capture N|Ts       bias capture: N samples (e.g. 200, the seed's) or T seconds (e.g. 30s) from the
                       first stationary sample at or after --capture-from; aborted with a message
                       if motion appears before it is complete
  --capture-from T     start of the bias capture search, seconds (default: the first sample)

examples:
  strapdown detect lasergyro_increments.txt --output flags.csv
  strapdown detect lasergyro_increments.txt --detector glrt --detector-window 50 --rest 600:700
  strapdown detect cart.txt --detector seed --capture 200 --capture-from 2
  strapdown detect short_walk.csv --axes x,-y,-z --profile foot --min-segment 0.05

exit codes: 0 done, 1 unreadable input, no bias capture window or unwritable output, 2 usage error.
)";

// The profile's detector, the operator's explicit settings on top, thresholds from the declared rest.
DetectorOptions detectOptions(const Args& args, const std::vector<ImuSample>& samples, std::string& rest_note) {
  MotionProfile profile = MotionProfile::Cart;
  if (const auto p = args.value("profile")) {
    const auto m = motionProfileFromString(*p);
    if (!m) throw UsageError("--profile: expected cart or foot, got '" + *p + "'");
    profile = *m;
  }
  DetectorOptions o = detectorDefaults(profile);
  if (const auto d = args.value("detector")) {
    const auto k = detectorKindFromString(*d);
    if (!k) throw UsageError("--detector: expected variance, glrt or seed, got '" + *d + "'");
    o.kind = *k;
  }
  if (args.has("detector-window")) {
    const long w = args.integer("detector-window", 0);
    if (w < 2 || w > 100000) throw UsageError("--detector-window: expected 2..100000 samples, got " + std::to_string(w));
    o.window = static_cast<int>(w);
    o.window_s = 0.0;
  }
  if (o.kind == DetectorKind::Seed && !args.has("detector-window")) o.window = o.seed_range + 1;
  o.seed_range = o.window - 1;
  if (args.has("false-alarm")) {
    o.false_alarm = args.number("false-alarm", 0.0);
    if (!(o.false_alarm > 0.0 && o.false_alarm < 0.5)) throw UsageError("--false-alarm: expected a probability in (0, 0.5)");
  }
  if (args.has("multiplier")) {
    o.multiplier = args.number("multiplier", 0.0);
    if (!(o.multiplier > 0)) throw UsageError("--multiplier: must be positive");
    o.false_alarm = 0.0;
  }
  if (args.has("gamma")) {
    o.glrt_gamma = args.number("gamma", 0.0);
    if (!(o.glrt_gamma > 0)) throw UsageError("--gamma: must be positive");
    o.false_alarm = 0.0;
  }
  // An explicit threshold is what it says (M x the rest's variance, gamma): no motion allowance on top.
  if (args.has("multiplier") || args.has("gamma")) {
    o.glrt_motion_sigma_accel_m_s2 = 0.0;
    o.glrt_motion_sigma_gyro_rad_s = 0.0;
  }
  o.min_hold_s = args.number("hold", o.min_hold_s);
  if (!(o.min_hold_s >= 0.0)) throw UsageError("--hold: must not be negative");
  o.enter_factor = args.number("enter-factor", o.enter_factor);
  if (!(o.enter_factor > 0.0 && o.enter_factor <= 1.0)) throw UsageError("--enter-factor: expected (0, 1]");
  if (o.kind == DetectorKind::Seed) {
    rest_note = "none (the seed's absolute thresholds)";
    return o;
  }
  char buf[256];
  if (const auto r = args.value("rest")) {
    const auto [t0, t1] = calib_cli::parseWindow("rest", *r);
    const auto [b, e] = indexRange(samples, t0, t1);
    if (e < b + 2) throw UsageError("--rest: fewer than 2 samples in " + *r);
    std::snprintf(buf, sizeof buf, "%.3f - %.3f s (--rest)", t0, t1);
    rest_note = buf;
    return optionsFromRest(std::vector<ImuSample>(samples.begin() + static_cast<std::ptrdiff_t>(b),
                                                  samples.begin() + static_cast<std::ptrdiff_t>(e)),
                           o);
  }
  // The start rest, checked as `process` checks it.
  StartRestOptions ro;
  ro.max_s = args.number("rest-capture-s", 5.0);
  if (!(ro.max_s > 0.0)) throw UsageError("--rest-capture-s must be positive");
  ro.false_alarm = 1e-6;
  const double t_start = samples.front().time_s - samples.front().dt_s;
  StartRestCheck check(ro, t_start);
  for (const auto& s : samples)
    if (check.add(s)) break;
  if (check.stillSeconds() >= ro.min_still_s && check.stillSamples() >= 2) {
    std::snprintf(buf, sizeof buf, "%.3f - %.3f s (the start rest%s%s)", t_start, t_start + check.stillSeconds(),
                  check.motion() ? ", cut at its first motion: " : "", check.motion() ? check.reason().c_str() : "");
    rest_note = buf;
    return optionsFromRest(std::vector<ImuSample>(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(check.stillSamples())), o);
  }
  const double dt = samples.size() > 1 ? (samples.back().time_s - samples.front().time_s) /
                                             static_cast<double>(samples.size() - 1)
                                       : 0.01;
  const auto block = static_cast<std::size_t>(std::max(2.0, std::round(10.0 / std::max(dt, 1e-6))));
  std::snprintf(buf, sizeof buf, "the quietest 10 s block: the start is not still (%s); give --rest T0:T1",
                check.reason().empty() ? "too short" : check.reason().c_str());
  rest_note = buf;
  return optionsFromQuietestBlock(samples, o, block);
}

int runDetect(const std::vector<std::string>& argv, Io io) {
  const Args args(argv,
                  withInputOptions({"format", "on-error", "detector", "detector-window", "rest", "multiplier", "gamma",
                                    "hold", "output", "min-segment", "capture", "capture-from", "profile", "false-alarm",
                                    "enter-factor", "rest-capture-s"}),
                  {"help"});
  if (args.flag("help")) {
    io.out << calib_cli::withOptions(kHelp, calib_cli::kReaderOptionsHelp + calib_cli::detectorOptionsHelp("17; foot: 20 ms", "from --false-alarm"));
    return kExitOk;
  }
  if (const int rc = refuseUnsafeOutputs("detect", args.positional(), fileOutputs(args, {"output"}), io); rc >= 0)
    return rc;
  std::vector<ImuSample> samples;
  if (const int rc = calib_cli::loadSamples("detect", args, samples, io); rc >= 0) return rc;
  std::string rest_note;
  const DetectorOptions o = detectOptions(args, samples, rest_note);
  const double min_seg = args.number("min-segment", 1.0);

  std::vector<DetectorOutput> flags;
  const auto segments = findStationarySegments(samples, o, min_seg, &flags);

  if (const auto path = args.value("output")) {
    OutputFile out(*path, true);
    bool good = out.ok() && out.check(std::fputs("time_s,statistic,threshold,stationary\n", out.get()) >= 0);
    for (std::size_t k = 0; good && k < samples.size(); ++k)
      good = out.check(std::fprintf(out.get(), "%.6f,%.6g,%.6g,%d\n", samples[k].time_s, flags[k].statistic,
                                    flags[k].threshold, flags[k].stationary ? 1 : 0) >= 0);
    if (!good || !out.commit()) {
      io.err << "strapdown detect: " << out.error() << '\n';
      return kExitInput;
    }
  }
  char buf[512];
  std::size_t still = 0;
  for (const auto& fl : flags) still += fl.stationary ? 1 : 0;
  std::snprintf(buf, sizeof buf, "detector     %s, window %d samples\n", std::string(toString(o.kind)).c_str(),
                o.kind == DetectorKind::Seed ? o.seed_range + 1 : o.window);
  io.out << buf;
  if (o.kind == DetectorKind::Variance) {
    std::snprintf(buf, sizeof buf,
                  "reference    gyro var %.3g %.3g %.3g (deg/s)^2, accel var %.3g %.3g %.3g (m/s^2)^2\n"
                  "threshold    %.3f x reference: white-noise false alarm %.3g per axis, %.3g per sample (6 axes)\n",
                  o.gyro_ref_var_rad2_s2.x() * units::kDegPerRad * units::kDegPerRad,
                  o.gyro_ref_var_rad2_s2.y() * units::kDegPerRad * units::kDegPerRad,
                  o.gyro_ref_var_rad2_s2.z() * units::kDegPerRad * units::kDegPerRad, o.accel_ref_var_m2_s4.x(),
                  o.accel_ref_var_m2_s4.y(), o.accel_ref_var_m2_s4.z(), o.multiplier,
                  varianceFalseAlarm(o.window, o.multiplier, 1), varianceFalseAlarm(o.window, o.multiplier, 6));
  } else if (o.kind == DetectorKind::Glrt) {
    std::snprintf(buf, sizeof buf,
                  "sigmas       gyro %.3g deg/s, accel %.3g m/s^2, g %.5f m/s^2\n"
                  "threshold    gamma %.3f: white-noise false alarm %.3g per sample\n",
                  o.glrt_sigma_gyro_rad_s * units::kDegPerRad, o.glrt_sigma_accel_m_s2, o.gravity_m_s2,
                  o.glrt_gamma, glrtFalseAlarm(o.window, o.glrt_gamma));
  } else {
    std::snprintf(buf, sizeof buf,
                  "threshold    gyro %.3g %.3g %.3g (deg/s)^2, accel %.3g (m/s^2)^2 (the seed's)\n",
                  o.seed_gyro_thresh_deg2_s2.x(), o.seed_gyro_thresh_deg2_s2.y(), o.seed_gyro_thresh_deg2_s2.z(),
                  o.seed_accel_thresh_m2_s4);
  }
  io.out << buf;
  io.out << "rest         " << rest_note << '\n';
  std::snprintf(buf, sizeof buf, "hysteresis   enter below %.3g x threshold, hold %.3g s\n", o.enter_factor, o.min_hold_s);
  io.out << buf;
  std::snprintf(buf, sizeof buf, "stationary   %zu of %zu samples (%.1f %%), %zu segments >= %.3g s\n", still,
                samples.size(), 100.0 * static_cast<double>(still) / static_cast<double>(samples.size()),
                segments.size(), min_seg);
  io.out << buf;
  for (const auto& s : segments) {
    std::snprintf(buf, sizeof buf, "segment      %.3f - %.3f s (%.3f s)\n", s.t0_s, s.t1_s, s.t1_s - s.t0_s);
    io.out << buf;
  }
  if (const auto c = args.value("capture")) {
    BiasCaptureOptions co;
    if (!c->empty() && c->back() == 's') {
      co.duration_s = parseNumber(c->substr(0, c->size() - 1), "--capture");
      if (!(co.duration_s > 0)) throw UsageError("--capture: duration must be positive");
    } else {
      const double n = parseNumber(*c, "--capture");
      if (!(n >= 2) || n != std::floor(n)) throw UsageError("--capture: expected a sample count >= 2 or seconds like 30s");
      co.samples = static_cast<std::size_t>(n);
    }
    BiasCapture cap(co);
    const double from = args.number("capture-from", -1e300);
    for (std::size_t k = 0; k < samples.size() && cap.state() != CaptureState::Done &&
                            cap.state() != CaptureState::Aborted;
         ++k)
      if (samples[k].time_s - samples[k].dt_s >= from - 1e-9) cap.update(samples[k], flags[k].stationary);
    if (cap.state() != CaptureState::Done) {
      io.err << "strapdown detect: capture: "
             << (cap.state() == CaptureState::Aborted ? cap.message()
                                                      : std::string("recording ended before the capture was complete"))
             << '\n';
      return kExitInput;
    }
    const BiasCaptureResult r = cap.result();
    std::snprintf(buf, sizeof buf, "capture      %zu samples, %.3f - %.3f s\n", r.samples, r.t0_s, r.t1_s);
    io.out << buf;
    io.out << "  axis      mean            min             max             variance        std error\n";
    static const char* kNames[6] = {"gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};
    for (std::size_t i = 0; i < 6; ++i) {
      const AxisStats& a = r.si[i];
      const AxisStats& u = r.sensor[i];
      std::snprintf(buf, sizeof buf,
                    "  %-8s  %-15.6g %-15.6g %-15.6g %-15.6g %-12.6g %s\n"
                    "  %-8s  %-15.6g %-15.6g %-15.6g %-15.6g %-12.6g %s\n",
                    kNames[i], a.mean, a.min, a.max, a.variance, a.std_error, i < 3 ? "rad/s" : "m/s^2", "",
                    u.mean, u.min, u.max, u.variance, u.std_error, i < 3 ? "deg/s" : "g");
      io.out << buf;
    }
  }
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("detect", "run a stationary detector and write per-sample flags", runDetect);

}  // namespace sd::cli
