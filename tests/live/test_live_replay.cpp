// The worker and controller with the replay source: batching, job ids, pacing, seek identity, and the
// determinism of live processing against the direct Pipeline path and against the replay of its run.

#include <gtest/gtest.h>

#include "core/io/run_format.hpp"
#include "tests/live/live_test_util.hpp"

namespace sd {
namespace {

using live::LiveController;
using live::SessionRequest;

SessionRequest replayRequest(const std::string& path, double speed) {
  SessionRequest r;
  r.path = path;
  r.speed = speed;
  r.pipeline = test::testPipelineOptions();
  return r;
}

TEST(LiveReplay, FastReplayMatchesTheDirectPipelineBitForBit) {
  const std::size_t n = 20000;  // ~97 s of 207 Hz data
  const std::string path = test::writeMotionFile("fast.txt", n);
  const test::Reference ref = test::referenceRun(path, test::testPipelineOptions());
  ASSERT_EQ(ref.nav.size(), n);

  LiveController c;
  test::BatchLog log;
  log.attach(c);
  const auto job = c.start(replayRequest(path, 0.0));
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 20000));

  std::size_t k = 0, samples = 0;
  for (const auto& b : log.batches) {
    EXPECT_EQ(b->job_id, job);
    samples += b->samples.size();
    for (const auto& o : b->outputs) {
      ASSERT_LT(k, n);
      ASSERT_TRUE(test::sameNav(o.nav, ref.nav[k])) << "output " << k;
      ++k;
    }
  }
  EXPECT_EQ(samples, n);  // no sample lost or duplicated
  EXPECT_EQ(k, n);        // and one output each
  // Batched, never one signal per sample: 20000 samples in far fewer batches.
  EXPECT_LT(log.batches.size(), n / 50);
  EXPECT_EQ(log.batches.back()->health.samples, n);
  EXPECT_EQ(log.batches.back()->health.state, live::LinkState::Finished);
  EXPECT_TRUE(c.shutdown(2000));
}

TEST(LiveReplay, PacedReplayFollowsDeviceTimeInThirtyHertzBatches) {
  // 1.5 s of data at 5x: 0.3 s of wall time.
  const std::size_t n = 311;
  const std::string path = test::writeMotionFile("paced.txt", n);
  LiveController c;
  test::BatchLog log;
  log.attach(c);
  const std::int64_t t0 = live::steadyNowNs();
  c.start(replayRequest(path, 5.0));
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 5000));
  const double wall_s = static_cast<double>(log.received_ns.back() - t0) * 1e-9;
  const double device_span_s = static_cast<double>(n) / 207.0;
  // The last sample is due at span/5; allow one batch period (33 ms) plus scheduling slack on a
  // shared 2-core machine; and it must not have run as fast as possible (that takes a few ms).
  EXPECT_GT(wall_s, device_span_s / 5.0 - 0.02);
  EXPECT_LT(wall_s, device_span_s / 5.0 + 0.25);
  // Publication at ~30 Hz: at most one batch per 33 ms period (+ start/state/final batches).
  const double max_batches = wall_s / 0.033 + 4.0;
  EXPECT_LE(static_cast<double>(log.batches.size()), max_batches);
  std::size_t nonempty = 0;
  for (const auto& b : log.batches) nonempty += b->samples.empty() ? 0 : 1;
  EXPECT_GE(nonempty, 5u);  // spread over the wall time, not one lump
  EXPECT_EQ(log.samples, n);
}

TEST(LiveReplay, BatchesOfASupersededJobAreDropped) {
  const std::string path = test::writeMotionFile("superseded.txt", 5000);
  LiveController c;
  test::BatchLog log;
  log.attach(c);
  c.start(replayRequest(path, 0.0));
  const auto second = c.start(replayRequest(path, 0.0));
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen && log.batches.back()->job_id == second; }, 10000));
  std::size_t second_samples = 0;
  for (const auto& b : log.batches) {
    EXPECT_EQ(b->job_id, second);  // nothing of the first job reached the UI side
    second_samples += b->samples.size();
  }
  EXPECT_EQ(second_samples, 5000u);
  EXPECT_EQ(log.batches.front()->sequence, 0u);
}

TEST(LiveReplay, SeekGivesTheSameSolutionAsAnUninterruptedRun) {
  const std::size_t n = 4140;  // 20 s
  const std::string path = test::writeMotionFile("seek.txt", n);
  const test::Reference ref = test::referenceRun(path, test::testPipelineOptions());
  LiveController c;
  test::BatchLog log;
  log.attach(c);
  SessionRequest r = replayRequest(path, 0.0);
  r.checkpoint_interval_s = 3.0;
  c.start(r);
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 10000));
  c.pause();
  // Back to 13.37 s (restores the 12 s checkpoint), then to 2.5 s (before the first 3 s checkpoint
  // boundary: from the start), both paused, then play on from the second.
  for (const double target : {13.37, 2.5}) {
    log.batches.clear();
    log.final_seen = false;
    const auto job = c.seek(target);
    ASSERT_TRUE(test::waitFor([&] { return !log.batches.empty(); }, 5000));
    const auto& b = *log.batches.front();
    EXPECT_EQ(b.job_id, job);
    EXPECT_EQ(b.sequence, 0u);
    ASSERT_FALSE(b.samples.empty());
    EXPECT_LE(b.samples.back().time_s, target);
    EXPECT_GT(b.samples.back().time_s, target - 1.0 / 207.0 - 1e-9);
    for (const auto& o : b.outputs) {
      ASSERT_TRUE(test::sameNav(o.nav, ref.nav[test::indexAt207Hz(o.nav.time_s)])) << "at t=" << o.nav.time_s;
    }
  }
  c.resume();
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 10000));
  std::size_t checked = 0, samples = 0;
  for (const auto& b : log.batches) {
    samples += b->samples.size();
    for (const auto& o : b->outputs) {
      ASSERT_TRUE(test::sameNav(o.nav, ref.nav[test::indexAt207Hz(o.nav.time_s)]));
      ++checked;
    }
  }
  EXPECT_EQ(samples, n);  // 2.5 s worth re-processed from the start, then the rest
  EXPECT_EQ(checked, n);
  EXPECT_TRUE(test::sameNav(log.batches.back()->outputs.back().nav, ref.nav.back()));
}

TEST(LiveReplay, TheReaderOptionsHoldForTheReplayAndItsSeeks) {
  // The window's reading (axes, columns, rate) must reach the replay and survive a seek, which reopens
  // the file: here the axes of an upside-down unit (x,-y,-z) turn the file's -g on z into +g.
  const std::string path = test::writeMotionFile("replay_axes.txt", 1035);  // 5 s
  LiveController c;
  test::BatchLog log;
  log.attach(c);
  SessionRequest r = replayRequest(path, 0.0);
  r.reader.axes = "x,-y,-z";
  c.start(r);
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 10000));
  auto allFlipped = [&] {
    std::size_t n = 0;
    for (const auto& b : log.batches)
      for (const ImuSample& s : b->samples) {
        EXPECT_NEAR(s.dvel_m_s.z(), 9.80665 / 207.0, 1e-12) << s.time_s;
        ++n;
      }
    return n;
  };
  EXPECT_EQ(allFlipped(), 1035u);
  c.pause();
  log.batches.clear();
  c.seek(2.0);
  ASSERT_TRUE(test::waitFor([&] { return !log.batches.empty(); }, 5000));
  EXPECT_GT(allFlipped(), 0u);
  EXPECT_TRUE(c.shutdown(2000));
}

TEST(LiveReplay, RecordedSessionReplaysToIdenticalOutputs) {
  const std::size_t n = 3000;
  const std::string path = test::writeMotionFile("record_src.txt", n);
  const std::string run = test::scratchPath("replay_run");
  test::BatchLog live_log, replay_log;
  {
    LiveController c;
    live_log.attach(c);
    SessionRequest r = replayRequest(path, 0.0);
    r.record_dir = run;
    c.start(r);
    ASSERT_TRUE(test::waitFor([&] { return live_log.final_seen; }, 10000));
  }
  const RunInfo info = inspectRun(run);
  ASSERT_TRUE(info.valid) << info.error;
  EXPECT_EQ(info.state, "closed");
  EXPECT_EQ(info.samples_in_metadata, n);
  {
    LiveController c;
    replay_log.attach(c);
    c.start(replayRequest(run, 0.0));  // a run folder is a replay source like any file
    ASSERT_TRUE(test::waitFor([&] { return replay_log.final_seen; }, 10000));
  }
  std::vector<NavState> a, b;
  for (const auto& x : live_log.batches)
    for (const auto& o : x->outputs) a.push_back(o.nav);
  for (const auto& x : replay_log.batches)
    for (const auto& o : x->outputs) b.push_back(o.nav);
  ASSERT_EQ(a.size(), n);
  ASSERT_EQ(b.size(), n);
  for (std::size_t k = 0; k < n; ++k) ASSERT_TRUE(test::sameNav(a[k], b[k])) << k;
}

TEST(LiveReplay, ClosingMidStreamLosesNothingRecorded) {
  // The app closes (controller destroyed) while a 1x session records: shutdown drains the recorder.
  const std::string path = test::writeMotionFile("close_mid.txt", 2070);
  const std::string run = test::scratchPath("close_mid_run");
  std::uint64_t seen = 0;
  {
    LiveController c;
    test::BatchLog log;
    log.attach(c);
    SessionRequest r = replayRequest(path, 1.0);
    r.record_dir = run;
    c.start(r);
    ASSERT_TRUE(test::waitFor([&] { return log.samples >= 100; }, 5000));
    seen = log.samples;
  }  // ~LiveController: bounded shutdown
  const RunInfo info = inspectRun(run);
  EXPECT_EQ(info.state, "closed");
  EXPECT_GE(info.samples_in_metadata, seen);  // everything processed reached the disk
  EXPECT_LT(info.samples_in_metadata, 2070u);  // and it really stopped mid-stream
}

TEST(LiveReplay, MissingFileIsAClearErrorNotAHang) {
  LiveController c;
  QString message;
  QObject::connect(&c, &LiveController::sessionError, &c, [&](const QString& m) { message = m; });
  c.start(replayRequest(test::scratchPath("does_not_exist.txt"), 1.0));
  ASSERT_TRUE(test::waitFor([&] { return !message.isEmpty(); }, 3000));
  EXPECT_TRUE(message.contains(QStringLiteral("does_not_exist.txt")));
  EXPECT_TRUE(c.shutdown(2000));
}

}  // namespace
}  // namespace sd
