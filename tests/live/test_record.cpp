// `strapdown record` as a process against a pseudo-terminal DMU: Ctrl-C ends it cleanly, SIGKILL
// loses at most the last second and leaves a run that opens, replays and recovers.

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>

#include <QProcess>

#include "core/io/run_reader.hpp"
#include "tests/live/live_test_util.hpp"
#include "tests/live/pty_device.hpp"

#ifdef STRAPDOWN_LIVE_HAVE_SERIAL

namespace sd {
namespace {

std::vector<ImuSample> readRun(const std::string& run, std::uint64_t* problems = nullptr) {
  std::string error;
  auto r = openRunReader(run, error);
  std::vector<ImuSample> out;
  if (!r) return out;
  ImuSample s;
  while (r->next(s)) out.push_back(s);
  if (problems) *problems = r->problems().count();
  return out;
}

bool sameCounts(const ImuSample& s, const dmu::RawPacket& p) {
  return s.raw[0] == p.rate[0] && s.raw[1] == p.rate[1] && s.raw[2] == p.rate[2] && s.raw[3] == p.accel[0] &&
         s.raw[7] == p.timer;
}

// Samples in the run so far (complete rows of samples.csv, minus the two header lines).
std::size_t rowsOnDisk(const std::string& run) {
  const std::string text = test::readFile(run + "/samples.csv");
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  return lines >= 2 ? lines - 2 : 0;
}

QProcess* startRecord(const std::string& link, const std::string& run, QObject* parent) {
  auto* p = new QProcess(parent);
  p->setProcessChannelMode(QProcess::ForwardedErrorChannel);
  p->start(QStringLiteral(STRAPDOWN_CLI_PATH),
           {QStringLiteral("record"), QStringLiteral("--port"), QString::fromStdString(link), QStringLiteral("--output"),
            QString::fromStdString(run), QStringLiteral("--quiet")});
  return p;
}

TEST(Record, CtrlCEndsCleanlyWithAClosedRun) {
  const std::string link = test::scratchPath("rec-link-int");
  const std::string run = test::scratchPath("rec_run_int");
  test::PtyDevice dev(link);
  ASSERT_TRUE(dev.plug());
  QObject parent;
  QProcess* p = startRecord(link, run, &parent);
  ASSERT_TRUE(p->waitForStarted(3000));
  ASSERT_TRUE(test::waitFor([&] { return rowsOnDisk(run) >= 207; }, 6000));
  ::kill(static_cast<pid_t>(p->processId()), SIGINT);
  ASSERT_TRUE(p->waitForFinished(4000));
  EXPECT_EQ(p->exitStatus(), QProcess::NormalExit);
  EXPECT_EQ(p->exitCode(), 0) << p->readAllStandardOutput().toStdString();
  const std::string out = p->readAllStandardOutput().toStdString();
  EXPECT_NE(out.find("(closed)"), std::string::npos) << out;
  EXPECT_EQ(inspectRun(run).state, "closed");
  std::uint64_t problems = 0;
  const auto samples = readRun(run, &problems);
  EXPECT_EQ(problems, 0u);
  const auto sent = dev.sent();
  ASSERT_GE(samples.size(), 207u);
  ASSERT_LE(samples.size(), sent.size());
  for (std::size_t k = 0; k < samples.size(); ++k) ASSERT_TRUE(sameCounts(samples[k], sent[k])) << k;
  // After 'G' the stream stopped: at most a packet or two were in flight and not recorded.
  EXPECT_LE(sent.size() - samples.size(), 3u);
}

TEST(Record, SigkillLosesAtMostOneSecondAndTheRunRecovers) {
  const std::string link = test::scratchPath("rec-link-kill");
  const std::string run = test::scratchPath("rec_run_kill");
  test::PtyDevice dev(link);
  ASSERT_TRUE(dev.plug());
  QObject parent;
  QProcess* p = startRecord(link, run, &parent);
  ASSERT_TRUE(p->waitForStarted(3000));
  ASSERT_TRUE(test::waitFor([&] { return rowsOnDisk(run) >= 2 * 207; }, 8000));
  ::kill(static_cast<pid_t>(p->processId()), SIGKILL);
  const std::size_t sent_at_kill = dev.sent().size();
  ASSERT_TRUE(p->waitForFinished(3000));
  EXPECT_EQ(p->exitStatus(), QProcess::CrashExit);

  const RunInfo info = inspectRun(run);
  ASSERT_TRUE(info.valid) << info.error;
  EXPECT_TRUE(info.interrupted);  // no "closed": the app can offer recovery
  const auto samples = readRun(run);
  // The recorder flushes every 250 ms; the brief allows 1 s (207 samples) lost.
  EXPECT_GE(samples.size() + 207, sent_at_kill) << samples.size() << " of " << sent_at_kill;
  const auto sent = dev.sent();
  for (std::size_t k = 0; k < samples.size(); ++k) ASSERT_TRUE(sameCounts(samples[k], sent[k])) << k;

  std::string error;
  ASSERT_TRUE(recoverRun(run, error)) << error;
  std::uint64_t problems = 1;
  const auto recovered = readRun(run, &problems);
  EXPECT_EQ(problems, 0u);
  EXPECT_EQ(recovered.size(), samples.size());
  EXPECT_EQ(inspectRun(run).state, "recovered");
  EXPECT_EQ(inspectRun(run).samples_in_metadata, samples.size());
}

TEST(Record, AbsentPortExitsWithDeviceFailure) {
  QObject parent;
  const std::string run = test::scratchPath("rec_run_none");
  QProcess* p = startRecord(test::scratchPath("rec-no-port"), run, &parent);
  ASSERT_TRUE(p->waitForFinished(5000));
  EXPECT_EQ(p->exitCode(), 3);
  // No empty run is left behind, so the retry with the same name can start (issue 19).
  EXPECT_FALSE(std::filesystem::exists(run));
  QProcess* retry = startRecord(test::scratchPath("rec-no-port"), run, &parent);
  ASSERT_TRUE(retry->waitForFinished(5000));
  EXPECT_EQ(retry->exitCode(), 3);  // a device failure again, not 1 "already exists"
}

TEST(Record, UnwritableOutputExitsWithInputFailure) {
  const std::string link = test::scratchPath("rec-link-unwritable");
  test::PtyDevice dev(link);
  ASSERT_TRUE(dev.plug());
  QObject parent;
  QProcess* p = startRecord(link, "/proc/strapdown-no-such-dir/run", &parent);
  ASSERT_TRUE(p->waitForFinished(5000));
  EXPECT_EQ(p->exitCode(), 1);
}

}  // namespace
}  // namespace sd

#endif
