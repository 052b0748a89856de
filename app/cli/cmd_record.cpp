// strapdown record: a headless live session. The same LiveController, worker, serial source and
// recorder as the GUI, so it writes the same run folder (docs/run-format.md). Ctrl-C (SIGINT) or
// SIGTERM ends it cleanly: the stream is stopped with 'G', the recorder drains and marks the run closed.

#include <QCoreApplication>
#include <QEventLoop>
#include <QTimer>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>

#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "core/io/run_format.hpp"
#include "core/io/run_reader.hpp"
#include "core/live/live_controller.hpp"
#include "core/nav/units.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown record --port PATH --output RUN [options]

Records a live session from a Crossbow DMU without the GUI: ping (R -> H), scaled mode (c -> C), stream
(C), reconnect on link loss. Writes the run folder RUN (run.json, samples.csv, raw.bin, raw_chunks.csv,
events.csv; see docs/run-format.md), flushed at least every second. Ctrl-C ends it cleanly.

options:
  --port PATH          serial device (/dev/ttyUSB0, a pseudo-terminal or a symlink to one) (required)
  --output RUN         run folder to create; must not exist (required)
  --baud N             38400 (default), 9600, 115200, ...
  --duration S         stop after S seconds of wall time (default: until Ctrl-C)
  --rate-range DEG_S   gyro range RR of the unit (default 100)
  --accel-range G      accelerometer range GR of the unit (default 2)
  --nominal-rate HZ    expected packet rate (default 207)
  --keep-accel-sign    do not negate accelerations (units that already report specific force)
  --polled             poll each packet with G instead of continuous mode
  --init-lla LAT,LON,H start position for the live solution and the run metadata (default 0,0,0)
  --init-rpy R,P,Y     start attitude in degrees (default 0,0,0)
  --quiet              no progress lines

examples:
  strapdown record --port /dev/ttyUSB0 --output runs/cart_0900 --init-lla 40.752169,-89.672332,250
  strapdown record --port /tmp/imu0 --output runs/emulated --duration 60 --quiet

exit codes: 0 recorded and closed; 1 the run could not be written; 2 usage error; 3 device or link
failure.
)";

// After a failed start (no port, no answer) the folder holds only an empty run; removing it lets the
// retry use the same name. Only the run's own files are removed, and the folder (unless it was there
// before, empty) only when that empties it.
bool removeEmptyRun(const std::string& dir, bool keep_folder) {
  ImuSample s;
  if (RunReader(dir).next(s)) return false;  // a sample was written: keep the run
  std::error_code ec;
  for (const char* name : {run_files::kSamples, run_files::kRaw, run_files::kRawChunks, run_files::kEvents,
                           run_files::kMetadata})
    std::filesystem::remove(std::filesystem::path(dir) / name, ec);
  return std::filesystem::is_empty(dir, ec) && (keep_folder || std::filesystem::remove(dir, ec));
}

std::atomic<int> g_stop_signal{0};
extern "C" void strapdownRecordOnStopSignal(int sig) { g_stop_signal.store(sig); }

int runRecord(const std::vector<std::string>& argv, Io io) {
  const Args args(argv,
                  {"port", "output", "baud", "duration", "rate-range", "accel-range", "nominal-rate", "init-lla",
                   "init-rpy"},
                  {"help", "keep-accel-sign", "polled", "quiet"});
  if (args.flag("help")) {
    io.out << kHelp;
    return kExitOk;
  }
  if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  live::SessionRequest request;
  request.kind = live::SessionRequest::Kind::Serial;
  request.serial.port = QString::fromStdString(args.required("port"));
  request.record_dir = args.required("output");
  request.serial.baud = static_cast<int>(args.integer("baud", 38400));
  if (request.serial.baud <= 0) throw UsageError("--baud: must be positive");
  request.serial.rate_range_deg_s = args.number("rate-range", 100.0);
  request.serial.accel_range_g = args.number("accel-range", 2.0);
  request.serial.nominal_rate_hz = args.number("nominal-rate", 207.0);
  request.serial.negate_accel = !args.flag("keep-accel-sign");
  request.serial.polled = args.flag("polled");
  const double duration_s = args.number("duration", 0.0);
  if (duration_s < 0.0) throw UsageError("--duration: must be positive");
  if (args.has("init-lla")) {
    const auto lla = args.numberList("init-lla", 3);
    request.pipeline.initial.lat_rad = units::degToRad(lla[0]);
    request.pipeline.initial.lon_rad = units::degToRad(lla[1]);
    request.pipeline.initial.height_m = lla[2];
  }
  if (args.has("init-rpy")) {
    const auto r = args.numberList("init-rpy", 3);
    request.pipeline.initial.setAttitude({units::degToRad(r[0]), units::degToRad(r[1]), units::degToRad(r[2])});
  }
  std::error_code ec;
  const bool folder_existed = std::filesystem::exists(request.record_dir, ec);
  if (folder_existed && !std::filesystem::is_empty(request.record_dir, ec)) {
    io.err << "strapdown record: " << request.record_dir << ": already exists (a run is never overwritten)\n";
    return kExitInput;
  }
  const bool quiet = args.flag("quiet");

  // One QCoreApplication per process: reuse the caller's (tests), else make one for this command.
  static int qt_argc = 1;
  static char qt_name[] = "strapdown";
  static char* qt_argv[] = {qt_name, nullptr};
  std::unique_ptr<QCoreApplication> own_app;
  if (!QCoreApplication::instance()) own_app = std::make_unique<QCoreApplication>(qt_argc, qt_argv);

  g_stop_signal.store(0);
  const auto old_int = std::signal(SIGINT, strapdownRecordOnStopSignal);
  const auto old_term = std::signal(SIGTERM, strapdownRecordOnStopSignal);

  QEventLoop loop;
  live::LiveController controller;
  QString error;
  bool got_samples = false;
  live::LiveHealth last;
  std::string last_message;
  std::int64_t last_progress_ns = live::steadyNowNs();
  QObject::connect(&controller, &live::LiveController::sessionError, &loop, [&](const QString& m) {
    if (error.isEmpty()) error = m;
    controller.stop();  // a device failure or a recording that cannot be written ends the command
  });
  QObject::connect(&controller, &live::LiveController::batchReady, &loop, [&](const live::LiveBatchPtr& b) {
    last = b->health;
    got_samples = got_samples || last.samples > 0;
    if (!quiet && !last.message.empty() && last.message != last_message) io.err << "record: " << last.message << '\n';
    last_message = last.message;
    if (!quiet && live::steadyNowNs() - last_progress_ns > 5'000'000'000LL) {
      last_progress_ns = live::steadyNowNs();
      char buf[200];
      std::snprintf(buf, sizeof buf, "record: %llu samples, %.1f Hz (nominal %.0f), lost %llu, checksum %llu\n",
                    static_cast<unsigned long long>(last.samples), last.measured_rate_hz, last.nominal_rate_hz,
                    static_cast<unsigned long long>(last.lost_packets),
                    static_cast<unsigned long long>(last.checksum_failures));
      io.err << buf;
    }
    if (b->final) loop.quit();
  });
  // Signals only set a flag; the event loop notices within 100 ms and stops the session normally.
  QTimer signal_poll;
  QObject::connect(&signal_poll, &QTimer::timeout, &loop, [&] {
    if (g_stop_signal.load() != 0) {
      g_stop_signal.store(0);
      if (!quiet) io.err << "record: stopping\n";
      controller.stop();
    }
  });
  signal_poll.start(100);
  QTimer duration_timer;
  duration_timer.setSingleShot(true);
  QObject::connect(&duration_timer, &QTimer::timeout, &loop, [&] { controller.stop(); });
  if (duration_s > 0.0) duration_timer.start(static_cast<int>(std::lround(duration_s * 1000.0)));

  controller.start(request);
  loop.exec();
  const bool stopped = controller.shutdown(5000);
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);

  RunInfo info = inspectRun(request.record_dir);
  if (!error.isEmpty() && !got_samples && removeEmptyRun(request.record_dir, folder_existed)) {
    io.err << "strapdown record: " << request.record_dir << ": nothing was recorded; the empty run was removed\n";
    info = RunInfo{};
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "run          %s (%s)\nsamples      %llu\nlost         %llu packets, %llu checksum failures, "
                "%llu resyncs, %llu link losses\n",
                request.record_dir.c_str(), info.valid ? info.state.c_str() : "not written",
                static_cast<unsigned long long>(last.samples), static_cast<unsigned long long>(last.lost_packets),
                static_cast<unsigned long long>(last.checksum_failures), static_cast<unsigned long long>(last.resyncs),
                static_cast<unsigned long long>(last.link_losses));
  if (!error.isEmpty()) {
    io.err << "strapdown record: " << error.toStdString() << '\n';
    if (info.valid) io.out << buf;
    const bool write_failure = error.startsWith(QStringLiteral("recording failed")) ||
                               error.contains(QStringLiteral("cannot create folder")) ||
                               error.contains(QStringLiteral("cannot open for writing"));
    return write_failure ? kExitInput : kExitDevice;
  }
  io.out << buf;
  if (!stopped || !info.valid || info.state != "closed") {
    io.err << "strapdown record: the run was not closed cleanly" << (last.message.empty() ? "" : ": ")
           << last.message << '\n';
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("record", "record a live session from a serial DMU into a run folder (headless)", runRecord);

}  // namespace sd::cli
