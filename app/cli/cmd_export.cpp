// strapdown export: a run folder (or any supported file) -> Pipeline -> annotated CSV (+ metadata JSON).
// Rows are the input's own samples (no resampling); see docs/export.md.

#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>

#include "app/cli/aiding_options.hpp"
#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/export_outputs.hpp"
#include "app/cli/initial_state_options.hpp"
#include "app/cli/input_options.hpp"
#include "app/cli/detector_options.hpp"
#include "app/cli/mount_options.hpp"
#include "app/cli/output_check.hpp"
#include "core/io/export_run.hpp"
#include "core/io/export_track.hpp"
#include "core/io/mount_header.hpp"
#include "core/io/reader_factory.hpp"
#include "core/io/run_format.hpp"
#include "core/io/run_journal.hpp"
#include "core/io/run_reader.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/pipeline.hpp"
#include "core/sim/noise_figures.hpp"
#include "core/sim/presets.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown export RUN|FILE OUTPUTS... [options]
  OUTPUTS: any of --csv OUT.csv, --json META.json, --pdf REPORT.pdf, --png DIR, --svg DIR,
           --kml TRACK.kml, --gpx TRACK.gpx (at least one)

Processes a recorded run folder (or any IMU file `strapdown process` reads) through the pipeline once
and writes every output asked for from the same solution and the same --from/--to range. The CSV has
one row per input sample, at the original timestamps (no resampling). A commented header
('# ') lists the software version, the input, the settings, the initial state and the run's metadata
(device, decoder, calibration, thresholds, counters, annotations). Columns (units in every name):
  host_time_s (runs only), time_s (device time), dt_s, lat_deg, lon_deg, height_m,
  vel_n_m_s, vel_e_m_s, vel_d_m_s, roll_deg, pitch_deg, yaw_deg,
  sigma_n_m, sigma_e_m, sigma_d_m, sigma_yaw_deg (1-sigma), corr_ne (north-east error correlation;
  these five with --aiding only),
  stationary_flag, zupt_flag (0/1), detector_statistic, detector_threshold (dimensionless),
  gyro_x_rad_s .. gyro_z_rad_s, accel_x_m_s2 .. accel_z_m_s2 (specific force), temperature_c,
  event (annotation labels: a marker on its nearest sample, a range on every sample inside it)

outputs:
  --csv FILE           the annotated CSV ('-' for stdout)
  --json FILE          the run's metadata and annotations (run.json as the run keeps it)
  --pdf FILE           a report: summary table, attitude / velocity / position / north-east track
                       plots with the annotations drawn, calibration, detector settings, error budget
                       and health counters (needs the Qt build; runs headless)
  --png DIR, --svg DIR the report's plots as DIR/attitude, velocity, position, track .png or .svg
  --kml FILE, --gpx FILE  the track (one point per 0.1 s) with the annotations as placemarks/waypoints

options:
A run folder is processed as the window showed it: the start, calibration, aiding and detector
settings and annotations the operator entered (journal.jsonl, docs/run-format.md) are the defaults.

  --from T0, --to T1   only rows with device time_s in [T0, T1] s (the whole run is still processed)
  --columns LIST       comma-separated column names from the list above, in the order wanted
  --init-lla LAT,LON,H start position, degrees and metres (default: the run's journal, else its
                       run.json "initial"; required for a file)
  --init-vel VN,VE,VD  start velocity NED, m/s (default: the run's, else 0,0,0)
  --init-rpy R,P,Y     start attitude, degrees (default: the run's; for a file without it, roll and
                       pitch are levelled from the start rest as `process` does; the vehicle's with a
                       mount)
  --init-yaw Y         start yaw in degrees, with roll and pitch levelled from the start rest
  --gravity MODEL      wgs84 (default) or seed
  --height-hold        hold the start height
  --aiding MODE        none, zupt or zupt+nhc (default: the run's journal, else none)
  --smooth             with aiding: RTS smoothing over the whole run before writing
  --imu PRESET         with aiding: noise figures of a preset (default: measured from the still start)
  --rest-capture-s S   length of the still start (default 5)
  --input-columns NAMES  csv input: names replacing the file's header (--columns of `process`)
%MOUNT%
examples:
  strapdown export runs/2026-12-14_101500 --csv run.csv --json run_meta.json
  strapdown export runs/cart --csv stops.csv --aiding zupt+nhc --smooth --from 30 --to 90 \
      --columns time_s,lat_deg,lon_deg,vel_n_m_s,vel_e_m_s,stationary_flag,event
  strapdown export imu2_increments.txt --format increments --init-lla -32.83,-68.79,700 --csv out.csv
  strapdown export runs/cart --aiding zupt+nhc --pdf cart_report.pdf --png plots --kml cart.kml

exit codes: 0 done, 1 unreadable input, unwritable output, an output that is an input or lies inside a
run folder (checked before anything is written) or no sample in the time range,
2 usage error (unknown option or column, bad --from/--to, no output asked for, --pdf without Qt).
)";

std::string exportHelp() {
  std::string h = kHelp;
  h.replace(h.find("%MOUNT%"), 7, kMountOptionHelp);
  return h;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

// Writes `text` to `to` whole or not at all (core/io/output_file.hpp).
bool saveText(const std::string& to, const std::string& text, std::string& error) {
  OutputFile out;
  if (out.open(to, true) && out.check(std::fwrite(text.data(), 1, text.size(), out.get()) == text.size()) &&
      out.commit())
    return true;
  return error = out.error(), false;
}

// The gaps the pipeline met, as a "gaps" member added at the end of the JSON object `text`:
// [{"start_s", "end_s", "length_s"}] in device time.
bool addGaps(std::string& text, const std::vector<std::pair<double, double>>& gaps) {
  if (gaps.empty()) return true;
  const std::size_t close = text.find_last_of('}');
  if (close == std::string::npos) return false;
  std::string member = ",\n  \"gaps\": [";
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    member += std::string(i ? ", " : "") + "{\"start_s\": " + num(gaps[i].first) + ", \"end_s\": " + num(gaps[i].second) +
              ", \"length_s\": " + num(gaps[i].second - gaps[i].first) + "}";
  }
  member += "]\n";
  std::size_t end = close;
  while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == ' ')) --end;
  text = text.substr(0, end) + member + text.substr(close);
  return true;
}

bool readText(const std::string& from, std::string& text, std::string& error) {
  std::ifstream in(from, std::ios::binary);
  if (!in) return error = from + ": cannot open", false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

int runExport(const std::vector<std::string>& argv, Io io) {
  std::set<std::string> valued = withStationarityOptions(
      withInputOptions({"csv", "json", "pdf", "png", "svg", "kml", "gpx", "from", "to", "init-lla", "init-vel",
                        "init-rpy", "init-yaw", "gravity", "aiding", "imu", "rest-capture-s", "input-columns",
                        "mount-rpy"}));
  const Args args(argv, valued, {"help", "height-hold", "smooth"});
  if (args.flag("help")) {
    io.out << exportHelp() << '\n' << kInputOptionsHelp << '\n' << kStationarityOptionsHelp;
    return kExitOk;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one RUN folder or FILE");
  const std::string input = args.positional()[0];
  const std::optional<std::string> csv_path = args.value("csv");
  const auto pdf_path = args.value("pdf"), png_dir = args.value("png"), svg_dir = args.value("svg");
  const auto kml_path = args.value("kml"), gpx_path = args.value("gpx");
  const bool want_report = pdf_path || png_dir || svg_dir;
  const bool want_track = kml_path || gpx_path;
  if (!csv_path && !args.has("json") && !want_report && !want_track) {
    throw UsageError("nothing to write: give at least one of --csv, --json, --pdf, --png, --svg, --kml, --gpx");
  }
#ifndef STRAPDOWN_HAVE_REPORT
  if (want_report) throw UsageError("--pdf, --png and --svg need the Qt build of strapdown (built without Qt)");
#endif
  const double from_s = args.has("from") ? parseNumber(*args.value("from"), "--from") : -std::numeric_limits<double>::infinity();
  const double to_s = args.has("to") ? parseNumber(*args.value("to"), "--to") : std::numeric_limits<double>::infinity();
  if (std::isnan(from_s) || std::isnan(to_s) || !(from_s <= to_s)) throw UsageError("--from must not be after --to");

  PipelineOptions options;
  if (const auto g = args.value("gravity")) {
    const auto m = gravityModelFromString(*g);
    if (!m) throw UsageError("--gravity: expected wgs84 or seed, got '" + *g + "'");
    options.strapdown.gravity = *m;
  }
  options.strapdown.height_hold = args.flag("height-hold");
  ReaderOptions ro = readerOptionsFrom(args);
  ro.columns = args.value("input-columns").value_or("");

  // The run's metadata (initial state, annotations) when the input is a run folder.
  const bool is_run = isRunFolder(input);
  RunJsonContent meta;
  std::string error;
  if (std::error_code ec; !std::filesystem::exists(input, ec)) {
    io.err << "strapdown export: " << input << ": no such run folder or file\n";
    return kExitInput;
  }
  std::vector<OutputSpec> outputs = fileOutputs(args, {"csv", "json", "pdf", "kml", "gpx"});
  for (const char* dir : {"png", "svg"})
    if (const auto v = args.value(dir)) outputs.push_back({std::string("--") + dir, *v, true});
  if (const int rc = refuseUnsafeOutputs("export", {input}, outputs, io); rc >= 0) return rc;
  const std::string meta_path = input + "/" + run_files::kMetadata;
  // The journal (what the operator entered in the window) gives the defaults; options given here win.
  SessionJournal journal;
  if (is_run && !readRunSession(input, meta, journal, error)) {
    io.err << "strapdown export: " << error << '\n';
    return kExitInput;
  }
  for (const auto& p : journal.problems) io.err << "strapdown export: " << input << "/" << p << '\n';
  applyJournal(journal, options);
  const bool smooth = aidingOptionsFrom(args, options);
  stationarityOptionsFrom(args, options);  // as process: the profile's defaults, then the options given
  const bool aided = options.aiding != AidingMode::None;
  const std::string aiding_name = aidingModeName(options.aiding);
  InitialStateDeg init;
  const double meta_lla[3] = {meta.lat_deg, meta.lon_deg, meta.height_m};
  const double meta_rpy[3] = {meta.roll_deg, meta.pitch_deg, meta.yaw_deg};
  for (int k = 0; k < 3; ++k) {
    init.lla[k] = meta_lla[k];
    init.vel[k] = meta.vel_n_m_s[k];
    init.rpy[k] = meta_rpy[k];
  }
  init = initialStateFrom(args, init,
                          meta.has_initial ? ""
                          : is_run         ? "--init-lla is needed: " + meta_path + " has no initial position"
                                           : "--init-lla is needed for a file (only run folders carry a start position)");
  levelUnlessGiven(args, meta.has_initial, init, options);
  const bool levelled = options.level_from_rest;  // here, or by the run's journal (the window's choice)
  applyInitialState(init, options.initial);
  // A run keeps the mount it was recorded with; --mount-rpy overrides it.
  if (const JsonValue* m = meta.root.find("mount"); m && m->type == JsonValue::Type::Object) {
    options.mount = {units::degToRad(m->numberOr("roll_deg", 0.0)), units::degToRad(m->numberOr("pitch_deg", 0.0)),
                     units::degToRad(m->numberOr("yaw_deg", 0.0))};
  }
  mountOptionsFrom(args, options);
  const double* lla = init.lla;
  const double* vel = init.vel;
  const double* rpy = init.rpy;

  if (is_run) ro.format = "run";
  auto open = [&] { return openReader(input, ro, error); };

  // First pass: the sample times, so instant markers can go to their nearest sample.
  std::vector<double> times;
  std::vector<ImuSample> rest;  // the still start, for the report's error budget
  {
    auto reader = open();
    if (!reader) {
      io.err << "strapdown export: " << error << '\n';
      return error.rfind("unknown format", 0) == 0 ? kExitUsage : kExitInput;
    }
    ImuSample s;
    while (reader->next(s)) {
      if (!(s.dt_s > 0.0)) continue;  // the Pipeline ignores the others
      times.push_back(s.time_s);
      if (want_report && s.time_s - times.front() < options.rest_capture_s) rest.push_back(s);
    }
  }
  if (times.empty()) {
    io.err << "strapdown export: " << input << ": no samples to export\n";
    return kExitInput;
  }
  const std::vector<std::string> events = assignEvents(times, meta.annotations);

  std::vector<std::string> columns;
  if (const auto c = args.value("columns")) {
    std::stringstream ss(*c);
    for (std::string name; std::getline(ss, name, ',');) {
      if (!name.empty()) columns.push_back(name);
    }
    for (const auto& name : columns) {
      if (name == "host_time_s" && !is_run) throw UsageError("--columns: host_time_s needs a run folder (" + input + " has no host clock)");
    }
  } else {
    columns = defaultExportColumns(is_run, aided);
  }
  // Without --csv the writer only validates --columns (it opens nothing for an empty path).
  ExportCsvWriter writer(csv_path.value_or(""), columns);
  if (writer.error().rfind("unknown column", 0) == 0 || writer.error() == "no columns to write") {
    throw UsageError("--columns: " + writer.error());
  }
  if (csv_path && !writer.ok()) {
    io.err << "strapdown export: " << writer.error() << '\n';
    return kExitInput;
  }

  std::vector<std::string> comments = {
      "strapdown export, software version " + std::string(STRAPDOWN_VERSION) + ", exported " + utcNowIso8601(),
      "input = " + input + (is_run ? " (run folder)" : " (file, format " + ro.format + ")"),
      "settings.aiding = " + aiding_name + (smooth ? " (RTS smoothed)" : ""),
      std::string("settings.gravity = ") + (options.strapdown.gravity == GravityModel::Seed ? "seed" : "wgs84") +
          (options.strapdown.height_hold ? ", height hold" : ""),
      "settings.rest_capture_s = " + num(options.rest_capture_s) + " (detector thresholds and noise from the still start)",
      "settings.zupt_lookahead_s = " + num(options.zupt_lookahead_s),
      mountHeaderLine(options.mount, options.aiding_options.estimate_mount),
      axesHeaderLine(ro.axes),
      "settings.time_range_s = [" + num(from_s) + ", " + num(to_s) + "]",
      "initial.lat_deg,lon_deg,height_m = " + num(lla[0]) + ", " + num(lla[1]) + ", " + num(lla[2]),
      "initial.vel_n_m_s = " + num(vel[0]) + ", " + num(vel[1]) + ", " + num(vel[2]),
      levelled ? "initial.roll_deg,pitch_deg = levelled from the start rest; yaw_deg = " + num(rpy[2])
               : "initial.roll_deg,pitch_deg,yaw_deg = " + num(rpy[0]) + ", " + num(rpy[1]) + ", " + num(rpy[2]),
      "calibration.gyro_bias_rad_s = " + num(options.gyro_bias_rad_s.x()) + ", " + num(options.gyro_bias_rad_s.y()) +
          ", " + num(options.gyro_bias_rad_s.z()) + " (subtracted from every sample" +
          (journal.calibration_applied ? ", from the run's journal)" : ")"),
      "calibration.accel_bias_m_s2 = " + num(options.accel_bias_m_s2.x()) + ", " + num(options.accel_bias_m_s2.y()) +
          ", " + num(options.accel_bias_m_s2.z()),
      "yaw convention: heading from north, clockwise positive (NED, body FRD), degrees in [0, 360)",
      "units: SI and degrees as named; body FRD, navigation NED; accel is specific force; flags 0/1; "
      "detector statistic and threshold dimensionless; event = annotation labels"};
  if (is_run) {
    std::vector<std::string> lines;
    for (const auto& [key, value] : meta.root.members) {
      if (key != "annotations") flattenJson(value, "run." + key, lines);
    }
    comments.insert(comments.end(), lines.begin(), lines.end());
    for (const auto& a : meta.annotations) {
      comments.push_back("annotation = " + num(a.start_s) + (a.end_s > a.start_s ? ".." + num(a.end_s) : "") + " s: " + a.label);
    }
  }
  if (csv_path) writer.writeHeader(comments);

  // Second pass: process, matching each final output to its sample (one output per sample, in order).
  struct Pending {
    ImuSample sample;
    double host_time_s;
    std::size_t index;
  };
  auto reader = open();
  if (!reader) {
    io.err << "strapdown export: " << error << '\n';
    return kExitInput;
  }
  std::deque<Pending> queue;
  std::vector<Pending> kept_samples;
  std::vector<PipelineOutput> kept;  // for the smoother: the initial output first
  std::unique_ptr<Pipeline> pipeline;
  std::uint64_t rows = 0;
  ExportExtras extras;
  std::vector<std::pair<double, double>> gaps;  // device time [start, end] of each gap in range
  auto emitRow = [&](const Pending& p, const PipelineOutput& o) {
    if (p.sample.time_s < from_s || p.sample.time_s > to_s) return;
    if (o.gap_before_s > 0.0) {
      const double end_s = p.sample.time_s - (p.sample.dt_s - o.gap_before_s);
      gaps.emplace_back(end_s - o.gap_before_s, end_s);
    }
    if (csv_path) writer.write({&p.sample, p.host_time_s, &o, &events[p.index]});
    extras.add(o, pipeline->options().initial, want_report, want_track);
    ++rows;
  };
  auto take = [&](const std::vector<PipelineOutput>& outs) {
    for (const auto& o : outs) {
      if (queue.empty()) break;
      if (smooth) {
        kept.push_back(o);
        kept_samples.push_back(queue.front());
      } else {
        emitRow(queue.front(), o);
      }
      queue.pop_front();
    }
  };
  ImuSample s;
  std::size_t index = 0;
  auto* run_reader = dynamic_cast<RunReader*>(reader.get());
  while (reader->next(s)) {
    if (!(s.dt_s > 0.0)) continue;
    if (!pipeline) {
      options.initial.time_s = s.time_s - s.dt_s;
      pipeline = std::make_unique<Pipeline>(options);
      if (smooth) kept.push_back(pipeline->current());
    }
    if (index >= times.size()) break;  // the file grew between the passes
    queue.push_back({s, run_reader ? run_reader->lastHostTime() : std::nan(""), index++});
    take(pipeline->push(s));
  }
  if (pipeline) take(pipeline->finish());
  if (pipeline && levelled) {  // the JSON gives the levelled start (the vehicle's with a mount)
    const EulerAngles e = eulerFromDcm(pipeline->initialOutput().nav.C_n_b);
    init.rpy[0] = units::radToDeg(e.roll_rad);
    init.rpy[1] = units::radToDeg(e.pitch_rad);
  }
  if (smooth && pipeline) {
    pipeline->smooth(kept);
    for (std::size_t i = 0; i < kept_samples.size(); ++i) emitRow(kept_samples[i], kept[i + 1]);
  }
  printReaderMessages(io.err, "strapdown export", *reader);
  // A failure leaves no CSV: the writer is dropped uncommitted (core/io/output_file.hpp).
  if (reader->stoppedOnError()) return kExitInput;
  if (rows == 0) {
    io.err << "strapdown export: " << input << ": no samples with time_s in [" << num(from_s) << ", " << num(to_s)
           << "] (the input covers " << num(times.front()) << " .. " << num(times.back()) << " s)\n";
    return kExitInput;
  }
  if (csv_path && !writer.close()) {
    io.err << "strapdown export: " << writer.error() << '\n';
    return kExitInput;
  }
  // The metadata after the CSV: a failed CSV leaves neither.
  if (const auto json = args.value("json")) {
    bool ok = true;
    std::string text;
    if (is_run && !journal.present) {
      ok = readText(meta_path, text, error);
    } else if (is_run) {
      // run.json with the journal folded in: what the session ended with, not only what it began with.
      text = jsonToText(meta.root) + '\n';
    } else {
      std::ostringstream out;
      out << "{\n  \"format\": \"strapdown-export\",\n  \"software_version\": \"" << STRAPDOWN_VERSION
          << "\",\n  \"source_file\": " << jsonQuote(input)
          << ",\n  \"initial\": {\"lat_deg\": " << num(lla[0]) << ", \"lon_deg\": " << num(lla[1]) << ", \"height_m\": "
          << num(lla[2]) << ", \"vel_n_m_s\": [" << num(vel[0]) << ", " << num(vel[1]) << ", " << num(vel[2])
          << "], \"roll_deg\": " << num(rpy[0]) << ", \"pitch_deg\": " << num(rpy[1]) << ", \"yaw_deg\": " << num(rpy[2])
          << "},\n  \"mount\": " << mountJsonSection(options.mount, options.aiding_options.estimate_mount)
          << ",\n  \"axes\": " << jsonQuote(args.value("axes").value_or("x,y,z"))
          << ",\n  \"annotations\": []\n}\n";
      text = out.str();
    }
    if (ok && !addGaps(text, gaps)) ok = (error = meta_path + ": not a JSON object", false);
    ok = ok && saveText(*json, text, error);
    if (!ok) {
      io.err << "strapdown export: " << error << '\n';
      return kExitInput;
    }
  }

  io.out << "exported     " << rows << " rows of " << times.size() << " samples" << (csv_path ? " to " + *csv_path : "")
         << "\nannotations  " << meta.annotations.size() << "\n";
  if (args.has("mount-rpy")) io.out << "mount        " << mountDescription(pipeline->mountEstimate()) << '\n';

  // Track and report outputs from the same rows.
  std::vector<ExportAnnotation> in_range;
  for (const auto& a : meta.annotations) {
    if (a.end_s >= from_s && a.start_s <= to_s) in_range.push_back(a);
  }
  TrackOptions track_options;
  track_options.name = std::filesystem::path(input).filename().string();
  if (kml_path && !writeKml(*kml_path, extras.track, in_range, track_options, error)) {
    io.err << "strapdown export: " << error << '\n';
    return kExitInput;
  }
  if (gpx_path && !writeGpx(*gpx_path, extras.track, in_range, track_options, error)) {
    io.err << "strapdown export: " << error << '\n';
    return kExitInput;
  }
  if (kml_path) io.out << "track        " << *kml_path << '\n';
  if (gpx_path) io.out << "track        " << *gpx_path << '\n';
#ifdef STRAPDOWN_HAVE_REPORT
  if (want_report) {
    const report::ReportInputs ri{input,   is_run,   ro.format, meta,   *pipeline, aiding_name, smooth,
                          rest,    in_range, reader->problems().count(), reader->warnings().count(),
                          times.size(), from_s, to_s};
    report::ReportData data = report::buildReportData(ri, *extras.collector);
    report::GuiAppScope gui;
    if (!gui.ok()) {
      io.err << "strapdown export: the report needs a QGuiApplication (another Qt application object exists)\n";
      return kExitInput;
    }
    QString qerror;
    if (pdf_path) {
      if (!report::writePdfReport(data, QString::fromStdString(*pdf_path), &qerror)) {
        io.err << "strapdown export: " << qerror.toStdString() << '\n';
        return kExitInput;
      }
      io.out << "report       " << *pdf_path << '\n';
    }
    for (const auto& [dir, format] : {std::pair{png_dir, report::ImageFormat::Png}, std::pair{svg_dir, report::ImageFormat::Svg}}) {
      if (!dir) continue;
      QStringList written;
      if (!report::writePlotImages(data, QString::fromStdString(*dir), format, &written, &qerror)) {
        io.err << "strapdown export: " << qerror.toStdString() << '\n';
        return kExitInput;
      }
      io.out << "plots        " << written.join(QStringLiteral(", ")).toStdString() << '\n';
    }
  }
#endif
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("export", "process a run (or file) and write an annotated CSV and its metadata JSON", runExport);

}  // namespace sd::cli
