// strapdown process: reader -> Pipeline -> solution CSV, with a summary on stdout.

#include <cmath>
#include <cstdio>
#include <ostream>

#include "app/cli/aiding_options.hpp"
#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/detector_options.hpp"
#include "app/cli/initial_state_options.hpp"
#include "app/cli/input_options.hpp"
#include "app/cli/mount_options.hpp"
#include "app/cli/output_check.hpp"
#include "core/io/nav_csv_writer.hpp"
#include "core/io/reader_factory.hpp"
#include "core/io/run_format.hpp"
#include "core/io/run_journal.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/pipeline.hpp"
#include "core/sim/noise_figures.hpp"
#include "core/sim/presets.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown process INPUT --init-lla LAT,LON,H [options]
       strapdown process RUN [options]

Runs the strapdown pipeline over a recorded IMU file and writes one CSV row per sample (plus the
initial state as the first row):
  time_s,lat_deg,lon_deg,height_m,vel_n_m_s,vel_e_m_s,vel_d_m_s,roll_deg,pitch_deg,yaw_deg

A run folder is processed as the window showed it: its journal (journal.jsonl: the start, calibration,
aiding and detector settings the operator entered; docs/run-format.md), else its run.json "initial",
gives the defaults; the options below override them.

options:
  --init-lla LAT,LON,H start position: degrees, degrees, metres above the WGS-84 ellipsoid (required
                       for a file; a run folder's own start is the default)
  --init-vel VN,VE,VD  start velocity in NED, m/s (default 0,0,0)
  --init-rpy R,P,Y     start roll, pitch, yaw in degrees (the vehicle's with a mount); without it roll
                       and pitch are levelled from the start rest, and yaw comes from --init-yaw, else
                       gyrocompassing when feasible, else 0 (with a notice)
  --init-yaw Y         start yaw in degrees, with roll and pitch levelled from the start rest
  --output FILE        solution CSV ('-' for stdout); without it only the summary is printed
  --gravity MODEL      wgs84 (Somigliana with height term, default) or seed (the 2003 report's formula)
  --method NAME        exact (coning/sculling, default) or seed (first-order DCM update)
  --height-hold        hold the start height (a cart on level ground)
  --aiding MODE        none (pure INS, default), zupt (zero-velocity and zero-angular-rate updates at
                       the stops the detector finds), zupt+nhc (also no side-slip while rolling)
  --smooth             with aiding: a backward (RTS) pass over the whole run before writing
  --imu PRESET         with aiding: noise figures of a simulator preset (imu300cc, adis16488, ideal);
                       default: measured from the first rest-capture-s seconds, which must be still
  --rest-capture-s S   the declared still start (default 5 s, its longest): noise figures, thresholds
                       and levelling come from it; it ends at the first motion and only its still part
                       counts; under 1 s still is refused where levelling or noise figures need it
%MOUNT%
With aiding the output adds the columns
  stationary,zupt,statistic,threshold,sigma_n_m,sigma_e_m,sigma_d_m,sigma_yaw_deg,corr_ne
  (corr_ne: correlation of the north and east errors, for the horizontal error ellipse)

examples:
  strapdown process imu2_increments.txt --format increments \
      --init-lla -32.8307739996,-68.7927820001,700 --init-vel 0.019319,-0.005176,0 \
      --init-rpy 0,0,345 --output solution.csv
  strapdown process cart.txt --init-lla 40.75,-89.67,250 --aiding zupt+nhc --smooth --output cart.csv
  strapdown process short_walk.csv --axes x,-y,-z --profile foot --aiding zupt --smooth \
      --init-lla 51.45,-2.6,0 --output walk.csv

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
// Path length, 3-D closure and ZUPTs of what was written (the smoothed run with --smooth).
struct RunTally {
  bool have = false;
  NavState last;
  double path_m = 0.0;
  std::uint64_t zupt_samples = 0, stops = 0;
  bool in_stop = false;
  void add(const PipelineOutput& o) {
    if (have) path_m += nedFromGeodetic(o.nav.position(), last.position()).norm();
    last = o.nav;
    have = true;
    if (o.zupt) ++zupt_samples;
    if (o.zupt && !in_stop) ++stops;
    in_stop = o.zupt;
  }
  void print(std::ostream& os, const NavState& start, const NavState& end, bool aided, bool smooth) const {
    char buf[256];
    std::snprintf(buf, sizeof buf, "3-D          %.3f m from the start, path %.3f m%s\n",
                  nedFromGeodetic(end.position(), start.position()).norm(), path_m, smooth ? " (smoothed)" : "");
    os << buf;
    if (aided) {
      std::snprintf(buf, sizeof buf, "zupt         %llu stops, %llu samples\n", static_cast<unsigned long long>(stops),
                    static_cast<unsigned long long>(zupt_samples));
      os << buf;
    }
  }
};

// What the start rest was and what was done with it; an exit code when the run must stop, else -1.
int reportRest(Io io, const std::string& input, const Pipeline& p) {
  const RestReport& r = p.restReport();
  if (!r.ended) return -1;
  char buf[768];
  if (r.refused) {
    std::snprintf(buf, sizeof buf,
                  "strapdown process: %s: the start is not still: %.2f s of the %.2g s declared rest are still%s%s; "
                  "%s need at least %.2g s still: start the recording at rest, or give --init-rpy%s\n",
                  input.c_str(), r.still_s, r.declared_s, r.reason.empty() ? "" : " (", r.reason.empty() ? "" : (r.reason + ")").c_str(),
                  p.options().level_from_rest ? "levelling and noise figures" : "the noise figures",
                  p.options().min_rest_s, p.options().aiding != AidingMode::None ? " and --imu PRESET" : "");
    io.err << buf;
    return kExitInput;
  }
  if (r.motion) {
    std::snprintf(buf, sizeof buf, "strapdown process: notice: start rest cut to its still %.2f s of %.2g s declared (%s)\n",
                  r.still_s, r.declared_s, r.reason.c_str());
    io.err << buf;
  }
  if (!r.motion && r.still_s < r.declared_s - 0.5) {
    std::snprintf(buf, sizeof buf, "strapdown process: notice: the input ended inside the declared rest: %.2f s of %.2g s used\n",
                  r.still_s, r.declared_s);
    io.err << buf;
  }
  if (!r.gravity_advice.empty()) io.err << "strapdown process: warning: " << r.gravity_advice << '\n';
  if (r.levelled) {
    std::snprintf(buf, sizeof buf, "levelled     roll %.3f  pitch %.3f  yaw %.3f deg from the %.2f s start rest: %s\n",
                  units::radToDeg(r.attitude.roll_rad), units::radToDeg(r.attitude.pitch_rad),
                  units::radToDeg(r.attitude.yaw_rad), r.still_s, r.levelling.c_str());
    io.out << buf;
    if (!p.options().user_yaw && r.levelling.find("gyrocompass accepted") == std::string::npos)
      io.err << "strapdown process: notice: yaw starts at 0 (no --init-yaw given, no gyrocompass)\n";
  } else if (p.options().level_from_rest) {
    io.err << "strapdown process: warning: not levelled: " << r.levelling << '\n';
  } else if (r.tilt_vs_initial_rad > units::degToRad(5.0)) {
    std::snprintf(buf, sizeof buf,
                  "strapdown process: warning: gravity at the start rest is %.1f deg away from what --init-rpy "
                  "implies (leave --init-rpy out to level from the rest)\n",
                  units::radToDeg(r.tilt_vs_initial_rad));
    io.err << buf;
  }
  return -1;
}

int runProcess(const std::vector<std::string>& argv, Io io) {
  const Args args(argv,
                  withStationarityOptions(withInputOptions({"init-lla", "init-vel", "init-rpy", "init-yaw", "output",
                                                            "gravity", "method", "aiding", "imu", "rest-capture-s",
                                                            "mount-rpy"})),
                  {"help", "height-hold", "smooth"});
  if (args.flag("help")) {
    io.out << processHelp() << '\n' << kInputOptionsHelp << '\n' << kStationarityOptionsHelp;
    return kExitOk;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one INPUT file");
  const std::string input = args.positional()[0];

  PipelineOptions options;
  InitialStateDeg defaults;
  bool run_attitude = false;  // a run folder's own start attitude (the operator's) is used, not levelled
  std::string missing_lla = "missing required option --init-lla";
  if (isRunFolder(input)) {
    RunJsonContent meta;
    SessionJournal journal;
    std::string error;
    if (!readRunSession(input, meta, journal, error)) {
      io.err << "strapdown process: " << error << '\n';
      return kExitInput;
    }
    for (const auto& p : journal.problems) io.err << "strapdown process: " << input << "/" << p << '\n';
    applyJournal(journal, options);
    if (meta.has_initial) {
      missing_lla.clear();
      run_attitude = true;
      const double lla[3] = {meta.lat_deg, meta.lon_deg, meta.height_m}, rpy[3] = {meta.roll_deg, meta.pitch_deg, meta.yaw_deg};
      for (int k = 0; k < 3; ++k) {
        defaults.lla[k] = lla[k];
        defaults.vel[k] = meta.vel_n_m_s[k];
        defaults.rpy[k] = rpy[k];
      }
    } else {
      missing_lla = "--init-lla is needed: " + input + " records no start position";
    }
  }
  InitialStateDeg init = initialStateFrom(args, defaults, missing_lla);
  levelUnlessGiven(args, run_attitude, init, options);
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
  stationarityOptionsFrom(args, options);
  const bool aided = options.aiding != AidingMode::None;
  mountOptionsFrom(args, options);

  const ReaderOptions ro = readerOptionsFrom(args);
  if (const int rc = refuseUnsafeOutputs("process", {input}, fileOutputs(args, {"output"}), io); rc >= 0) return rc;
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
  bool smoothed = false;
  RunTally tally;
  auto write = [&](const PipelineOutput& o) {
    gap_total_s += o.gap_before_s;
    if (smooth) kept.push_back(o);
    else if (writer) writer->write(o.nav, aided ? aidedColumns(o) : std::vector<double>{});
    if (!smooth) tally.add(o);
  };
  // The first row is the start state, levelled once the start rest has ended (outputs wait for it).
  bool started = false;
  auto emit = [&](const std::vector<PipelineOutput>& outs) {
    if (!started && !outs.empty()) {
      started = true;
      start = pipeline->initialOutput().nav;
      write(pipeline->initialOutput());
      if (const int rc = reportRest(io, input, *pipeline); rc >= 0) return rc;
    }
    for (const PipelineOutput& out : outs) write(out);
    return -1;
  };
  while (reader->next(sample)) {
    if (!pipeline) {
      options.initial.time_s = sample.time_s - sample.dt_s;
      pipeline = std::make_unique<Pipeline>(options);
      start = pipeline->current().nav;
    }
    if (const int rc = emit(pipeline->push(sample)); rc >= 0) return rc;
    ++count;
  }
  if (pipeline) {
    if (const int rc = emit(pipeline->finish()); rc >= 0) return rc;
    smoothed = smooth && pipeline->smooth(kept);
    if (smooth && !smoothed) {
      io.err << "strapdown process: --smooth: the smoother does not cover every output; the forward solution is "
                "written\n";
    }
    if (smooth) {
      for (const auto& o : kept) {
        if (writer) writer->write(o.nav, aidedColumns(o));
        tally.add(o);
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
  if (pipeline->bridgedSamples() > 0) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "dropped      %zu samples in %zu holes, bridged by interpolation (shorter than a gap)\n",
                  pipeline->bridgedSamples(), pipeline->bridgedHoles());
    io.out << buf;
  }
  tally.print(io.out, start, last.nav, aided, smoothed);
  if (aided) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "1-sigma      N %.3f m  E %.3f m  D %.3f m  yaw %.2f deg%s\n", last.sigma_pos_ned_m.x(),
                  last.sigma_pos_ned_m.y(), last.sigma_pos_ned_m.z(), units::radToDeg(last.sigma_yaw_rad),
                  smoothed ? " (smoothed)" : "");
    io.out << buf;
  }
  if (args.has("mount-rpy")) io.out << "mount        " << mountDescription(pipeline->mountEstimate()) << '\n';
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("process", "run the strapdown pipeline over a recorded file and write the solution",
                  runProcess);

}  // namespace sd::cli
