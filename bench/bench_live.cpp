// Live pipeline figures (docs/live.md):
//  - BM_LatencySerial207Hz: a pseudo-terminal DMU streaming at 207 Hz into the worker; latency from a
//    sample's bytes being read to its batch arriving on the UI thread, p50 / p99 / max (target p99 <= 50 ms).
//  - BM_LatencyText400Hz / BM_LatencyTextUdp400Hz: a text-line device printing 400 lines/s (~75 bytes
//    each, 30 kB/s: a 460800-baud link) on a pseudo-terminal or to a UDP loopback port; latency from a
//    line being read to its batch arriving on the UI thread (target p99 <= 50 ms).
//  - BM_PipelineStep: samples/s Pipeline::step sustains alone (no aiding).
//  - BM_WorkerFullSpeed: samples/s through replay -> worker -> batches -> UI thread, no recording.
//  - BM_SoakOneHour: one hour of 207 Hz data at full speed with recording: samples/s, RSS growth, losses.
// Needs strapdown_live (Qt); without it the benchmarks report that they were skipped.

#include <benchmark/benchmark.h>

#if __has_include(<QCoreApplication>) && __has_include("core/live/live_controller.hpp")
#include <unistd.h>

#include <pty.h>
#include <termios.h>

#include <QCoreApplication>
#include <QUdpSocket>
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/io/run_format.hpp"
#include "tests/live/live_test_util.hpp"
#include "tests/live/pty_device.hpp"

namespace {

using sd::live::LiveBatchPtr;
using sd::live::LiveController;
using sd::live::SessionRequest;

double residentMiB() {
  std::ifstream statm("/proc/self/statm");
  long total = 0, resident = 0;
  statm >> total >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

#ifdef STRAPDOWN_LIVE_HAVE_SERIAL
void BM_LatencySerial207Hz(benchmark::State& state) {
  const double seconds = static_cast<double>(state.range(0));
  std::vector<double> latency_ms;
  for (auto _ : state) {
    const std::string link = sd::test::scratchPath("bench-dmu");
    sd::test::PtyDevice dev(link);
    if (!dev.plug()) {
      state.SkipWithError("openpty failed");
      return;
    }
    LiveController c;
    std::size_t samples = 0;
    QObject::connect(&c, &LiveController::batchReady, &c, [&](const LiveBatchPtr& b) {
      const std::int64_t now = sd::live::steadyNowNs();
      for (const auto a : b->arrival_ns) latency_ms.push_back(static_cast<double>(now - a) * 1e-6);
      samples += b->samples.size();
    });
    SessionRequest r;
    r.kind = SessionRequest::Kind::Serial;
    r.serial.port = QString::fromStdString(link);
    c.start(r);
    const auto target = static_cast<std::size_t>(seconds * 207.0);
    sd::test::waitFor([&] { return samples >= target; }, static_cast<int>(seconds * 1000.0) + 5000);
    c.shutdown(3000);
    dev.unplug();
  }
  state.counters["p50_ms"] = percentile(latency_ms, 0.50);
  state.counters["p99_ms"] = percentile(latency_ms, 0.99);
  state.counters["max_ms"] = percentile(latency_ms, 1.0);
  state.counters["samples"] = static_cast<double>(latency_ms.size());
}
BENCHMARK(BM_LatencySerial207Hz)->Arg(20)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

// A line device on the master side of a pty, or a UDP sender: `rate_hz` lines on an absolute schedule.
class LineSender {
 public:
  LineSender(double rate_hz, int fd, quint16 udp_port) : rate_hz_(rate_hz), fd_(fd), udp_port_(udp_port) {}
  void start() {
    running_ = true;
    thread_ = std::thread([this] { run(); });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }
  ~LineSender() { stop(); }

 private:
  void run() {
    QUdpSocket udp;
    using Clock = std::chrono::steady_clock;
    auto due = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz_));
    std::string line = "time_s,gx,gy,gz,ax,ay,az,temp\n";
    for (std::uint64_t k = 1; running_; ++k) {
      char buf[160];
      const double t = static_cast<double>(k) / rate_hz_;
      std::snprintf(buf, sizeof buf, "%.6f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.2f\n", t, 0.01 * std::sin(t), 0.002, 0.02,
                    0.3 * std::sin(0.5 * t), 0.01, -9.80665, 25.0);
      line += buf;
      if (udp_port_ != 0) {
        udp.writeDatagram(line.data(), static_cast<qint64>(line.size()), QHostAddress::LocalHost, udp_port_);
      } else if (::write(fd_, line.data(), line.size()) < 0) {
        // the host is not reading: a real line would lose these bytes too
      }
      line.clear();
      due += period;
      std::this_thread::sleep_until(due);
    }
  }
  double rate_hz_;
  int fd_;
  quint16 udp_port_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

void runTextLatency(benchmark::State& state, bool udp) {
  const double seconds = static_cast<double>(state.range(0));
  constexpr double kRateHz = 400.0;
  std::vector<double> latency_ms;
  std::uint64_t bad = 0;
  for (auto _ : state) {
    int master = -1, slave = -1;
    std::string link;
    quint16 port = 0;
    if (udp) {
      QUdpSocket probe;
      probe.bind(QHostAddress::LocalHost, 0);
      port = probe.localPort();
    } else {
      if (::openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) {
        state.SkipWithError("openpty failed");
        return;
      }
      termios t{};
      ::tcgetattr(slave, &t);
      ::cfmakeraw(&t);
      ::tcsetattr(slave, TCSANOW, &t);
      link = sd::test::scratchPath("bench-text");
      std::error_code ec;
      std::filesystem::remove(link, ec);
      std::filesystem::create_symlink(::ttyname(slave), link, ec);
    }
    LiveController c;
    std::size_t samples = 0;
    QObject::connect(&c, &LiveController::batchReady, &c, [&](const LiveBatchPtr& b) {
      const std::int64_t now = sd::live::steadyNowNs();
      for (const auto a : b->arrival_ns) latency_ms.push_back(static_cast<double>(now - a) * 1e-6);
      samples += b->samples.size();
      bad = b->health.bad_lines;
    });
    SessionRequest r;
    r.kind = SessionRequest::Kind::Text;
    if (udp) {
      r.text.transport = sd::live::TextSettings::Transport::Udp;
      r.text.udp_port = port;
    } else {
      r.text.port = QString::fromStdString(link);
    }
    c.start(r);
    LineSender sender(kRateHz, master, port);
    sd::test::waitFor([] { return false; }, 200);  // the socket is bound, the port open
    sender.start();
    const auto target = static_cast<std::size_t>(seconds * kRateHz);
    sd::test::waitFor([&] { return samples >= target; }, static_cast<int>(seconds * 1000.0) + 5000);
    sender.stop();
    c.shutdown(3000);
    if (master >= 0) ::close(master);
    if (slave >= 0) ::close(slave);
  }
  state.counters["p50_ms"] = percentile(latency_ms, 0.50);
  state.counters["p99_ms"] = percentile(latency_ms, 0.99);
  state.counters["max_ms"] = percentile(latency_ms, 1.0);
  state.counters["samples"] = static_cast<double>(latency_ms.size());
  state.counters["bad_lines"] = static_cast<double>(bad);
}

void BM_LatencyText400Hz(benchmark::State& state) { runTextLatency(state, false); }
BENCHMARK(BM_LatencyText400Hz)->Arg(20)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_LatencyTextUdp400Hz(benchmark::State& state) { runTextLatency(state, true); }
BENCHMARK(BM_LatencyTextUdp400Hz)->Arg(20)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PipelineStep(benchmark::State& state) {
  const std::string path = sd::test::writeMotionFile("bench-step.txt", 20000);
  const auto ref = sd::test::referenceRun(path, sd::test::testPipelineOptions());
  sd::PipelineOptions o = sd::test::testPipelineOptions();
  sd::Pipeline p(o);
  std::vector<sd::PipelineOutput> out;
  out.reserve(16);
  std::size_t k = 0;
  for (auto _ : state) {
    out.clear();
    sd::live::feedPipeline(p, ref.samples[k], out);
    benchmark::DoNotOptimize(out.data());
    k = (k + 1) % ref.samples.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PipelineStep);

void runFullSpeed(benchmark::State& state, std::size_t n, bool record) {
  const std::string path = sd::test::writeMotionFile("bench-full.txt", n);
  int round = 0;
  for (auto _ : state) {
    LiveController c;
    std::size_t samples = 0;
    bool done = false;
    double rss_quarter = 0.0;
    QObject::connect(&c, &LiveController::batchReady, &c, [&](const LiveBatchPtr& b) {
      samples += b->samples.size();
      if (rss_quarter == 0.0 && samples >= n / 4) rss_quarter = residentMiB();
      done = done || b->final;
    });
    SessionRequest r;
    r.path = path;
    r.speed = 0.0;
    r.pipeline = sd::test::testPipelineOptions();
    if (record) r.record_dir = sd::test::scratchPath("bench-run-" + std::to_string(round++));
    c.start(r);
    sd::test::waitFor([&] { return done; }, 600000);
    const double rss_end = residentMiB();
    c.shutdown(10000);
    state.counters["lost"] = static_cast<double>(n) - static_cast<double>(samples);
    state.counters["rss_growth_MiB"] = rss_end - rss_quarter;
    if (record) {
      const auto info = sd::inspectRun(r.record_dir);
      state.counters["recorded_lost"] = static_cast<double>(n) - static_cast<double>(info.samples_in_metadata);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}

void BM_WorkerFullSpeed(benchmark::State& state) { runFullSpeed(state, 207 * 600, false); }
BENCHMARK(BM_WorkerFullSpeed)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SoakOneHour(benchmark::State& state) { runFullSpeed(state, 207 * 3600, true); }
BENCHMARK(BM_SoakOneHour)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

#else
static void BM_LiveSkipped(benchmark::State& state) {
  for (auto _ : state) {
  }
  state.SkipWithError("built without strapdown_live (Qt)");
}
BENCHMARK(BM_LiveSkipped);
BENCHMARK_MAIN();
#endif
