// strapdown align: levelling and gyrocompassing on a stationary window, with the feasibility verdict
// and the free-inertial error budget the captured biases imply.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>

#include "app/cli/cmd_calib_common.hpp"
#include "core/calib/alignment.hpp"
#include "core/calib/bias_capture.hpp"
#include "core/calib/error_budget.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown align INPUT --init-lla LAT,LON,H [--window T0:T1 | --auto] [options]

Initial alignment on a stationary window: roll and pitch from the mean specific force (levelling),
heading from the mean angular rate (analytic gyrocompass) when the gyros can see earth rate. The
gyrocompass is refused, with the reason, when the predicted heading sigma (standard error of the mean
rate, plus --gyro-bias-sigma, over the horizontal earth rate) exceeds --max-heading-sigma or when the
mean rate magnitude is far from earth rate; the user heading (--init-rpy) is then kept. Prints roll,
pitch, heading in degrees, the window, the verdict, the captured biases with their standard errors and
the free-inertial error budget they imply.

options:
  --init-lla LAT,LON,H     site: degrees, degrees, metres (required)
  --window T0:T1           align on this time window, seconds (default: the whole recording)
  --auto                   find the quietest stationary window (detector, gaps <= 10 s without net
                           rotation joined, >= --min-duration, 1 s trimmed at each end)
  --min-duration S         shortest automatic window, seconds (default 60)
  --init-rpy R,P,Y         user attitude in degrees (default 0,0,0); its yaw is kept when refused
  --no-gyrocompass         level only, keep the user heading
  --max-heading-sigma DEG  refuse the gyrocompass above this predicted 1-sigma (default 1)
  --gyro-bias-sigma DPH    a priori gyro bias uncertainty in deg/h added to the noise (default 0)
  --budget T1,T2,...       error-budget times in seconds (default 10,30,60,300)
  --json                   one JSON object instead of the text report
%s
examples:
  strapdown align lasergyro_increments.txt --init-lla 34.246048,108.909664,380 --window 600:900
  strapdown align lasergyro_increments.txt --init-lla 34.246048,108.909664,380 --auto --json
  strapdown align cart.txt --init-lla 40.752169,-89.672332,250 --init-rpy 0,0,12.5 --window 0:1

exit codes: 0 done, 1 unreadable input or no usable still window, 2 usage error.
)";

std::vector<double> parseTimes(const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const double t = parseNumber(item, "--budget");
    if (!(t > 0)) throw UsageError("--budget: times must be positive, got '" + item + "'");
    out.push_back(t);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string jsonEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o;
}

int runAlign(const std::vector<std::string>& argv, Io io) {
  const Args args(argv,
                  withInputOptions({"format", "on-error", "init-lla", "window", "min-duration", "init-rpy", "max-heading-sigma",
                   "gyro-bias-sigma", "budget", "detector", "detector-window", "rest", "multiplier", "gamma", "hold"}),
                  {"help", "auto", "json", "no-gyrocompass"});
  if (args.flag("help")) {
    io.out << calib_cli::withOptions(kHelp, calib_cli::kReaderOptionsHelp + calib_cli::detectorOptionsHelp("1 s of samples", "5"));
    return kExitOk;
  }
  const auto lla = args.numberList("init-lla", 3);
  if (std::abs(lla[0]) > 90.0) throw UsageError("--init-lla: latitude must be within [-90, 90] deg");
  if (args.has("window") && args.flag("auto")) throw UsageError("--window and --auto exclude each other");
  AlignmentOptions ao;
  ao.lat_rad = units::degToRad(lla[0]);
  ao.height_m = lla[2];
  EulerAngles user;
  if (args.has("init-rpy")) {
    const auto r = args.numberList("init-rpy", 3);
    user = {units::degToRad(r[0]), units::degToRad(r[1]), units::degToRad(r[2])};
  }
  ao.user_yaw_rad = user.yaw_rad;
  ao.gyrocompass = !args.flag("no-gyrocompass");
  ao.max_heading_sigma_rad = units::degToRad(args.number("max-heading-sigma", 1.0));
  if (!(ao.max_heading_sigma_rad > 0)) throw UsageError("--max-heading-sigma: must be positive");
  ao.gyro_bias_sigma_rad_s = units::degPerHourToRadPerSec(args.number("gyro-bias-sigma", 0.0));
  const std::vector<double> times = args.has("budget") ? parseTimes(*args.value("budget"))
                                                       : std::vector<double>{10.0, 30.0, 60.0, 300.0};
  std::optional<std::pair<double, double>> window;
  if (const auto w = args.value("window")) window = calib_cli::parseWindow("window", *w);

  // Pass 1 finds the window (and the quietest block for --auto); the window is then read again into
  // sums (alignWindow's, AlignmentAccumulator): nothing is held whatever the window's length.
  const bool automatic = args.flag("auto");
  std::optional<calib_cli::TimeWindow> given;
  if (window) given.emplace(window->first, window->second);
  calib_cli::QuietestBlockPass quiet;
  calib_cli::RecordingFile rec;
  if (const int rc = rec.firstPass("align", args, io, [&](const ImuSample& s) {
        if (given) given->add(s);
        if (automatic) quiet.add(s);
      });
      rc >= 0)
    return rc;

  std::size_t begin = 0, end = rec.count();
  std::string how = "whole recording";
  if (window) {
    begin = given->begin();
    end = given->end();
    how = "given";
    if (end < begin + 2) {
      io.err << "strapdown align: --window " << *args.value("window") << ": fewer than 2 samples inside ("
             << rec.input() << " covers " << rec.firstStart() << " - " << rec.lastTime() << " s)\n";
      return kExitInput;
    }
  } else if (automatic) {
    const double dt = (rec.lastTime() - rec.firstTime()) / std::max<double>(1.0, static_cast<double>(rec.count() - 1));
    const long one_second = std::max(2L, std::lround(1.0 / std::max(dt, 1e-6)));
    const DetectorOptions det = calib_cli::detectorOptions(args, rec, quiet, one_second, 5.0);
    AutoWindowOptions auto_opts;
    auto_opts.min_duration_s = args.number("min-duration", 60.0);
    const auto seg = quietestWindow(rec.passes(), det, ao, auto_opts);
    if (rec.failed(io)) return kExitInput;
    if (!seg) {
      io.err << "strapdown align: --auto: no stationary window of at least " << auto_opts.min_duration_s
             << " s found in " << rec.input() << "\n";
      return kExitInput;
    }
    begin = seg->begin;
    end = seg->end;
    how = "auto";
  }
  AlignmentAccumulator sums(end - begin);
  std::size_t k = 0;
  rec.passes()([&](const ImuSample& s) {
    if (k >= begin) sums.add(s);
    return ++k < end;
  });
  if (rec.failed(io)) return kExitInput;
  const AlignmentResult r = sums.result(ao);
  AlignmentResult out = r;
  if (!r.level_ok) out.euler = user;  // nothing measured: the user's attitude
  const BiasCaptureResult cap = sums.capture(units::kStandardGravity_m_s2);
  const double dt_mean = (r.t1_s - r.t0_s) / static_cast<double>(std::max<std::size_t>(r.samples, 1));
  ErrorBudgetInputs bi;
  bi.gyro_bias_rad_s = r.gyro_std_error_rad_s.norm() / std::sqrt(3.0);
  bi.accel_bias_m_s2 = r.accel_std_error_m_s2.norm() / std::sqrt(3.0);
  bi.gyro_arw_rad_sqrt_s = cap.gyro_sigma_rad_s.norm() / std::sqrt(3.0) * std::sqrt(dt_mean);
  bi.accel_vrw_m_s_sqrt_s = cap.accel_sigma_m_s2.norm() / std::sqrt(3.0) * std::sqrt(dt_mean);
  bi.g_m_s2 = r.gravity_m_s2;
  const auto budget = errorBudget(bi, times);
  const double dph = units::radPerSecToDegPerHour(1.0);
  const double yaw_deg = units::radToDeg(out.euler.yaw_rad);

  char buf[1024];
  if (args.flag("json")) {
    std::snprintf(buf, sizeof buf,
                  "{\"roll_deg\": %.6f, \"pitch_deg\": %.6f, \"heading_deg\": %.6f, \"window\": {\"t0_s\": %.6f, "
                  "\"t1_s\": %.6f, \"samples\": %zu, \"source\": \"%s\"}, \"gyrocompass_used\": %s, "
                  "\"heading_sigma_deg\": %.6g, \"tilt_sigma_deg\": %.6g, ",
                  units::radToDeg(out.euler.roll_rad), units::radToDeg(out.euler.pitch_rad),
                  yaw_deg < 0 ? yaw_deg + 360.0 : yaw_deg, r.t0_s, r.t1_s, r.samples, how.c_str(),
                  r.gyrocompass_used ? "true" : "false", units::radToDeg(r.heading_sigma_rad),
                  units::radToDeg(r.tilt_sigma_rad));
    io.out << buf << "\"verdict\": \"" << jsonEscape(r.verdict) << "\", \"error_budget\": [";
    for (std::size_t i = 0; i < budget.size(); ++i) {
      std::snprintf(buf, sizeof buf,
                    "%s{\"t_s\": %.6g, \"heading_deg\": %.6g, \"pos_gyro_bias_m\": %.6g, \"pos_accel_bias_m\": %.6g, "
                    "\"pos_total_m\": %.6g}",
                    i ? ", " : "", budget[i].t_s, units::radToDeg(budget[i].heading_rad), budget[i].pos_gyro_bias_m,
                    budget[i].pos_accel_bias_m, budget[i].pos_total_m);
      io.out << buf;
    }
    io.out << "]}\n";
    return kExitOk;
  }
  std::snprintf(buf, sizeof buf,
                "window       %.3f - %.3f s (%zu samples, %s)\n"
                "roll         %.4f deg\npitch        %.4f deg   (levelling, predicted sigma %.2g deg)\n"
                "heading      %.4f deg   (%s)\n",
                r.t0_s, r.t1_s, r.samples, how.c_str(), units::radToDeg(out.euler.roll_rad),
                units::radToDeg(out.euler.pitch_rad), units::radToDeg(r.tilt_sigma_rad),
                yaw_deg < 0 ? yaw_deg + 360.0 : yaw_deg,
                r.gyrocompass_used ? "gyrocompass" : "user");
  io.out << buf << "verdict      " << r.verdict << '\n';
  std::snprintf(buf, sizeof buf,
                "mean gyro    %.4f %.4f %.4f deg/h  (std error %.3g %.3g %.3g deg/h)\n"
                "mean accel   %.6f %.6f %.6f m/s^2  (std error %.3g %.3g %.3g m/s^2)\n",
                r.mean_gyro_rad_s.x() * dph, r.mean_gyro_rad_s.y() * dph, r.mean_gyro_rad_s.z() * dph,
                r.gyro_std_error_rad_s.x() * dph, r.gyro_std_error_rad_s.y() * dph, r.gyro_std_error_rad_s.z() * dph,
                r.mean_accel_m_s2.x(), r.mean_accel_m_s2.y(), r.mean_accel_m_s2.z(), r.accel_std_error_m_s2.x(),
                r.accel_std_error_m_s2.y(), r.accel_std_error_m_s2.z());
  io.out << buf;
  std::snprintf(buf, sizeof buf,
                "error budget (free inertial, 1 sigma; biases = these standard errors %.3g deg/h, %.3g mg; "
                "ARW %.3g deg/sqrt(h), VRW %.3g m/s/sqrt(h))\n"
                "  t_s      heading_deg  pos_gyro_bias_m  pos_accel_bias_m  pos_total_m\n",
                bi.gyro_bias_rad_s * dph, bi.accel_bias_m_s2 / units::kStandardGravity_m_s2 * 1e3,
                units::radToDeg(bi.gyro_arw_rad_sqrt_s) * 60.0, bi.accel_vrw_m_s_sqrt_s * 60.0);
  io.out << buf;
  for (const auto& row : budget) {
    std::snprintf(buf, sizeof buf, "  %-8.6g %-12.4g %-16.4g %-17.4g %.4g\n", row.t_s,
                  units::radToDeg(row.heading_rad), row.pos_gyro_bias_m, row.pos_accel_bias_m, row.pos_total_m);
    io.out << buf;
  }
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("align", "level and gyrocompass on a stationary window, with the feasibility verdict",
                  runAlign);

}  // namespace sd::cli
