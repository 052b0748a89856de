// Issue 16's gap proofs against the real device emulator: a still imu300cc (simulated, then presented
// by `strapdown emulate` on a pseudo-terminal) is unplugged for 18 s and plugged back in. Unplug is
// the emulator ending (its pty and the --link symlink vanish, the application's reads fail), replug a
// new emulator on the same link, as a USB adapter re-appearing under its name.
//   1. `strapdown record` through the unplug, then `strapdown process RUN --aiding zupt`: the final
//      offset <= 0.5 m and speed <= 0.05 m/s (it was 94 m and 7.3 m/s with the gap as one step).
//   2. The live pipeline (LiveController, aided) after the gap stays within its 1-sigma of the still
//      truth, and the recorded run processed offline gives the identical solution (live == offline).
// Each test lasts ~35 s of wall time (the unplug is real time).

#include <gtest/gtest.h>

#include <QProcess>
#include <QThread>
#include <regex>

#include "core/io/run_format.hpp"
#include "core/nav/geodesy.hpp"
#include "tests/live/live_test_util.hpp"

#if defined(STRAPDOWN_LIVE_HAVE_SERIAL) && __has_include("core/io/dmu_device.hpp")

namespace sd {
namespace {

constexpr double kLatDeg = 40.752169, kLonDeg = -89.672332, kHeightM = 250.0;  // the simulator's default
constexpr int kUnplugMs = 18000;

// A still imu300cc, 60 s (the emulator stops at the file's end; every stretch here is shorter).
std::string stillFile(const std::string& name) {
  const std::string path = test::scratchPath(name);
  QProcess p;
  p.start(QStringLiteral(STRAPDOWN_CLI_PATH),
          {QStringLiteral("simulate"), QStringLiteral("--scenario"), QStringLiteral("static"), QStringLiteral("--imu"),
           QStringLiteral("imu300cc"), QStringLiteral("--duration"), QStringLiteral("60"), QStringLiteral("--seed"),
           QStringLiteral("4"), QStringLiteral("--output"), QString::fromStdString(path)});
  if (!p.waitForFinished(30000) || p.exitCode() != 0) return {};
  return path;
}

std::unique_ptr<QProcess> startEmulator(const std::string& input, const std::string& link) {
  auto p = std::make_unique<QProcess>();
  p->start(QStringLiteral(STRAPDOWN_CLI_PATH),
           {QStringLiteral("emulate"), QStringLiteral("--input"), QString::fromStdString(input),
            QStringLiteral("--link"), QString::fromStdString(link), QStringLiteral("--max-seconds"),
            QStringLiteral("60")});
  if (!p->waitForStarted(3000)) return nullptr;
  if (!test::waitFor([&] { return p->canReadLine(); }, 5000)) return nullptr;
  return p;
}

void unplug(QProcess& p) {
  p.terminate();  // SIGTERM: the emulator closes its pty and removes the link
  if (!p.waitForFinished(3000)) {
    p.kill();
    p.waitForFinished(1000);
  }
}

// Runs the event loop for `ms` (the controller's signals keep flowing).
void spin(int ms) { test::waitFor([] { return false; }, ms); }

struct Summary {
  double horizontal_m = 1e9, speed_m_s = 1e9;
};

Summary parseProcessSummary(const std::string& out) {
  Summary s;
  std::smatch m;
  if (std::regex_search(out, m, std::regex(R"(horizontal ([-0-9.]+) m)"))) s.horizontal_m = std::stod(m[1]);
  if (std::regex_search(out, m, std::regex(R"(velocity\s+N ([-0-9.]+)\s+E ([-0-9.]+)\s+D ([-0-9.]+) m/s)"))) {
    s.speed_m_s = std::sqrt(std::pow(std::stod(m[1]), 2) + std::pow(std::stod(m[2]), 2) + std::pow(std::stod(m[3]), 2));
  }
  return s;
}

TEST(LiveGaps, RecordThroughAn18sUnplugThenProcessWithZuptEndsWhereTheUnitStood) {
  const std::string input = stillFile("gap_still.txt");
  ASSERT_FALSE(input.empty()) << "strapdown simulate failed";
  const std::string link = test::scratchPath("gap-link-rec");
  const std::string run = test::scratchPath("gap_run");
  auto emu = startEmulator(input, link);
  ASSERT_TRUE(emu) << "emulator did not start";
  QProcess rec;
  rec.start(QStringLiteral(STRAPDOWN_CLI_PATH),
            {QStringLiteral("record"), QStringLiteral("--port"), QString::fromStdString(link),
             QStringLiteral("--duration"), QStringLiteral("33"), QStringLiteral("--output"),
             QString::fromStdString(run), QStringLiteral("--quiet")});
  ASSERT_TRUE(rec.waitForStarted(3000));
  spin(8000);  // the 5 s start-of-run rest and a few seconds more
  unplug(*emu);
  spin(kUnplugMs);
  emu = startEmulator(input, link);
  ASSERT_TRUE(emu) << "emulator did not restart";
  ASSERT_TRUE(test::waitFor([&] { return rec.state() == QProcess::NotRunning; }, 20000));
  unplug(*emu);
  ASSERT_EQ(rec.exitCode(), 0) << rec.readAllStandardError().toStdString();
  const RunInfo info = inspectRun(run);
  EXPECT_EQ(info.state, "closed");

  QProcess proc;
  proc.start(QStringLiteral(STRAPDOWN_CLI_PATH),
             {QStringLiteral("process"), QString::fromStdString(run), QStringLiteral("--init-lla"),
              QStringLiteral("%1,%2,%3").arg(kLatDeg, 0, 'f', 6).arg(kLonDeg, 0, 'f', 6).arg(kHeightM),
              QStringLiteral("--aiding"), QStringLiteral("zupt")});
  ASSERT_TRUE(proc.waitForFinished(60000));
  const std::string out = proc.readAllStandardOutput().toStdString();
  ASSERT_EQ(proc.exitCode(), 0) << out << proc.readAllStandardError().toStdString();
  const Summary s = parseProcessSummary(out);
  std::printf("record through an 18 s unplug, process --aiding zupt:\n%s", out.c_str());
  EXPECT_LE(s.horizontal_m, 0.5) << out;
  EXPECT_LE(s.speed_m_s, 0.05) << out;
  // The unplug is in the run as a gap of the unplugged time (and the reconnect), not lost silently.
  EXPECT_NE(out.find("gaps"), std::string::npos) << out;
}

TEST(LiveGaps, LivePipelineAfterAn18sGapStaysWithinItsSigmaAndEqualsOffline) {
  const std::string input = stillFile("gap_still_live.txt");
  ASSERT_FALSE(input.empty());
  const std::string link = test::scratchPath("gap-link-live");
  const std::string run = test::scratchPath("gap_run_live");
  auto emu = startEmulator(input, link);
  ASSERT_TRUE(emu);

  live::LiveController c;
  test::BatchLog log;
  log.attach(c);
  live::SessionRequest r;
  r.kind = live::SessionRequest::Kind::Serial;
  r.serial.port = QString::fromStdString(link);
  r.pipeline.initial.lat_rad = units::degToRad(kLatDeg);
  r.pipeline.initial.lon_rad = units::degToRad(kLonDeg);
  r.pipeline.initial.height_m = kHeightM;
  r.pipeline.aiding = AidingMode::Zupt;
  r.record_dir = run;
  c.start(r);
  ASSERT_TRUE(test::waitFor([&] { return log.samples >= 207u * 7u; }, 12000)) << log.samples;
  unplug(*emu);
  spin(kUnplugMs);
  emu = startEmulator(input, link);
  ASSERT_TRUE(emu);
  const std::size_t before = log.samples;
  ASSERT_TRUE(test::waitFor([&] { return log.samples >= before + 207u * 6u; }, 15000)) << log.samples;
  c.stop();
  ASSERT_TRUE(test::waitFor([&] { return log.final_seen; }, 5000));
  unplug(*emu);

  std::vector<PipelineOutput> live_out;
  std::size_t gap_outputs = 0;
  for (const auto& b : log.batches) {
    for (const auto& o : b->outputs) {
      live_out.push_back(o);
      if (o.gap_before_s > 0.0) ++gap_outputs;
    }
  }
  ASSERT_GT(live_out.size(), 207u * 12u);
  EXPECT_GE(gap_outputs, 1u);
  // Within its 1-sigma of the still truth (the start) at every output after the gap: position per
  // axis, and speed against the 1 m/s that a ZUPT-held still unit never approaches.
  const Geodetic truth{r.pipeline.initial.lat_rad, r.pipeline.initial.lon_rad, kHeightM};
  bool after = false;
  double worst_ratio = 0.0;
  for (const PipelineOutput& o : live_out) {
    after = after || o.gap_before_s > 0.0;
    if (!after) continue;
    const Eigen::Vector3d ned = nedFromGeodetic(o.nav.position(), truth);
    for (int i = 0; i < 2; ++i) worst_ratio = std::max(worst_ratio, std::abs(ned[i]) / o.sigma_pos_ned_m[i]);
  }
  const PipelineOutput& last = live_out.back();
  const Eigen::Vector3d ned = nedFromGeodetic(last.nav.position(), truth);
  std::printf("live, 18 s gap: final N %.4f E %.4f m (1-sigma %.2f, %.2f m), speed %.5f m/s, worst |error|/sigma %.4f\n",
              ned.x(), ned.y(), last.sigma_pos_ned_m.x(), last.sigma_pos_ned_m.y(), last.nav.vel_n_m_s.norm(),
              worst_ratio);
  EXPECT_LT(worst_ratio, 1.0);
  EXPECT_LT(last.nav.vel_n_m_s.norm(), 0.05);

  // Offline: the recorded run through the same Pipeline gives the same doubles.
  const test::Reference ref = test::referenceRun(run, r.pipeline);
  ASSERT_EQ(ref.nav.size(), live_out.size());
  for (std::size_t k = 0; k < live_out.size(); ++k) {
    ASSERT_TRUE(test::sameNav(ref.nav[k], live_out[k].nav)) << "output " << k;
  }
}

}  // namespace
}  // namespace sd

#endif
