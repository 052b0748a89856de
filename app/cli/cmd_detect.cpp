// strapdown detect: runs a stationary detector over a recording and writes its per-sample verdicts.

#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <ostream>
#include <utility>
#include <vector>

#include "app/cli/cmd_calib_common.hpp"
#include "app/cli/output_check.hpp"
#include "core/io/output_file.hpp"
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

// The profile's detector and the operator's explicit settings on top; the thresholds come later, from
// the declared rest (RestSource).
MotionProfile profileArg(const Args& args) {
  const auto p = args.value("profile");
  if (!p) return MotionProfile::Cart;
  const auto m = motionProfileFromString(*p);
  if (!m) throw UsageError("--profile: expected cart or foot, got '" + *p + "'");
  return *m;
}

DetectorOptions detectBase(const Args& args) {
  DetectorOptions o = detectorDefaults(profileArg(args));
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
  return o;
}

// Where the thresholds come from, fed the first pass: --rest T0:T1 (its samples, used after the pass),
// else the start rest (the first --rest-capture-s, checked as `process` checks it: only those samples
// are kept, and detection starts as soon as it is known), else the quietest 10 s block (after the pass).
class RestSource {
 public:
  RestSource(const Args& args, const DetectorOptions& base) : base_(base) {
    if (base.kind == DetectorKind::Seed) return;
    if (const auto r = args.value("rest")) {
      rest_text_ = *r;
      const auto [t0, t1] = calib_cli::parseWindow("rest", *r);
      window_.emplace(t0, t1);
      return;
    }
    ro_.max_s = args.number("rest-capture-s", 5.0);
    if (!(ro_.max_s > 0.0)) throw UsageError("--rest-capture-s must be positive");
    ro_.false_alarm = 1e-6;
    ro_.fallback_sway = restSwayFallback(profileArg(args));
  }
  // The thresholds as soon as they are known on the first pass (the seed's at once; the start rest's
  // when it ends), with the samples held until then, to be detected first.
  bool known() const { return known_; }
  const DetectorOptions& options() const { return o_; }
  std::vector<ImuSample> takeHeld() { return std::exchange(held_, {}); }

  void add(const ImuSample& s) {
    if (base_.kind == DetectorKind::Seed) {
      rest_note_ = "none (the seed's absolute thresholds)";
      o_ = base_, known_ = true;
      return held_.push_back(s);
    }
    if (window_) {
      if (window_->add(s)) held_.push_back(s);
      return;
    }
    quiet_.add(s);
    if (start_ended_) return;
    if (!check_) check_.emplace(ro_, s.time_s - s.dt_s);
    held_.push_back(s);
    if (check_->add(s)) {
      start_ended_ = true;
      if (startStill()) fromStart();
      else held_.clear();
    }
  }

  // After the first pass: the thresholds (their note), from the whole file when not known yet.
  void finish(calib_cli::RecordingFile& rec) {
    if (known_) return;
    if (base_.kind == DetectorKind::Seed) {  // not fed (a usage error is pending)
      o_ = base_, known_ = true;
      return;
    }
    char buf[256];
    if (window_) {
      if (held_.size() < 2) throw UsageError("--rest: fewer than 2 samples in " + rest_text_);
      const auto [t0, t1] = calib_cli::parseWindow("rest", rest_text_);
      std::snprintf(buf, sizeof buf, "%.3f - %.3f s (--rest)", t0, t1);
      rest_note_ = buf;
      o_ = optionsFromRest(held_, base_);
      held_.clear();
      return;
    }
    if (!start_ended_ && check_ && startStill()) {  // a recording shorter than the declared rest
      fromStart();
      return;
    }
    std::snprintf(buf, sizeof buf, "the quietest 10 s block: the start is not still (%s); give --rest T0:T1",
                  !check_ || check_->reason().empty() ? "too short" : check_->reason().c_str());
    rest_note_ = buf;
    o_ = quiet_.options(rec, base_);
    held_.clear();
  }
  const std::string& note() const { return rest_note_; }

 private:
  bool startStill() const { return check_->stillSeconds() >= ro_.min_still_s && check_->stillSamples() >= 2; }
  void fromStart() {
    const double t_start = held_.front().time_s - held_.front().dt_s;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.3f - %.3f s (the start rest%s%s)", t_start, t_start + check_->stillSeconds(),
                  check_->motion() ? ", cut at its first motion: " : "", check_->motion() ? check_->reason().c_str() : "");
    rest_note_ = buf;
    o_ = optionsFromRest(std::vector<ImuSample>(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(check_->stillSamples())),
                         base_);
    known_ = true;
  }

  DetectorOptions base_, o_;
  std::string rest_note_, rest_text_;
  bool known_ = false, start_ended_ = false;
  std::optional<calib_cli::TimeWindow> window_;
  StartRestOptions ro_;
  std::optional<StartRestCheck> check_;
  std::vector<ImuSample> held_;
  calib_cli::QuietestBlockPass quiet_;
};

// The detector, its segments, the per-sample CSV and the bias capture, one sample at a time.
struct Detection {
  Detection(const DetectorOptions& o, double min_seg, OutputFile* csv, std::optional<BiasCaptureOptions> capture,
            double from_s)
      : detector(o), finder(o, min_seg), out(csv), capture_from(from_s) {
    if (capture) cap.emplace(*capture);
    good = !out || (out->ok() && out->check(std::fputs("time_s,statistic,threshold,stationary\n", out->get()) >= 0));
  }
  void add(const ImuSample& s) {
    const DetectorOutput d = detector.update(s);
    finder.add(s, d.stationary);
    if (out && good)
      good = out->check(std::fprintf(out->get(), "%.6f,%.6g,%.6g,%d\n", s.time_s, d.statistic, d.threshold,
                                     d.stationary ? 1 : 0) >= 0);
    still += d.stationary ? 1 : 0;
    if (cap && cap->state() != CaptureState::Done && cap->state() != CaptureState::Aborted &&
        s.time_s - s.dt_s >= capture_from - 1e-9)
      cap->update(s, d.stationary);
  }

  StationaryDetector detector;
  SegmentFinder finder;
  OutputFile* out;
  bool good = true;
  std::size_t still = 0;
  std::optional<BiasCapture> cap;
  double capture_from;
};

// --capture N|Ts.
BiasCaptureOptions captureOptions(const std::string& c) {
  BiasCaptureOptions co;
  if (!c.empty() && c.back() == 's') {
    co.duration_s = parseNumber(c.substr(0, c.size() - 1), "--capture");
    if (!(co.duration_s > 0)) throw UsageError("--capture: duration must be positive");
  } else {
    const double n = parseNumber(c, "--capture");
    if (!(n >= 2) || n != std::floor(n)) throw UsageError("--capture: expected a sample count >= 2 or seconds like 30s");
    co.samples = static_cast<std::size_t>(n);
  }
  return co;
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
  // Usage errors surface after the input's own errors, as when the file was read first: kept for then.
  std::exception_ptr usage, usage_min_seg, usage_capture;
  DetectorOptions base;
  std::optional<RestSource> rest;
  try {
    base = detectBase(args);
    rest.emplace(args, base);
  } catch (const UsageError&) {
    usage = std::current_exception();
  }
  double min_seg = 1.0;
  try {
    min_seg = args.number("min-segment", 1.0);
  } catch (const UsageError&) {
    usage_min_seg = std::current_exception();
  }
  std::optional<BiasCaptureOptions> capture;
  double capture_from = -1e300;
  try {
    if (const auto c = args.value("capture")) capture = captureOptions(*c), capture_from = args.number("capture-from", -1e300);
  } catch (const UsageError&) {
    usage_capture = std::current_exception(), capture.reset();
  }

  // One pass when the thresholds come from the start rest (or the seed's), two or three otherwise.
  std::optional<OutputFile> out;
  std::optional<Detection> det;
  auto start = [&](const DetectorOptions& o) {
    if (const auto path = args.value("output")) out.emplace(*path, true);
    det.emplace(o, min_seg, out ? &*out : nullptr, capture, capture_from);
  };
  calib_cli::RecordingFile rec;
  const int rc = rec.firstPass("detect", args, io, [&](const ImuSample& s) {
    if (det) return det->add(s);
    if (usage || usage_min_seg) return;
    rest->add(s);
    if (!rest->known()) return;
    start(rest->options());
    for (const auto& h : rest->takeHeld()) det->add(h);
  });
  if (rc >= 0) return rc;
  if (usage) std::rethrow_exception(usage);
  if (!det) {
    rest->finish(rec);
    if (usage_min_seg) std::rethrow_exception(usage_min_seg);
    start(rest->options());
    rec.passes()([&](const ImuSample& s) { return det->add(s), true; });
  }
  if (rec.failed(io)) return kExitInput;
  const DetectorOptions& o = rest->options();
  det->finder.finish();
  const auto& segments = det->finder.segments();
  if (out && (!det->good || !out->commit())) {
    io.err << "strapdown detect: " << out->error() << '\n';
    return kExitInput;
  }
  char buf[512];
  const std::size_t still = det->still;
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
  io.out << "rest         " << rest->note() << '\n';
  std::snprintf(buf, sizeof buf, "hysteresis   enter below %.3g x threshold, hold %.3g s\n", o.enter_factor, o.min_hold_s);
  io.out << buf;
  std::snprintf(buf, sizeof buf, "stationary   %zu of %zu samples (%.1f %%), %zu segments >= %.3g s\n", still,
                rec.count(), 100.0 * static_cast<double>(still) / static_cast<double>(rec.count()),
                segments.size(), min_seg);
  io.out << buf;
  for (const auto& s : segments) {
    std::snprintf(buf, sizeof buf, "segment      %.3f - %.3f s (%.3f s)\n", s.t0_s, s.t1_s, s.t1_s - s.t0_s);
    io.out << buf;
  }
  if (usage_capture) std::rethrow_exception(usage_capture);
  if (det->cap) {
    const BiasCapture& cap = *det->cap;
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
