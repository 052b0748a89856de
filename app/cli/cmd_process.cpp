// strapdown process: reader -> Pipeline -> solution CSV, with a summary on stdout.

#include <cmath>
#include <cstdio>
#include <ostream>

#include "app/cli/aiding_options.hpp"
#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/initial_state_options.hpp"
#include "app/cli/input_options.hpp"
#include "app/cli/mount_options.hpp"
#include "app/cli/output_check.hpp"
#include "core/io/nav_csv_writer.hpp"
#include "core/io/reader_factory.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/pipeline.hpp"
#include "core/sim/noise_figures.hpp"
#include "core/sim/presets.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown process INPUT --init-lla LAT,LON,H [options]

Runs the strapdown pipeline over a recorded IMU file and writes one CSV row per sample (plus the
initial state as the first row):
  time_s,lat_deg,lon_deg,height_m,vel_n_m_s,vel_e_m_s,vel_d_m_s,roll_deg,pitch_deg,yaw_deg

options:
  --init-lla LAT,LON,H start position: degrees, degrees, metres above the WGS-84 ellipsoid (required)
  --init-vel VN,VE,VD  start velocity in NED, m/s (default 0,0,0)
  --init-rpy R,P,Y     start roll, pitch, yaw in degrees (default 0,0,0; the vehicle's with a mount)
  --output FILE        solution CSV ('-' for stdout); without it only the summary is printed
  --gravity MODEL      wgs84 (Somigliana with height term, default) or seed (the 2003 report's formula)
  --method NAME        exact (coning/sculling, default) or seed (first-order DCM update)
  --height-hold        hold the start height (a cart on level ground)
  --aiding MODE        none (pure INS, default), zupt (zero-velocity and zero-angular-rate updates at
                       the stops the detector finds), zupt+nhc (also no side-slip while rolling)
  --smooth             with aiding: a backward (RTS) pass over the whole run before writing
  --imu PRESET         with aiding: noise figures of a simulator preset (imu300cc, adis16488, ideal);
                       default: measured from the first rest-capture-s seconds, which must be still
  --rest-capture-s S   length of the still start used for noise figures and thresholds (default 5)
%MOUNT%
With aiding the output adds the columns
  stationary,zupt,statistic,threshold,sigma_n_m,sigma_e_m,sigma_d_m,sigma_yaw_deg,corr_ne
  (corr_ne: correlation of the north and east errors, for the horizontal error ellipse)

examples:
  strapdown process imu2_increments.txt --format increments \
      --init-lla -32.8307739996,-68.7927820001,700 --init-vel 0.019319,-0.005176,0 \
      --init-rpy 0,0,345 --output solution.csv
  strapdown process cart.txt --init-lla 40.75,-89.67,250 --aiding zupt+nhc --smooth --output cart.csv

exit codes: 0 done, 1 unreadable input (or --on-error stop hit), unwritable output or an output that
is an input (nothing is written then), 2 usage error
(missing or bad option, unknown format).
)";

std::string processHelp() {
  std::string h = kHelp;
  h.replace(h.find("%MOUNT%"), 7, kMountOptionHelp);
  return h;
}

std::vector<double> aidedColumns(const PipelineOutput& o) {
  return {o.stationary ? 1.0 : 0.0,      o.zupt ? 1.0 : 0.0,       o.detection.statistic,
          o.detection.threshold,         o.sigma_pos_ned_m.x(),    o.sigma_pos_ned_m.y(),
          o.sigma_pos_ned_m.z(),         units::radToDeg(o.sigma_yaw_rad), o.corr_ne};
}

void printSummary(std::ostream& os, const NavState& start, const NavState& end, std::uint64_t samples) {
  const Eigen::Vector3d ned = nedFromGeodetic(end.position(), start.position());
  const EulerAngles e = eulerFromDcm(end.C_n_b);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "samples      %llu over %.3f s\n"
                "final        lat %.9f deg  lon %.9f deg  h %.3f m\n"
                "displacement N %.3f m  E %.3f m  D %.3f m  (horizontal %.3f m)\n"
                "velocity     N %.4f  E %.4f  D %.4f m/s\n"
                "attitude     roll %.3f  pitch %.3f  yaw %.3f deg\n",
                static_cast<unsigned long long>(samples), end.time_s - start.time_s,
                units::radToDeg(end.lat_rad), units::radToDeg(end.lon_rad), end.height_m, ned.x(), ned.y(),
                ned.z(), std::hypot(ned.x(), ned.y()), end.vel_n_m_s.x(), end.vel_n_m_s.y(), end.vel_n_m_s.z(),
                units::radToDeg(e.roll_rad), units::radToDeg(e.pitch_rad), units::radToDeg(e.yaw_rad));
  os << buf;
}
int runProcess(const std::vector<std::string>& argv, Io io) {
  const Args args(argv,
                  withInputOptions({"init-lla", "init-vel", "init-rpy", "output", "gravity", "method", "aiding", "imu",
                                    "rest-capture-s", "mount-rpy"}),
                  {"help", "height-hold", "smooth"});
  if (args.flag("help")) {
    io.out << processHelp() << '\n' << kInputOptionsHelp;
    return kExitOk;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one INPUT file");
  const std::string input = args.positional()[0];

  PipelineOptions options;
  const InitialStateDeg init = initialStateFrom(args, {}, "missing required option --init-lla");
  applyInitialState(init, options.initial);
  if (const auto g = args.value("gravity")) {
    const auto m = gravityModelFromString(*g);
    if (!m) throw UsageError("--gravity: expected wgs84 or seed, got '" + *g + "'");
    options.strapdown.gravity = *m;
  }
  if (const auto m = args.value("method")) {
    if (*m == "exact") options.strapdown.method = AttitudeMethod::Exact;
    else if (*m == "seed") options.strapdown.method = AttitudeMethod::Seed;
    else throw UsageError("--method: expected exact or seed, got '" + *m + "'");
  }
  options.strapdown.height_hold = args.flag("height-hold");
  const bool smooth = aidingOptionsFrom(args, options);
  const bool aided = options.aiding != AidingMode::None;
  mountOptionsFrom(args, options);

  const ReaderOptions ro = readerOptionsFrom(args);
  if (const int rc = refuseUnsafeOutputs("process", {input}, fileOutputs(args, {"output"}), io); rc >= 0) return rc;
  const auto axes = axesFrom(args);
  std::string error;
  auto reader = openReader(input, ro, error);
  if (!reader) {
    io.err << "strapdown process: " << error << '\n';
    return error.rfind("unknown format", 0) == 0 ? kExitUsage : kExitInput;
  }

  std::unique_ptr<NavCsvWriter> writer;
  if (const auto out = args.value("output")) {
    std::vector<std::string> extra;
    if (aided)
      extra = {"stationary", "zupt",          "statistic",     "threshold", "sigma_n_m",
               "sigma_e_m",  "sigma_d_m",     "sigma_yaw_deg", "corr_ne"};
    writer = std::make_unique<NavCsvWriter>(*out, extra);
    if (!writer->ok()) {
      io.err << "strapdown process: " << writer->error() << '\n';
      return kExitInput;
    }
  }

  ImuSample sample;
  std::uint64_t count = 0;
  std::unique_ptr<Pipeline> pipeline;
  NavState start;
  std::vector<PipelineOutput> kept;  // the whole run, for the smoother
  double gap_total_s = 0.0;
  auto emit = [&](const PipelineOutput& o) {
    gap_total_s += o.gap_before_s;
    if (smooth) kept.push_back(o);
    else if (writer) writer->write(o.nav, aided ? aidedColumns(o) : std::vector<double>{});
  };
  while (reader->next(sample)) {
    applyAxesOption(axes, sample);
    if (!pipeline) {
      options.initial.time_s = sample.time_s - sample.dt_s;
      pipeline = std::make_unique<Pipeline>(options);
      start = pipeline->current().nav;
      emit(pipeline->current());
    }
    for (const PipelineOutput& out : pipeline->push(sample)) emit(out);
    ++count;
  }
  if (pipeline) {
    for (const PipelineOutput& out : pipeline->finish()) emit(out);
    if (smooth && !pipeline->smooth(kept) && pipeline->gaps() > 0) {
      io.err << "strapdown process: --smooth: not across link gaps; the forward solution is written\n";
    }
    if (smooth) {
      for (const auto& o : kept) {
        if (writer) writer->write(o.nav, aidedColumns(o));
      }
    }
  }
  printReaderMessages(io.err, "strapdown process", *reader);
  // A failure leaves no solution file: the writer is dropped uncommitted (core/io/output_file.hpp).
  if (reader->stoppedOnError()) return kExitInput;
  if (!pipeline) {
    io.err << "strapdown process: " << input << ": no samples to process\n";
    return kExitInput;
  }
  if (writer && !writer->close()) {
    io.err << "strapdown process: " << writer->error() << '\n';
    return kExitInput;
  }
  if (reader->problems().count() > 0) {
    io.out << "rejected     " << reader->problems().count() << " input lines (see messages above)\n";
  }
  const PipelineOutput& last = smooth && !kept.empty() ? kept.back() : pipeline->current();
  printSummary(io.out, start, last.nav, count);
  if (pipeline->gaps() > 0) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "gaps         %zu, %.3f s in all (not integrated; the uncertainty grown across them)\n",
                  pipeline->gaps(), gap_total_s);
    io.out << buf;
  }
  if (aided) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "1-sigma      N %.3f m  E %.3f m  D %.3f m  yaw %.2f deg%s\n", last.sigma_pos_ned_m.x(),
                  last.sigma_pos_ned_m.y(), last.sigma_pos_ned_m.z(), units::radToDeg(last.sigma_yaw_rad),
                  smooth ? " (smoothed)" : "");
    io.out << buf;
  }
  if (args.has("mount-rpy")) io.out << "mount        " << mountDescription(pipeline->mountEstimate()) << '\n';
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("process", "run the strapdown pipeline over a recorded file and write the solution",
                  runProcess);

}  // namespace sd::cli
