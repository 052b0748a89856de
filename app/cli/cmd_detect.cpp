// strapdown detect: runs a stationary detector over a recording and writes its per-sample verdicts.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>

#include "app/cli/cmd_calib_common.hpp"
#include "app/cli/output_check.hpp"
#include "core/calib/bias_capture.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown detect INPUT [--detector variance|glrt|seed] [--output FLAGS.csv] [options]

Runs a stationary detector over a recorded IMU file. Prints the thresholds, the false-alarm rate they
imply for white noise (chi-square) and the stationary segments; --output writes one row per sample:
  time_s,statistic,threshold,stationary
(statistic is 'nan' until the first window is full; stationary is 0 or 1).

options:
%s  --min-segment S      shortest segment listed, seconds (default 1)
  --output FILE        per-sample CSV
  --capture N|Ts       bias capture: N samples (e.g. 200, the seed's) or T seconds (e.g. 30s) from the
                       first stationary sample at or after --capture-from; aborted with a message
                       if motion appears before it is complete
  --capture-from T     start of the bias capture search, seconds (default: the first sample)

examples:
  strapdown detect lasergyro_increments.txt --output flags.csv
  strapdown detect lasergyro_increments.txt --detector glrt --detector-window 50 --rest 600:700
  strapdown detect cart.txt --detector seed --capture 200 --capture-from 2

exit codes: 0 done, 1 unreadable input, no bias capture window or unwritable output, 2 usage error.
)";

int runDetect(const std::vector<std::string>& argv, Io io) {
  const Args args(argv,
                  withInputOptions({"format", "on-error", "detector", "detector-window", "rest", "multiplier", "gamma", "hold", "output",
                   "min-segment", "capture", "capture-from"}),
                  {"help"});
  if (args.flag("help")) {
    io.out << calib_cli::withOptions(kHelp, calib_cli::kReaderOptionsHelp + calib_cli::detectorOptionsHelp("17", "2.45: chi2(16) 99.9 % / 16"));
    return kExitOk;
  }
  if (const int rc = refuseUnsafeOutputs("detect", args.positional(), fileOutputs(args, {"output"}), io); rc >= 0)
    return rc;
  std::vector<ImuSample> samples;
  if (const int rc = calib_cli::loadSamples("detect", args, samples, io); rc >= 0) return rc;
  const DetectorOptions o = calib_cli::detectorOptions(args, samples);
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
