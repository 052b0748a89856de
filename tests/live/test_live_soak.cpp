// Shortened soak: 10 minutes of 207 Hz data (124,200 samples) through the worker at full speed with
// the recorder on. No sample lost on either path (UI batches, disk), memory flat. The one-hour soak is
// the BM_SoakOneHour benchmark in bench/bench_live.cpp. STRAPDOWN_SOAK_MINUTES overrides the length.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "core/io/run_format.hpp"
#include "tests/live/live_test_util.hpp"
#include "tests/sanitizer_scale.hpp"

#ifdef STRAPDOWN_SANITIZED
// AddressSanitizer keeps freed blocks in a quarantine (256 MiB by default) before reusing them, so the
// resident set grows with every allocation until it is full: the "memory flat" check would measure the
// quarantine. 8 MiB keeps use-after-free detection for recent frees and the limit below meaningful.
extern "C" const char* __asan_default_options() { return "quarantine_size_mb=8"; }
#endif

namespace sd {
namespace {

double residentMiB() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

TEST(LiveSoak, TenMinutesAtFullSpeedNoSampleLostMemoryFlat) {
  const char* env = std::getenv("STRAPDOWN_SOAK_MINUTES");
  const double minutes = env ? std::atof(env) : 10.0;
  const auto n = static_cast<std::size_t>(minutes * 60.0 * 207.0);
  const std::string path = test::writeMotionFile("soak.txt", n);
  const std::string run = test::scratchPath("soak_run");

  live::LiveController c;
  test::BatchLog log;
  log.keep = false;  // the UI side keeps nothing here: what grows is the worker's
  log.attach(c);
  double rss_quarter = 0.0, rss_end = 0.0;
  std::uint64_t max_queue = 0, max_backlog = 0;
  std::uint64_t last_sequence = 0;
  bool sequence_ok = true;
  QObject::connect(&c, &live::LiveController::batchReady, &c, [&](const live::LiveBatchPtr& b) {
    if (rss_quarter == 0.0 && log.samples >= n / 4) rss_quarter = residentMiB();
    max_queue = std::max<std::uint64_t>(max_queue, static_cast<std::uint64_t>(b->health.queue_depth));
    max_backlog = std::max(max_backlog, b->health.recorder_backlog);
    if (b->sequence != 0 && b->sequence != last_sequence + 1) sequence_ok = false;
    last_sequence = b->sequence;
  });
  live::SessionRequest r;
  r.path = path;
  r.speed = 0.0;
  r.pipeline = test::testPipelineOptions();
  r.record_dir = run;
  const std::int64_t t0 = live::steadyNowNs();
  c.start(r);
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, test::sanitizerScaled(120000, 600000)));
  const double wall_s = static_cast<double>(live::steadyNowNs() - t0) * 1e-9;
  rss_end = residentMiB();
  ASSERT_TRUE(c.shutdown(5000));

  EXPECT_EQ(log.samples, n);  // every sample reached the UI side, once
  EXPECT_TRUE(sequence_ok);   // and no batch went missing in between
  const RunInfo info = inspectRun(run);
  EXPECT_EQ(info.state, "closed");
  EXPECT_EQ(info.samples_in_metadata, n);  // and every sample reached the disk
  // Back-pressure keeps the UI queue bounded (LiveWorker::kMaxBatchesInFlight = 8).
  EXPECT_LE(max_queue, 9u);
  // Flat: from a quarter of the way to the end the worker holds only checkpoints (~1 KB per 10 s) and
  // whatever the recorder has not written yet (bounded by back-pressure; ~300 B a sample, 47k seen on a
  // loaded machine). 16 MiB of allocator noise on top of that backlog, but not per-sample growth
  // (124,200 samples x ~300 B = 36 MiB).
  // Under the sanitizers a block carries a redzone and 1/8 of shadow (x1.5 for blocks of this size) and
  // the quarantine above holds up to 8 MiB of freed ones: 8 MiB more and x1.5 on the backlog. A
  // per-sample leak is inflated the same way (36 -> 54 MiB), so the limit still catches it.
  const double backlog_mib = static_cast<double>(max_backlog) * 300.0 / (1024.0 * 1024.0);
  const double limit_mib = test::kSanitized ? 24.0 + 1.5 * backlog_mib : 16.0 + backlog_mib;
  EXPECT_LT(rss_end - rss_quarter, limit_mib) << rss_quarter << " -> " << rss_end << " MiB";
  std::printf("    soak: %zu samples in %.2f s (%.0f samples/s incl. recording); RSS %.1f -> %.1f MiB; "
              "max queue %llu batches, max recorder backlog %llu samples\n",
              n, wall_s, static_cast<double>(n) / wall_s, rss_quarter, rss_end,
              static_cast<unsigned long long>(max_queue), static_cast<unsigned long long>(max_backlog));
}

}  // namespace
}  // namespace sd
