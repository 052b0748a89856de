// The whole window's memory over a real serial session (issue 7: "memory for a 1-hour session under
// 300 MB"). Not a Google Benchmark: it runs the real MainWindow, offscreen, connected through a
// pseudo-terminal to the real `strapdown emulate` (the demo run, looped), for MINUTES of wall time
// (the emulator streams at the device's 207 Hz, so an hour takes an hour). Then it changes the
// detector multiplier, which re-runs the whole session so far on the worker thread while the stream
// goes on, and waits until the re-run has caught up with the live data.
//
//   strapdown_bench_session [MINUTES=60]
//
// Prints the resident set (VmRSS) every 5 minutes and, at the end, the peak (VmHWM) before and after
// the re-run, with the samples kept and the history size. bench_plots' BM_SerialSessionMemory models
// the same in a minute, without the live stream.
#include <QApplication>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QTemporaryDir>
#include <QTimer>
#include <cstdio>
#include <cstdlib>

#include "ui/main_window.hpp"
#include "ui/session_model.hpp"
#include "ui/settings_panel.hpp"

namespace {

// A /proc/self/status field in MB (VmRSS, VmHWM).
double statusMB(const char* field) {
  QFile f(QStringLiteral("/proc/self/status"));
  if (!f.open(QIODevice::ReadOnly)) return 0.0;
  const QByteArray key = QByteArray(field) + ':';
  for (const QByteArray& line : f.readAll().split('\n'))
    if (line.startsWith(key)) return line.mid(key.size()).trimmed().split(' ').front().toDouble() / 1024.0;
  return 0.0;
}

void waitMs(int ms) {
  QEventLoop loop;
  QTimer::singleShot(ms, &loop, &QEventLoop::quit);
  loop.exec();
}

double historyMB(const sd::ui::MainWindow& w) {
  return static_cast<double>(w.session()->nav().bytes() + w.session()->raw().bytes()) / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  const double minutes = argc > 1 ? std::atof(argv[1]) : 60.0;
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QTemporaryDir dir;
  sd::ui::MainWindow w(false);
  w.setRunsFolder(dir.path() + QStringLiteral("/runs"));
  w.setCliPath(QStringLiteral(STRAPDOWN_CLI_PATH));
  w.show();
  QString error;
  if (!w.startEmulator(error)) {
    std::fprintf(stderr, "bench_session: %s\n", qPrintable(error));
    return 1;
  }
  QElapsedTimer clock;
  clock.start();
  while (w.source() != sd::ui::MainWindow::Source::Serial && clock.elapsed() < 20000) waitMs(100);
  if (w.source() != sd::ui::MainWindow::Source::Serial) {
    std::fprintf(stderr, "bench_session: the emulator did not connect\n");
    return 1;
  }
  std::printf("session started, VmRSS %.1f MB\n", statusMB("VmRSS"));
  const qint64 end_ms = static_cast<qint64>(minutes * 60e3);
  qint64 next_report = 5 * 60000;
  while (clock.elapsed() < end_ms) {
    waitMs(1000);
    if (clock.elapsed() >= next_report) {
      std::printf("%5.1f min: %zu samples, VmRSS %.1f MB, VmHWM %.1f MB, history %.1f MB\n", static_cast<double>(clock.elapsed()) / 60e3,
                  w.sessionSamples().size(), statusMB("VmRSS"), statusMB("VmHWM"), historyMB(w));
      std::fflush(stdout);
      next_report += 5 * 60000;
    }
  }
  const std::size_t samples = w.sessionSamples().size();
  const double hwm_before = statusMB("VmHWM"), rss_before = statusMB("VmRSS");
  // The operator changes a threshold: the whole session re-runs, then follows the stream.
  w.panel()->multiplierBox()->setValue(w.panel()->multiplierBox()->value() * 1.5);
  QElapsedTimer rerun;
  rerun.start();
  while (!(w.session()->job() < sd::ui::MainWindow::kLiveJobBase && w.session()->raw().size() >= samples) &&
         rerun.elapsed() < 120000)
    waitMs(20);
  const double rerun_s = static_cast<double>(rerun.elapsed()) / 1e3;
  waitMs(5000);  // the re-run follows the stream for a while
  std::printf(
      "after %.1f min: %zu samples (%.1f MB of samples), history %.1f MB; VmRSS %.1f MB, VmHWM %.1f MB; re-run caught up "
      "in %.1f s; after it VmRSS %.1f MB, VmHWM %.1f MB\n",
      minutes, samples, static_cast<double>(samples * sizeof(sd::ImuSample)) / 1e6, historyMB(w), rss_before,
      hwm_before, rerun_s, statusMB("VmRSS"), statusMB("VmHWM"));
  w.stopLive();
  waitMs(2000);
  return 0;
}
