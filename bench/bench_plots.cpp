// The plots of the operator's window over a 1-hour 207 Hz history (745,200 samples a channel),
// offscreen, at the window's default size (1600 x 1000): every time plot (attitude, yaw, velocity,
// position with the 1-sigma lines, rates, accelerations, detector statistic with stationary
// shading) and the N-E track. Targets (issue 7): <= 10 ms to refresh and paint every plot, an event
// loop that never stalls more than 50 ms while streaming at 207 Hz, < 300 MB for the session.
// The history is synthetic (smooth motion plus noise, aided so the sigma lines exist, stationary
// stretches): what matters is its size. Report CPU-time medians of repetitions:
//   strapdown_bench_plots --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>

#include <QApplication>
#include <QElapsedTimer>
#include <QEvent>
#include <QEventLoop>
#include <QImage>
#include <QPainter>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/nav/imu_sample.hpp"
#include "core/nav/units.hpp"
#include "ui/main_window.hpp"
#include "ui/plot/time_axis.hpp"
#include "ui/plot/time_plot.hpp"
#include "ui/plot/track_view.hpp"
#include "ui/sample_log.hpp"
#include "ui/session_model.hpp"

namespace {

constexpr double kRate_hz = 207.0;
constexpr std::size_t kSamples = 3600 * 207;
constexpr std::size_t kFrameSamples = 7;  // 207 Hz / 30 frames a second

struct Fixture {
  std::unique_ptr<QApplication> app;
  std::unique_ptr<sd::ui::MainWindow> win;
  sd::ui::RunInfo info;
  std::size_t next = 0;  // next sample index to stream
  quint64 job = 1;       // the model's run that stream() appends to
  unsigned state = 1u;
  QImage image;          // the paint target, reused (as a backing store is)

  double noise() {
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / 16777216.0 - 0.5;
  }
  // Samples [next, next + n) into the model as one batch (the worker's path).
  void stream(std::size_t n) {
    sd::ui::SessionBatch b;
    b.outputs.reserve(n);
    b.rates.reserve(n);
    for (std::size_t k = next; k < next + n; ++k) {
      const double t = static_cast<double>(k) / kRate_hz;
      sd::PipelineOutput o;
      o.nav = sd::NavState{};
      o.nav.time_s = t;
      o.nav.lat_rad = info.origin.lat_rad + 1e-6 * std::sin(t / 60.0);
      o.nav.lon_rad = info.origin.lon_rad + 1e-6 * std::cos(t / 45.0);
      o.nav.height_m = 250.0 + 0.01 * noise();
      o.nav.vel_n_m_s = {std::sin(t / 10.0), std::cos(t / 13.0), 0.01 * noise()};
      o.nav.setAttitude({0.01 * noise(), 0.01 * noise(), 0.1 * t});
      o.sigma_pos_ned_m = Eigen::Vector3d(0.05, 0.05, 0.1) * (1.0 + 0.001 * t);
      o.sigma_yaw_rad = 0.01;
      o.detection.statistic = 1.0 + std::abs(10.0 * std::sin(t / 7.0)) + noise();
      o.detection.threshold = 2.45;
      o.stationary = o.detection.statistic < 2.45;
      b.outputs.push_back(o);
      b.rates.push_back({t, Eigen::Vector3d(noise(), noise(), 0.1 + noise()) * 0.01,
                         Eigen::Vector3d(noise(), noise(), -9.8 + noise())});
    }
    next += n;
    win->session()->append(job, b);
  }
  // Paints every plot widget into the image at its place in the window (what the backing store gets).
  void paintPlots() {
    QPainter p(&image);
    for (sd::ui::TimePlot* plot : win->plots()) static_cast<QWidget*>(plot)->render(&p, plot->mapTo(win.get(), QPoint(0, 0)));
    auto* track = win->findChild<sd::ui::TrackView*>();
    static_cast<QWidget*>(track)->render(&p, track->mapTo(win.get(), QPoint(0, 0)));
  }
  double historyMB() const {
    return static_cast<double>(win->session()->nav().bytes() + win->session()->raw().bytes()) / 1e6;
  }
};

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double peakRssMB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
}

Fixture& fixture() {
  static int argc = 1;
  static char name[] = "bench_plots";
  static char* argv[] = {name, nullptr};
  static Fixture f = [] {
    Fixture x;
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
    x.app = std::make_unique<QApplication>(argc, argv);
    x.win = std::make_unique<sd::ui::MainWindow>(false);  // its default size: 1600 x 1000
    x.win->show();
    x.info.origin = {sd::units::degToRad(40.0), sd::units::degToRad(-89.0), 250.0};
    x.info.rate_hz = kRate_hz;
    x.info.samples = kSamples;
    x.info.aided = true;
    x.win->session()->beginRun(1, x.info);
    // The run stays open (no endRun): the streaming cases append to it, as a live session does.
    while (x.next < kSamples) x.stream(207 * 60);  // one minute a batch, as the worker sends it
    x.win->refreshPlots();
    QApplication::processEvents();
    x.image = QImage(x.win->size(), QImage::Format_ARGB32_Premultiplied);
    return x;
  }();
  return f;
}

void memoryCounters(benchmark::State& state, const Fixture& f) {
  state.counters["history_MB"] = f.historyMB();
  state.counters["peak_rss_MB"] = peakRssMB();
  state.counters["samples"] = static_cast<double>(f.win->session()->nav().size());
}

// The live case: one frame's new samples, whole run visible (the extent grows every frame, so every
// plot changes), refresh and paint every plot.
void BM_FrameStreamingFullHour(benchmark::State& state) {
  Fixture& f = fixture();
  f.win->timeAxis()->showAll();
  for (auto _ : state) {
    f.stream(kFrameSamples);
    f.win->refreshPlots();
    f.paintPlots();
  }
  memoryCounters(state, f);
}
BENCHMARK(BM_FrameStreamingFullHour)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same frame without the paint (reduction, axes, overlays, readouts).
void BM_RefreshStreamingFullHour(benchmark::State& state) {
  Fixture& f = fixture();
  f.win->timeAxis()->showAll();
  for (auto _ : state) {
    f.stream(kFrameSamples);
    f.win->refreshPlots();
  }
}
BENCHMARK(BM_RefreshStreamingFullHour)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// A 60 s window panned by 1 s each frame, as when scrolling through the run: refresh and paint.
void BM_FramePanning60s(benchmark::State& state) {
  Fixture& f = fixture();
  double t0 = 600.0;
  for (auto _ : state) {
    f.win->timeAxis()->setRange(t0, t0 + 60.0);
    f.win->refreshPlots();
    f.paintPlots();
    t0 += 1.0;
  }
  f.win->timeAxis()->showAll();
}
BENCHMARK(BM_FramePanning60s)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Painting alone (the plots as the last frame left them).
void BM_PaintPlots(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) f.paintPlots();
}
BENCHMARK(BM_PaintPlots)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Nothing new, same range: refresh skips every plot's reduction (no paint: nothing to repaint).
void BM_RefreshUnchanged(benchmark::State& state) {
  Fixture& f = fixture();
  f.win->timeAxis()->showAll();
  f.win->refreshPlots();
  for (auto _ : state) f.win->refreshPlots();
}
BENCHMARK(BM_RefreshUnchanged)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// For reference: streaming frame plus a grab of the whole window (docks, panels, horizon too).
void BM_FrameStreamingGrabWindow(benchmark::State& state) {
  Fixture& f = fixture();
  f.win->timeAxis()->showAll();
  for (auto _ : state) {
    f.stream(kFrameSamples);
    f.win->refreshPlots();
    benchmark::DoNotOptimize(f.win->grab());
  }
}
BENCHMARK(BM_FrameStreamingGrabWindow)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Event-loop stall while streaming: the real event loop runs for 10 s; a 20 ms timer appends the
// samples due at 207 Hz (the live controller's batch rate), the window's own 33 ms frame timer
// redraws, the offscreen backing store paints. A 1 ms precise timer records the gap between its
// firings: the longest the loop was away. On a shared machine most of a long wall-clock gap is the
// thread waiting for a core, so each gap's thread CPU time is recorded too: the loop's own work.
// Counters: max and p99 gap [ms], wall and CPU; plot repaints a second.
class PaintCounter : public QObject {
 public:
  int paints = 0;
  bool eventFilter(QObject*, QEvent* e) override {
    if (e->type() == QEvent::Paint) ++paints;
    return false;
  }
};

void BM_StreamStall(benchmark::State& state) {
  Fixture& f = fixture();
  f.win->timeAxis()->showAll();
  constexpr int kRun_ms = 10000;
  std::vector<double> gaps_ms, cpu_gaps_ms;
  int paints = 0;
  for (auto _ : state) {
    PaintCounter counter;
    f.win->plots().front()->viewport()->installEventFilter(&counter);
    gaps_ms.clear();
    cpu_gaps_ms.clear();
    QElapsedTimer clock;
    clock.start();
    const std::size_t first = f.next;
    QTimer feed;
    feed.setInterval(20);
    QObject::connect(&feed, &QTimer::timeout, [&] {
      const auto due = first + static_cast<std::size_t>(static_cast<double>(clock.elapsed()) * 1e-3 * kRate_hz);
      if (due > f.next) f.stream(due - f.next);
    });
    QTimer tick;
    tick.setTimerType(Qt::PreciseTimer);
    tick.setInterval(1);
    qint64 last_ns = clock.nsecsElapsed();
    double last_cpu_ms = threadCpuMs();
    QObject::connect(&tick, &QTimer::timeout, [&] {
      const qint64 now = clock.nsecsElapsed();
      const double cpu = threadCpuMs();
      gaps_ms.push_back(static_cast<double>(now - last_ns) * 1e-6);
      cpu_gaps_ms.push_back(cpu - last_cpu_ms);
      last_ns = now;
      last_cpu_ms = cpu;
    });
    feed.start();
    tick.start();
    QEventLoop loop;
    QTimer::singleShot(kRun_ms, &loop, &QEventLoop::quit);
    loop.exec();
    feed.stop();
    tick.stop();
    f.win->plots().front()->viewport()->removeEventFilter(&counter);
    paints = counter.paints;
  }
  auto stats = [&](std::vector<double>& g, const char* max_name, const char* p99_name) {
    std::sort(g.begin(), g.end());
    state.counters[max_name] = g.empty() ? 0.0 : g.back();
    state.counters[p99_name] = g.empty() ? 0.0 : g[g.size() * 99 / 100];
  };
  stats(gaps_ms, "max_gap_ms", "p99_gap_ms");
  stats(cpu_gaps_ms, "max_gap_cpu_ms", "p99_gap_cpu_ms");
  state.counters["paints_per_s"] = paints / (kRun_ms * 1e-3);
  memoryCounters(state, f);
}
BENCHMARK(BM_StreamStall)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

double currentRssMB() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
}

// A serial session also keeps its decoded samples in the window, for live re-runs, the Calibrate dock
// and export (MainWindow::live_samples_, a SampleLog appended batch by batch; 160 B a sample), and a
// re-run shares them with the worker (SampleLog::snapshot, no copy) while the model rebuilds its
// history from the re-run's output. With the hour of plots loaded: the same hour of samples appended
// in 20 ms batches, then a re-run: the snapshot, the model's run restarted and the hour streamed
// into it again in the worker's batch size (40 ms of an hour's re-run at ~1 us a sample, ~30k).
// Counters: resident set after the hour (rss_MB), peak so far (peak_rss_MB), peak after the re-run
// (peak_rss_rerun_MB), the samples' own bytes. Run last: it raises the process peak.
void BM_SerialSessionMemory(benchmark::State& state) {
  Fixture& f = fixture();
  double rss = 0, peak = 0, peak_rerun = 0, samples_mb = 0;
  for (auto _ : state) {
    const auto log = sd::ui::SampleLog::create();
    std::vector<sd::ImuSample> batch(4);  // 207 Hz x 20 ms
    for (std::size_t k = 0; k < kSamples; k += batch.size()) {
      for (std::size_t j = 0; j < batch.size(); ++j) batch[j].time_s = static_cast<double>(k + j) / kRate_hz;
      log->append(batch);
    }
    samples_mb = static_cast<double>(log->size() * sizeof(sd::ImuSample)) / 1e6;
    rss = currentRssMB();
    peak = peakRssMB();
    {
      const sd::ui::SharedSamples rerun = log->snapshot();
      benchmark::DoNotOptimize(rerun.data());
      f.job += 1;
      f.win->session()->beginRun(f.job, f.info);
      f.next = 0;
      while (f.next < kSamples) f.stream(std::min<std::size_t>(30000, kSamples - f.next));
      peak_rerun = peakRssMB();
    }
  }
  state.counters["samples_MB"] = samples_mb;
  state.counters["rss_MB"] = rss;
  state.counters["peak_rss_MB"] = peak;
  state.counters["peak_rss_rerun_MB"] = peak_rerun;
  state.counters["history_MB"] = f.historyMB();
}
BENCHMARK(BM_SerialSessionMemory)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
