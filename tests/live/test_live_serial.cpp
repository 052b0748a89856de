// The serial source against a pseudo-terminal DMU (pty_device.hpp): handshake, streaming at the
// 38400-baud rate, unplug/replug by symlink, wrong-baud and absent devices, and determinism of a live
// session against the replay of its recording.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/io/run_reader.hpp"
#include "tests/live/live_test_util.hpp"
#include "tests/live/pty_device.hpp"

#ifdef STRAPDOWN_LIVE_HAVE_SERIAL
#include "core/io/dmu_decoder.hpp"
#include "core/nav/units.hpp"

namespace sd {
namespace {

using live::LinkState;
using live::LiveController;
using live::SessionRequest;

SessionRequest serialRequest(const std::string& link, const std::string& record_dir = {}) {
  SessionRequest r;
  r.kind = SessionRequest::Kind::Serial;
  r.serial.port = QString::fromStdString(link);
  r.pipeline = test::testPipelineOptions();
  r.record_dir = record_dir;
  return r;
}

double cpuSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

LinkState lastState(const test::BatchLog& log) {
  return log.batches.empty() ? LinkState::Idle : log.batches.back()->health.state;
}

// Compares decoded raw counts with what the device sent (the decoder keeps counts in ImuSample::raw).
bool sameCounts(const ImuSample& s, const dmu::RawPacket& p) {
  return s.raw[0] == p.rate[0] && s.raw[1] == p.rate[1] && s.raw[2] == p.rate[2] && s.raw[3] == p.accel[0] &&
         s.raw[4] == p.accel[1] && s.raw[5] == p.accel[2] && s.raw[7] == p.timer;
}

TEST(LiveSerial, HandshakeStreamsAtTheLinkRateAndReplaysIdentically) {
  const std::string link = test::scratchPath("dmu-link-a");
  const std::string run = test::scratchPath("serial_run_a");
  test::PtyDevice dev(link);
  ASSERT_TRUE(dev.plug());
  test::BatchLog log;
  {
    LiveController c;
    log.attach(c);
    c.start(serialRequest(link, run));
    // 2 s of streaming: the first second fills the rate window, the second measures it.
    ASSERT_TRUE(test::waitFor([&] { return log.samples >= 2 * 207 + 50; }, 5000)) << log.samples;
    const auto& h = log.batches.back()->health;
    EXPECT_EQ(h.state, LinkState::Streaming);
    // 207 Hz nominal; the window is about 1 s of host time, so +-3 % covers timer granularity.
    EXPECT_NEAR(h.measured_rate_hz, 207.0, 207.0 * 0.03);
    EXPECT_EQ(h.checksum_failures, 0u);
    EXPECT_EQ(h.lost_packets, 0u);
    EXPECT_EQ(h.nominal_rate_hz, 207.0);
    EXPECT_LT(h.processing_latency_ms, 50.0);
    c.stop();
    ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 3000));
    EXPECT_TRUE(c.shutdown(2000));
  }
  const auto sent = dev.sent();
  dev.unplug();
  // Every sample the UI saw is in the run, and both equal the device's packets in order.
  std::vector<ImuSample> live_samples;
  std::vector<NavState> live_nav;
  for (const auto& b : log.batches) {
    live_samples.insert(live_samples.end(), b->samples.begin(), b->samples.end());
    for (const auto& o : b->outputs) live_nav.push_back(o.nav);
  }
  ASSERT_GE(sent.size(), live_samples.size());
  for (std::size_t k = 0; k < live_samples.size(); ++k) ASSERT_TRUE(sameCounts(live_samples[k], sent[k])) << k;
  const RunInfo info = inspectRun(run);
  EXPECT_EQ(info.state, "closed");
  EXPECT_EQ(info.samples_in_metadata, live_samples.size());
  EXPECT_EQ(std::filesystem::file_size(run + "/raw.bin") % dmu::kPacketSize, 0u);

  // Determinism: the replay of the recording gives the live session's outputs bit for bit.
  test::BatchLog replay;
  {
    LiveController c;
    replay.attach(c);
    SessionRequest r;
    r.path = run;
    r.speed = 0.0;
    r.pipeline = test::testPipelineOptions();
    c.start(r);
    ASSERT_TRUE(test::waitFor([&] { return replay.final_seen; }, 5000));
  }
  std::vector<NavState> replay_nav;
  for (const auto& b : replay.batches)
    for (const auto& o : b->outputs) replay_nav.push_back(o.nav);
  ASSERT_EQ(replay_nav.size(), live_nav.size());
  for (std::size_t k = 0; k < live_nav.size(); ++k) ASSERT_TRUE(test::sameNav(live_nav[k], replay_nav[k])) << k;
}

TEST(LiveSerial, UnplugAndReplugReconnectsMarksTheGapAndLosesNothingBefore) {
  const std::string link = test::scratchPath("dmu-link-b");
  const std::string run = test::scratchPath("serial_run_b");
  test::PtyDevice dev(link);
  ASSERT_TRUE(dev.plug());
  test::BatchLog log;
  std::vector<dmu::RawPacket> before;
  double replug_to_stream_s = 0.0, cpu_share_unplugged = 0.0;
  {
    LiveController c;
    log.attach(c);
    c.start(serialRequest(link, run));
    ASSERT_TRUE(test::waitFor([&] { return log.samples >= 207; }, 5000));
    dev.unplug();
    before = dev.sent();
    ASSERT_TRUE(test::waitFor([&] { return lastState(log) == LinkState::LinkLost; }, 3000));
    // Unplugged for 0.6 s: the worker must sleep on its retry timer, not spin on errors.
    const double cpu0 = cpuSeconds();
    const std::int64_t w0 = live::steadyNowNs();
    test::waitFor([] { return false; }, 600);
    cpu_share_unplugged = (cpuSeconds() - cpu0) / (static_cast<double>(live::steadyNowNs() - w0) * 1e-9);
    ASSERT_TRUE(dev.plug());
    const std::int64_t replugged = live::steadyNowNs();
    ASSERT_TRUE(test::waitFor([&] { return lastState(log) == LinkState::Streaming; }, 3000));
    replug_to_stream_s = static_cast<double>(live::steadyNowNs() - replugged) * 1e-9;
    const std::size_t at_reconnect = log.samples;
    ASSERT_TRUE(test::waitFor([&] { return log.samples >= at_reconnect + 100; }, 3000));
    c.stop();
    ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 3000));
  }
  EXPECT_LT(replug_to_stream_s, 2.0);  // the brief: reconnect within 2 s of replug
  EXPECT_LT(cpu_share_unplugged, 0.3);  // whole test process incl. the pty thread; a spin would be ~1.0
  EXPECT_GE(log.batches.back()->health.link_losses, 1u);

  std::string error;
  auto reader = openRunReader(run, error);
  ASSERT_TRUE(reader) << error;
  std::vector<ImuSample> recorded;
  ImuSample s;
  while (reader->next(s)) recorded.push_back(s);
  ASSERT_GT(recorded.size(), before.size());
  // Every packet sent before the unplug was recorded, in order, exactly.
  for (std::size_t k = 0; k < before.size(); ++k) ASSERT_TRUE(sameCounts(recorded[k], before[k])) << k;
  // The first sample after the reconnect carries the gap flag; none before it does.
  for (std::size_t k = 0; k < before.size(); ++k) EXPECT_FALSE(recorded[k].has(sample_flags::kGap)) << k;
  EXPECT_TRUE(recorded[before.size()].has(sample_flags::kGap));
  const std::string events = test::readFile(run + "/events.csv");
  EXPECT_NE(events.find(",link_lost,"), std::string::npos);
  EXPECT_NE(events.find(",reconnected,"), std::string::npos);

  // raw.bin + raw_chunks.csv + the link_lost events re-decode to samples.csv exactly (docs/run-format.md).
  std::vector<double> gap_times;
  {
    std::istringstream in(events);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      if (line.find(",link_lost,") != std::string::npos) gap_times.push_back(std::stod(line));
    }
  }
  ASSERT_EQ(gap_times.size(), 1u);
  const std::string raw = test::readFile(run + "/raw.bin");
  std::istringstream chunks(test::readFile(run + "/raw_chunks.csv"));
  std::string line;
  std::getline(chunks, line);
  DmuDecoder decoder(DmuDecoder::Options{});
  std::size_t gap_index = 0, k = 0;
  while (std::getline(chunks, line)) {
    double host = 0.0;
    unsigned long long offset = 0, length = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%llu,%llu", &host, &offset, &length), 3);
    if (gap_index < gap_times.size() && host > gap_times[gap_index]) {
      decoder.markGap();
      ++gap_index;
    }
    decoder.feed(reinterpret_cast<const std::uint8_t*>(raw.data()) + offset, length, host);
    ImuSample d;
    while (decoder.next(d)) {
      ASSERT_LT(k, recorded.size());
      const ImuSample& e = recorded[k++];
      ASSERT_EQ(d.time_s, e.time_s) << k;
      ASSERT_EQ(d.dt_s, e.dt_s) << k;
      ASSERT_EQ(d.dtheta_rad, e.dtheta_rad) << k;
      ASSERT_EQ(d.dvel_m_s, e.dvel_m_s) << k;
      ASSERT_EQ(d.flags, e.flags) << k;
    }
  }
  EXPECT_EQ(k, recorded.size());
}

TEST(LiveSerial, PolledModeDeliversPackets) {
  const std::string link = test::scratchPath("dmu-link-poll");
  test::PtyDevice dev(link);
  ASSERT_TRUE(dev.plug());
  LiveController c;
  test::BatchLog log;
  log.attach(c);
  SessionRequest r = serialRequest(link);
  r.serial.polled = true;
  c.start(r);
  ASSERT_TRUE(test::waitFor([&] { return log.samples >= 50; }, 5000));
  const auto sent = dev.sent();
  std::vector<ImuSample> got;
  for (const auto& b : log.batches) got.insert(got.end(), b->samples.begin(), b->samples.end());
  ASSERT_GE(sent.size(), got.size());
  for (std::size_t k = 0; k < got.size(); ++k) EXPECT_TRUE(sameCounts(got[k], sent[k])) << k;
  EXPECT_TRUE(c.shutdown(2000));
}

TEST(LiveSerial, TheSettingsAxesTurnTheDevicesSamplesAndTheRunSaysSo) {
  // The window's sensor axes reach a DMU as they reach a text device: applied by the source, so the
  // recorded run is in body axes and its run.json names the map. 180 deg about x: y and z change sign.
  const std::string link = test::scratchPath("dmu-link-axes");
  const std::string run = test::scratchPath("serial_run_axes");
  test::PtyDevice dev(link);
  ASSERT_TRUE(dev.plug());
  std::vector<ImuSample> got;
  {
    LiveController c;
    test::BatchLog log;
    log.attach(c);
    SessionRequest r = serialRequest(link, run);
    r.serial.axes = "x,-y,-z";
    c.start(r);
    ASSERT_TRUE(test::waitFor([&] { return log.samples >= 50; }, 5000));
    c.stop();
    ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 3000));
    for (const auto& b : log.batches) got.insert(got.end(), b->samples.begin(), b->samples.end());
    EXPECT_TRUE(c.shutdown(2000));
  }
  const auto sent = dev.sent();
  dev.unplug();
  DmuDecoder::Options o;  // the same counts without the map
  ASSERT_GE(sent.size(), got.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    ASSERT_TRUE(sameCounts(got[k], sent[k])) << k;
    const double w_y = units::degToRad(dmu::rateDegS(sent[k].rate[1], o.rate_range_deg_s));
    const double f_z = -dmu::accelG(sent[k].accel[2], o.accel_range_g) * o.g_m_s2;  // Crossbow reports -f
    ASSERT_DOUBLE_EQ(got[k].gyro_rad_s.y(), -w_y) << k;
    ASSERT_DOUBLE_EQ(got[k].accel_m_s2.z(), -f_z) << k;
  }
  std::ifstream json(run + "/run.json");
  const std::string meta((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(meta.find("\"axes\": {\"spec\": \"x,-y,-z\"}"), std::string::npos) << meta;
  // A reflection never starts a session.
  LiveController c;
  QString message;
  QObject::connect(&c, &LiveController::sessionError, &c, [&](const QString& m) { message = m; });
  SessionRequest bad = serialRequest(link);
  bad.serial.axes = "x,y,-z";
  c.start(bad);
  ASSERT_TRUE(test::waitFor([&] { return !message.isEmpty(); }, 3000));
  EXPECT_TRUE(message.contains(QStringLiteral("reflection"))) << message.toStdString();
  EXPECT_TRUE(c.shutdown(2000));
}

void expectCleanFailure(test::PtyDevice::Mode mode, const char* name, const char* expected) {
  const std::string link = test::scratchPath(name);
  test::PtyDevice dev(link, mode);
  ASSERT_TRUE(dev.plug());
  LiveController c;
  QString message;
  QObject::connect(&c, &LiveController::sessionError, &c, [&](const QString& m) { message = m; });
  SessionRequest r = serialRequest(link);
  r.serial.ping_tries = 3;
  r.serial.handshake_timeout_ms = 200;
  const std::int64_t t0 = live::steadyNowNs();
  c.start(r);
  // 3 tries x 200 ms; generous slack for a loaded machine, but bounded: no hang.
  ASSERT_TRUE(test::waitFor([&] { return !message.isEmpty(); }, 3000));
  EXPECT_LT(static_cast<double>(live::steadyNowNs() - t0) * 1e-9, 2.0);
  EXPECT_TRUE(message.contains(QString::fromLatin1(expected))) << message.toStdString();
  EXPECT_TRUE(message.contains(QStringLiteral("38400 baud"))) << message.toStdString();
  std::printf("    error shown: %s\n", message.toStdString().c_str());
  EXPECT_TRUE(c.shutdown(2000));
}

TEST(LiveSerial, WrongBaudGarbageGivesAClearErrorAndNoHang) {
  expectCleanFailure(test::PtyDevice::Mode::Garbage, "dmu-garbage", "unexpected bytes");
}

TEST(LiveSerial, SilentDeviceGivesAClearErrorAndNoHang) {
  expectCleanFailure(test::PtyDevice::Mode::Silent, "dmu-silent", "no reply 'H' to 'R'");
}

TEST(LiveSerial, MissingPortGivesAClearError) {
  LiveController c;
  QString message;
  QObject::connect(&c, &LiveController::sessionError, &c, [&](const QString& m) { message = m; });
  c.start(serialRequest(test::scratchPath("no-such-port")));
  ASSERT_TRUE(test::waitFor([&] { return !message.isEmpty(); }, 3000));
  EXPECT_TRUE(message.contains(QStringLiteral("cannot open"))) << message.toStdString();
}

}  // namespace
}  // namespace sd

#endif  // STRAPDOWN_LIVE_HAVE_SERIAL
