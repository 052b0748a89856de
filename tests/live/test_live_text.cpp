// The text-line source against the real emulator (`strapdown emulate --protocol text | vectornav`) on a
// pseudo-terminal and over UDP loopback: garbage and cut lines rejected and counted, the good lines
// kept, an unplug and replug survived, the recording re-read as a file gives the live samples.

#include <gtest/gtest.h>

#include <QProcess>
#include <QRegularExpression>
#include <QUdpSocket>

#include "core/io/run_format.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/live/live_test_util.hpp"
#include "tests/live/pty_device.hpp"

namespace sd {
namespace {

struct EmulatorStats {
  long lines = -1, garbage = -1, cut = -1;
};

std::unique_ptr<QProcess> startTextEmulator(const QStringList& extra) {
  auto p = std::make_unique<QProcess>();
  p->start(QStringLiteral(STRAPDOWN_CLI_PATH), QStringList{QStringLiteral("emulate")} + extra);
  if (!p->waitForStarted(3000)) return nullptr;
  if (!test::waitFor([&] { return p->canReadLine(); }, 5000)) return nullptr;
  return p;
}

// Waits for the emulator's end and reads its summary line.
EmulatorStats finishEmulator(QProcess& p, int timeout_ms) {
  if (!test::waitFor([&] { return p.state() == QProcess::NotRunning; }, timeout_ms)) {
    p.terminate();
    p.waitForFinished(3000);
  }
  const QString err = QString::fromUtf8(p.readAllStandardError());
  EmulatorStats s;
  const auto m = QRegularExpression(QStringLiteral("(\\d+) lines streamed \\((\\d+) garbage, (\\d+) cut\\)")).match(err);
  if (m.hasMatch()) {
    s.lines = m.captured(1).toLong();
    s.garbage = m.captured(2).toLong();
    s.cut = m.captured(3).toLong();
  }
  return s;
}

quint16 freeUdpPort() {
  QUdpSocket s;
  s.bind(QHostAddress::LocalHost, 0);
  return s.localPort();
}

std::vector<ImuSample> liveSamples(const test::BatchLog& log) {
  std::vector<ImuSample> out;
  for (const auto& b : log.batches) out.insert(out.end(), b->samples.begin(), b->samples.end());
  return out;
}

TEST(LiveText, PtyStreamRejectsGarbageAndCutLinesKeepsTheRestAndItsRecordingReadsAsTheFile) {
  const std::size_t n = 1035;  // 5 s at 207 Hz
  const std::string input = test::writeMotionFile("text_pty.txt", n);
  const std::string link = test::scratchPath("text-pty-link");
  auto emu = startTextEmulator({QStringLiteral("--input"), QString::fromStdString(input), QStringLiteral("--protocol"),
                                QStringLiteral("text"), QStringLiteral("--link"), QString::fromStdString(link),
                                QStringLiteral("--garbage-every"), QStringLiteral("25"), QStringLiteral("--cut-every"),
                                QStringLiteral("40"), QStringLiteral("--line-end"), QStringLiteral("crlf"),
                                // the pty holds 4 KiB: let the host open it before the lines flow
                                QStringLiteral("--start-after"), QStringLiteral("1")});
  ASSERT_TRUE(emu) << "emulator did not start";
  const std::string run = test::scratchPath("text_pty_run");
  live::LiveController c;
  test::BatchLog log;
  log.attach(c);
  QString error;
  QObject::connect(&c, &live::LiveController::sessionError, &c, [&](const QString& m) { error = m; });
  live::SessionRequest r;
  r.kind = live::SessionRequest::Kind::Text;
  r.text.port = QString::fromStdString(link);
  r.pipeline = test::testPipelineOptions();
  r.record_dir = run;
  c.start(r);
  const EmulatorStats st = finishEmulator(*emu, 15000);
  ASSERT_EQ(st.lines, static_cast<long>(n));
  // The end of the emulator is a link loss; every line sent before it has been read by then.
  ASSERT_TRUE(test::waitFor([&] { return !log.batches.empty() && log.batches.back()->health.link_losses >= 1; }, 4000));
  c.stop();
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 3000));
  EXPECT_TRUE(error.isEmpty()) << error.toStdString();
  const auto h = log.batches.back()->health;
  const std::size_t good = n - static_cast<std::size_t>(st.cut);
  EXPECT_EQ(h.bad_lines, static_cast<std::uint64_t>(st.garbage + st.cut));
  EXPECT_GE(static_cast<double>(h.samples), 0.99 * static_cast<double>(good));
  EXPECT_LE(h.samples, good);
  // Each cut line stood for a sample: the row after it spans two intervals and is flagged.
  EXPECT_EQ(h.gaps, static_cast<std::uint64_t>(st.cut));
  const auto live = liveSamples(log);
  ASSERT_EQ(live.size(), h.samples);
  const test::Reference ref = test::referenceRun(input, test::testPipelineOptions());
  for (std::size_t i = 0; i < live.size(); ++i) {
    const std::size_t k = test::indexAt207Hz(live[i].time_s);
    ASSERT_LT(k, ref.samples.size());
    // The emulator prints 12 significant digits of each rate.
    for (int a = 0; a < 3; ++a) {
      ASSERT_NEAR(live[i].gyro_rad_s[a], ref.samples[k].dtheta_rad[a] / ref.samples[k].dt_s, 1e-12) << i;
    }
  }
  // The run's raw bytes, read as a file by the csv reader, give exactly the live samples.
  const std::string raw = run + "/" + run_files::kRaw;
  ReaderOptions ro;
  ro.format = "csv";
  std::string rerror;
  auto file = openReader(raw, ro, rerror);
  ASSERT_TRUE(file) << rerror;
  ImuSample s;
  std::size_t i = 0;
  while (file->next(s)) {
    ASSERT_LT(i, live.size());
    ASSERT_EQ(s.time_s, live[i].time_s) << i;
    ASSERT_EQ(s.dt_s, live[i].dt_s) << i;
    ASSERT_EQ(s.dtheta_rad, live[i].dtheta_rad) << i;
    ASSERT_EQ(s.dvel_m_s, live[i].dvel_m_s) << i;
    ASSERT_EQ(s.flags, live[i].flags) << i;
    ++i;
  }
  EXPECT_EQ(i, live.size());
  EXPECT_EQ(file->problems().count(), h.bad_lines);
  // The mapping and the counters are in the run.
  const std::string meta = test::readFile(run + "/" + run_files::kMetadata);
  EXPECT_NE(meta.find("\"text_source\""), std::string::npos);
  EXPECT_NE(meta.find("\"columns_from\": \"device header\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"bad_lines\": " + std::to_string(h.bad_lines)), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"protocol\": \"text-lines\""), std::string::npos) << meta;
}

TEST(LiveText, UdpVectorNavSentencesWithChecksumsGarbageAndCutsCounted) {
  const std::size_t n = 1200;  // 3 s at 400 Hz
  const std::string input = test::writeMotionFile("vn_udp.txt", n, 400.0);
  const quint16 port = freeUdpPort();
  live::LiveController c;
  test::BatchLog log;
  log.attach(c);
  live::SessionRequest r;
  r.kind = live::SessionRequest::Kind::Text;
  r.text.transport = live::TextSettings::Transport::Udp;
  r.text.udp_port = port;
  r.text.protocol = "vectornav";
  r.text.sample_rate_hz = 400.0;
  r.pipeline = test::testPipelineOptions();
  c.start(r);
  ASSERT_TRUE(test::waitFor([&] { return !log.batches.empty(); }, 2000));
  auto emu = startTextEmulator({QStringLiteral("--input"), QString::fromStdString(input), QStringLiteral("--protocol"),
                                QStringLiteral("vectornav"), QStringLiteral("--udp"), QString::number(port),
                                QStringLiteral("--garbage-every"), QStringLiteral("30"), QStringLiteral("--cut-every"),
                                QStringLiteral("50")});
  ASSERT_TRUE(emu);
  // The rate while the stream flows (it falls to 0 once the sender is gone).
  ASSERT_TRUE(test::waitFor([&] { return log.samples >= n / 2; }, 8000));
  ASSERT_TRUE(test::waitFor([&] { return log.batches.back()->health.measured_rate_hz > 0.0; }, 2000));
  const double rate_hz = log.batches.back()->health.measured_rate_hz;
  const EmulatorStats st = finishEmulator(*emu, 15000);
  ASSERT_EQ(st.lines, static_cast<long>(n));
  ASSERT_TRUE(test::waitFor([&] { return log.batches.back()->health.state == live::LinkState::LinkLost; }, 4000));
  c.stop();
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 3000));
  const auto h = log.batches.back()->health;
  const std::size_t good = n - static_cast<std::size_t>(st.cut);
  EXPECT_EQ(h.bad_lines, static_cast<std::uint64_t>(st.garbage + st.cut));
  EXPECT_GE(static_cast<double>(h.samples), 0.99 * static_cast<double>(good));
  EXPECT_EQ(h.checksum_failures, 0u);  // a cut sentence has no checksum at all
  // Timed by the rate: each cut sentence leaves a one-sample gap, seen at the next good one (a cut last
  // sentence has none after it).
  EXPECT_EQ(h.lost_packets, static_cast<std::uint64_t>(st.cut) - (n % 50 == 0 ? 1u : 0u));
  const auto live = liveSamples(log);
  ASSERT_GE(live.size(), 2u);
  EXPECT_NEAR(live[1].dt_s, 1.0 / 400.0, 1e-15);
  // Specific force as sent: a level unit reads -g on z.
  EXPECT_NEAR(live[5].accel_m_s2.z(), -9.80665, 1e-6);
  // Measured over the last host second: 400 lines/s less one cut in 50, within the pacing jitter.
  EXPECT_NEAR(rate_hz, 400.0 * (1.0 - 1.0 / 50.0), 400.0 * 0.1);
}

TEST(LiveText, PtyUnplugAndReplugIsSurvivedWithTheGapFlagged) {
  const std::string input = test::writeMotionFile("text_replug.txt", 2070);
  const std::string link = test::scratchPath("text-replug-link");
  const QStringList args{QStringLiteral("--input"), QString::fromStdString(input), QStringLiteral("--protocol"),
                         QStringLiteral("text"), QStringLiteral("--link"), QString::fromStdString(link),
                         QStringLiteral("--start-after"), QStringLiteral("0.5")};
  auto emu = startTextEmulator(args);
  ASSERT_TRUE(emu);
  live::LiveController c;
  test::BatchLog log;
  log.attach(c);
  QString error;
  QObject::connect(&c, &live::LiveController::sessionError, &c, [&](const QString& m) { error = m; });
  live::SessionRequest r;
  r.kind = live::SessionRequest::Kind::Text;
  r.text.port = QString::fromStdString(link);
  r.pipeline = test::testPipelineOptions();
  c.start(r);
  ASSERT_TRUE(test::waitFor([&] { return log.samples >= 300; }, 5000)) << log.samples;
  // Unplug: the device goes away mid-stream (its node too).
  emu->terminate();
  emu->waitForFinished(3000);
  ASSERT_TRUE(test::waitFor([&] { return log.batches.back()->health.state == live::LinkState::LinkLost; }, 4000));
  const std::size_t before = log.samples;
  QThread::msleep(600);
  auto again = startTextEmulator(args);  // replug: a fresh device whose clock starts again at 0
  ASSERT_TRUE(again);
  ASSERT_TRUE(test::waitFor([&] { return log.samples >= before + 300; }, 5000)) << log.samples;
  const auto h = log.batches.back()->health;
  c.stop();
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 3000));
  again->terminate();
  again->waitForFinished(3000);
  EXPECT_TRUE(error.isEmpty()) << error.toStdString();
  EXPECT_EQ(h.state, live::LinkState::Streaming);
  EXPECT_EQ(h.link_losses, 1u);
  // Exactly one sample flagged after the outage, timed by the host clock (>= the 0.6 s unplugged).
  const auto live = liveSamples(log);
  std::size_t flagged = 0;
  for (std::size_t i = 1; i < live.size(); ++i) {
    ASSERT_GT(live[i].time_s, live[i - 1].time_s) << i;
    if (live[i].has(sample_flags::kGap)) {
      ++flagged;
      EXPECT_TRUE(live[i].has(sample_flags::kHostTime));
      EXPECT_GT(live[i].dt_s, 0.6);
      EXPECT_LT(live[i].dt_s, 5.0);
    }
  }
  EXPECT_EQ(flagged, 1u);
}

TEST(LiveText, ADeviceAtTheWrongBaudRateFailsClearlyWithItsBadLinesCounted) {
  const std::string link = test::scratchPath("text-garbage-link");
  test::PtyDevice dev(link, test::PtyDevice::Mode::Garbage);
  ASSERT_TRUE(dev.plug());
  live::LiveController c;
  test::BatchLog log;
  log.attach(c);
  QString error;
  QObject::connect(&c, &live::LiveController::sessionError, &c, [&](const QString& m) { error = m; });
  live::SessionRequest r;
  r.kind = live::SessionRequest::Kind::Text;
  r.text.port = QString::fromStdString(link);
  r.text.baud = 9600;
  QElapsedTimer clock;
  clock.start();
  c.start(r);
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 4000));
  EXPECT_LT(clock.elapsed(), 2500);
  EXPECT_TRUE(error.contains(QStringLiteral("no valid row"))) << error.toStdString();
  EXPECT_TRUE(error.contains(QStringLiteral("wrong baud rate"))) << error.toStdString();
  EXPECT_EQ(log.samples, 0u);
  EXPECT_GT(log.batches.back()->health.bad_lines, 0u);
}

TEST(LiveText, StrapdownRecordWithProtocolTextAndReplayOfTheRun) {
  const std::string input = test::writeMotionFile("text_rec.txt", 828);  // 4 s
  const std::string link = test::scratchPath("text-rec-link");
  auto emu = startTextEmulator({QStringLiteral("--input"), QString::fromStdString(input), QStringLiteral("--protocol"),
                                QStringLiteral("text"), QStringLiteral("--link"), QString::fromStdString(link),
                                QStringLiteral("--no-header"), QStringLiteral("--start-after"), QStringLiteral("1")});
  ASSERT_TRUE(emu);
  const std::string run = test::scratchPath("text_rec_run");
  QProcess rec;
  rec.start(QStringLiteral(STRAPDOWN_CLI_PATH),
            {QStringLiteral("record"), QStringLiteral("--protocol"), QStringLiteral("text"), QStringLiteral("--port"),
             QString::fromStdString(link), QStringLiteral("--columns"),
             QStringLiteral("time_s,gx,gy,gz,ax,ay,az,temp"), QStringLiteral("--duration"), QStringLiteral("3"),
             QStringLiteral("--output"), QString::fromStdString(run), QStringLiteral("--quiet")});
  ASSERT_TRUE(rec.waitForFinished(10000));
  emu->terminate();
  emu->waitForFinished(3000);
  EXPECT_EQ(rec.exitCode(), 0) << rec.readAllStandardError().toStdString();
  const RunInfo info = inspectRun(run);
  ASSERT_TRUE(info.valid) << info.error;
  EXPECT_EQ(info.state, "closed");
  const std::string meta = test::readFile(run + "/" + run_files::kMetadata);
  EXPECT_NE(meta.find("\"columns_from\": \"operator\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"columns\": \"time_s,gx,gy,gz,ax,ay,az,temp\""), std::string::npos) << meta;
  // Whatever part of the 3 s the loaded machine left after the process start and the device's 1 s of
  // silence (at 207 Hz), none rejected.
  EXPECT_GT(info.samples_in_metadata, 100u);
  EXPECT_NE(meta.find("\"bad_lines\": 0"), std::string::npos) << meta;
  // The run replays like any other.
  live::LiveController c;
  test::BatchLog log;
  log.attach(c);
  live::SessionRequest r;
  r.kind = live::SessionRequest::Kind::Replay;
  r.path = run;
  r.speed = 0.0;
  c.start(r);
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 5000));
  EXPECT_EQ(log.samples, info.samples_in_metadata);
}

TEST(LiveText, RecordRefusesAMappingItCannotUseBeforeOpeningAnyDevice) {
  const std::string run = test::scratchPath("text_usage_run");
  auto r = test::runCli({"record", "--protocol", "vectornav", "--udp", "5999", "--output", run});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--sample-rate"), std::string::npos) << r.err;
  r = test::runCli({"record", "--protocol", "text", "--port", "/dev/null", "--columns", "time [fortnights],gx,gy,gz,ax,ay,az",
                    "--output", run});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown unit 'fortnights'"), std::string::npos) << r.err;
  r = test::runCli({"record", "--protocol", "dmu", "--udp", "5999", "--output", run});
  EXPECT_EQ(r.code, 2);
  r = test::runCli({"record", "--protocol", "text", "--port", "/dev/null", "--udp", "5999", "--output", run});
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(std::filesystem::exists(run));
}

}  // namespace
}  // namespace sd
