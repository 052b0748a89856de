// strapdown calibrate: multi-position accelerometer calibration from a recording of static poses.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "app/cli/cmd_calib_common.hpp"
#include "core/calib/multi_position.hpp"
#include "core/nav/gravity.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown calibrate INPUT (--g G | --init-lla LAT,LON,H) [options]

Multi-position accelerometer calibration (Tedaldi et al. 2014, imu_tk): finds the static poses with the
stationary detector, and fits biases, scale factors and misalignments of a' = T K (a - b) so that
|a'| = g at every pose (Levenberg-Marquardt). Needs at least 12 distinct poses (>= 10 deg apart):
hold the unit still for a few seconds in each of 12+ orientations (the six faces and six edges).
Prints the parameters and the RMS of |a'| - g before and after.

options:
  --g G                local gravity in m/s^2, or
  --init-lla LAT,LON,H site, for WGS-84 normal gravity
  --min-pose S         shortest static pose used, seconds (default 2)
  --margin S           trimmed at each end of a pose, seconds (default 0.5)
%s
examples:
  strapdown calibrate tumble.txt --init-lla 40.752169,-89.672332,250
  strapdown calibrate tumble.txt --g 9.80311 --detector-window 50 --min-pose 3

exit codes: 0 done, 1 unreadable input or too few static poses, 2 usage error.
)";

int runCalibrate(const std::vector<std::string>& argv, Io io) {
  const Args args(argv,
                  withInputOptions({"format", "on-error", "g", "init-lla", "min-pose", "margin", "detector", "detector-window",
                   "rest", "multiplier", "gamma", "hold"}),
                  {"help"});
  if (args.flag("help")) {
    io.out << calib_cli::withOptions(kHelp, calib_cli::kReaderOptionsHelp +
                                                 calib_cli::detectorOptionsHelp("0.5 s of samples", "5"));
    return kExitOk;
  }
  MultiPositionOptions mo;
  if (args.has("g")) {
    mo.g_m_s2 = args.number("g", 0.0);
    if (!(mo.g_m_s2 > 9.0 && mo.g_m_s2 < 10.5)) throw UsageError("--g: expected 9..10.5 m/s^2");
  } else if (args.has("init-lla")) {
    const auto lla = args.numberList("init-lla", 3);
    if (std::abs(lla[0]) > 90.0) throw UsageError("--init-lla: latitude must be within [-90, 90] deg");
    mo.g_m_s2 = normalGravity(std::sin(units::degToRad(lla[0])), lla[2]);
  } else {
    throw UsageError("give local gravity with --g or --init-lla");
  }
  const double min_pose = args.number("min-pose", 2.0);
  const double margin = args.number("margin", 0.5);
  if (!(min_pose > 0) || margin < 0) throw UsageError("--min-pose must be positive and --margin non-negative");

  // Passes: the file (and the quietest block), the static poses, their means; nothing is held.
  calib_cli::QuietestBlockPass quiet;
  calib_cli::RecordingFile rec;
  if (const int rc = rec.firstPass("calibrate", args, io, [&](const ImuSample& s) { quiet.add(s); }, true); rc >= 0)
    return rc;
  const double dt = (rec.lastTime() - rec.firstTime()) / std::max<double>(1.0, static_cast<double>(rec.count() - 1));
  const long half_second = std::max(2L, std::lround(0.5 / std::max(dt, 1e-6)));
  const DetectorOptions det = calib_cli::detectorOptions(args, rec, quiet, half_second, 5.0);
  std::vector<StationarySegment> segs;
  const auto poses = staticPoseMeans(rec.passes(), det, min_pose, margin, &segs);
  if (rec.failed(io)) return kExitInput;
  std::string error;
  const auto c = calibrateAccelerometers(poses, mo, error);
  if (!c) {
    io.err << "strapdown calibrate: " << args.positional()[0] << ": " << error << '\n';
    return kExitInput;
  }
  const double mg = 1e3 / units::kStandardGravity_m_s2;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "poses        %zu (static >= %.3g s)\n"
                "bias         %.4f %.4f %.4f mg\n"
                "scale        %.6f %.6f %.6f\n"
                "misalignment %.4f %.4f %.4f mrad (yz, zy, zx)\n"
                "|a| - g rms  %.4f mg before, %.4f mg after (%d iterations, g = %.5f m/s^2)\n",
                c->poses, min_pose, c->bias_m_s2.x() * mg, c->bias_m_s2.y() * mg, c->bias_m_s2.z() * mg,
                c->scale.x(), c->scale.y(), c->scale.z(), c->misalignment_rad.x() * 1e3,
                c->misalignment_rad.y() * 1e3, c->misalignment_rad.z() * 1e3, c->initial_rms_m_s2 * mg,
                c->residual_rms_m_s2 * mg, c->iterations, mo.g_m_s2);
  io.out << buf;
  for (const auto& s : segs) {
    std::snprintf(buf, sizeof buf, "pose         %.3f - %.3f s\n", s.t0_s, s.t1_s);
    io.out << buf;
  }
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("calibrate", "multi-position accelerometer calibration from static poses", runCalibrate);

}  // namespace sd::cli
