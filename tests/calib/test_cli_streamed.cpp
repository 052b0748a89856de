// detect, align, calibrate and allan read their input in passes (issue 19); here each command's output
// is compared with the in-memory calib functions run on the whole recording as a vector.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "app/cli/commands.hpp"
#include "core/calib/alignment.hpp"
#include "core/calib/allan.hpp"
#include "core/calib/multi_position.hpp"
#include "core/calib/start_rest.hpp"
#include "core/calib/stationary_search.hpp"
#include "core/io/reader_factory.hpp"
#include "core/nav/gravity.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/motion_profile.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::runCli;
const std::string kLla = "40.752169,-89.672332,250";

std::string simulated(const std::string& name, std::vector<std::string> extra) {
  const auto path = test::scratchPath(name + ".txt");
  std::vector<std::string> argv = {"simulate", "--output", path, "--rate", "100"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = runCli(argv);
  EXPECT_EQ(r.code, 0) << r.err;
  return path;
}

// The samples as the commands see them (rates from increments).
std::vector<ImuSample> load(const std::string& path) {
  std::string error;
  auto reader = openReader(path, {}, error);
  EXPECT_TRUE(reader) << error;
  std::vector<ImuSample> v;
  for (ImuSample s; reader && reader->next(s);) {
    if (!s.has(sample_flags::kHasRates)) incrementToRate(s);
    s.flags |= sample_flags::kHasRates;
    v.push_back(s);
  }
  return v;
}

std::string flagsCsv(const std::vector<ImuSample>& v, const std::vector<DetectorOutput>& flags) {
  std::string csv = "time_s,statistic,threshold,stationary\n";
  char buf[128];
  for (std::size_t k = 0; k < v.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f,%.6g,%.6g,%d\n", v[k].time_s, flags[k].statistic, flags[k].threshold,
                  flags[k].stationary ? 1 : 0);
    csv += buf;
  }
  return csv;
}

std::string segmentLines(const std::vector<StationarySegment>& segs, const char* fmt) {
  std::string out;
  char buf[128];
  for (const auto& s : segs) {
    std::snprintf(buf, sizeof buf, fmt, s.t0_s, s.t1_s, s.t1_s - s.t0_s);
    out += buf;
  }
  return out;
}

// The lines of `text` that start with `prefix`, joined.
std::string linesStarting(const std::string& text, const std::string& prefix) {
  std::string out;
  for (const auto& l : test::lines(text))
    if (l.rfind(prefix, 0) == 0) out += l + "\n";
  return out;
}
}  // namespace

// The start rest (one pass), --rest (two) and the quietest block (a short declared rest: three).
TEST(CliStreamed, DetectFlagsEqualTheInMemoryDetector) {
  const auto path = simulated("push", {"--scenario", "seed_push", "--seed", "4"});
  const auto v = load(path);
  ASSERT_GT(v.size(), 2000u);  // 29 s at 100 Hz
  const DetectorOptions base = detectorDefaults(MotionProfile::Cart);

  StartRestOptions ro;
  ro.false_alarm = 1e-6;
  StartRestCheck check(ro, v.front().time_s - v.front().dt_s);
  for (const auto& s : v)
    if (check.add(s)) break;
  ASSERT_GE(check.stillSeconds(), ro.min_still_s);
  const auto start_rest = optionsFromRest(
      std::vector<ImuSample>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(check.stillSamples())), base);
  const auto [b, e] = indexRange(v, 1.0, 3.0);
  const auto given_rest = optionsFromRest(std::vector<ImuSample>(v.begin() + static_cast<std::ptrdiff_t>(b),
                                                                 v.begin() + static_cast<std::ptrdiff_t>(e)),
                                          base);
  const double dt = (v.back().time_s - v.front().time_s) / static_cast<double>(v.size() - 1);
  const auto quietest = optionsFromQuietestBlock(v, base, static_cast<std::size_t>(std::round(10.0 / dt)));

  struct Case {
    std::vector<std::string> args;
    DetectorOptions o;
    const char* rest;
  };
  for (const Case& c : {Case{{}, start_rest, "the start rest"}, Case{{"--rest", "1:3"}, given_rest, "(--rest)"},
                        Case{{"--rest-capture-s", "0.5"}, quietest, "the quietest 10 s block"}}) {
    const auto out = test::scratchPath("push_flags.csv");
    std::vector<std::string> argv = {"detect", path, "--output", out};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto r = runCli(argv);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find(c.rest), std::string::npos) << r.out;
    std::vector<DetectorOutput> flags;
    const auto segs = findStationarySegments(v, c.o, 1.0, &flags);
    EXPECT_GE(segs.size(), 2u);  // the start and the stop
    EXPECT_EQ(test::readFile(out), flagsCsv(v, flags)) << c.rest;
    EXPECT_EQ(linesStarting(r.out, "segment "), segmentLines(segs, "segment      %.3f - %.3f s (%.3f s)\n")) << c.rest;
  }
}

TEST(CliStreamed, CalibratePosesEqualTheInMemoryPoses) {
  const auto path = simulated("tumble", {"--scenario", "multi_position", "--imu", "adis16488", "--seed", "2"});
  const auto v = load(path);
  const double dt = (v.back().time_s - v.front().time_s) / static_cast<double>(v.size() - 1);
  DetectorOptions det;
  det.window = static_cast<int>(std::max(2L, std::lround(0.5 / dt)));
  det.seed_range = det.window - 1;
  det.multiplier = 5.0;
  det.glrt_gamma = glrtGammaFor(det.window, 0.001);
  det = optionsFromQuietestBlock(v, det, static_cast<std::size_t>(std::round(10.0 / dt)));
  std::vector<StationarySegment> segs;
  const auto means = staticPoseMeans(v, det, 2.0, 0.5, &segs);
  ASSERT_GE(means.size(), 12u);
  const auto r = runCli({"calibrate", path, "--init-lla", kLla});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(linesStarting(r.out, "pose "), segmentLines(segs, "pose         %.3f - %.3f s\n"));
  MultiPositionOptions mo;
  mo.g_m_s2 = normalGravity(std::sin(units::degToRad(40.752169)), 250.0);
  std::string error;
  const auto c = calibrateAccelerometers(means, mo, error);
  ASSERT_TRUE(c) << error;
  char buf[128];
  const double mg = 1e3 / units::kStandardGravity_m_s2;
  std::snprintf(buf, sizeof buf, "bias         %.4f %.4f %.4f mg\n", c->bias_m_s2.x() * mg, c->bias_m_s2.y() * mg,
                c->bias_m_s2.z() * mg);
  EXPECT_EQ(linesStarting(r.out, "bias "), buf);
}

TEST(CliStreamed, AlignWindowsEqualTheInMemoryAlignment) {
  const auto path = simulated("still", {"--scenario", "static", "--duration", "200", "--seed", "3"});
  const auto v = load(path);
  AlignmentOptions ao;
  ao.lat_rad = units::degToRad(40.752169);
  ao.height_m = 250.0;
  const double dt = (v.back().time_s - v.front().time_s) / static_cast<double>(v.size() - 1);
  DetectorOptions det;
  det.window = static_cast<int>(std::max(2L, std::lround(1.0 / dt)));
  det.seed_range = det.window - 1;
  det.multiplier = 5.0;
  det.glrt_gamma = glrtGammaFor(det.window, 0.001);
  det = optionsFromQuietestBlock(v, det, static_cast<std::size_t>(std::round(10.0 / dt)));
  AutoWindowOptions auto_opts;
  auto_opts.min_duration_s = 60.0;
  const auto seg = quietestWindow(v, det, ao, auto_opts);
  ASSERT_TRUE(seg);
  const auto [b, e] = indexRange(v, 20.0, 150.0);
  struct Case {
    std::vector<std::string> args;
    std::size_t begin, end;
  };
  for (const Case& c : {Case{{}, 0, v.size()}, Case{{"--window", "20:150"}, b, e}, Case{{"--auto"}, seg->begin, seg->end}}) {
    std::vector<std::string> argv = {"align", path, "--init-lla", kLla, "--json"};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto r = runCli(argv);
    ASSERT_EQ(r.code, 0) << r.err;
    const AlignmentResult a = alignWindow(v, c.begin, c.end, ao);
    char buf[256];
    std::snprintf(buf, sizeof buf, "{\"roll_deg\": %.6f, \"pitch_deg\": %.6f, ", units::radToDeg(a.euler.roll_rad),
                  units::radToDeg(a.euler.pitch_rad));
    EXPECT_EQ(r.out.rfind(buf, 0), 0u) << r.out;
    std::snprintf(buf, sizeof buf, "\"window\": {\"t0_s\": %.6f, \"t1_s\": %.6f, \"samples\": %zu", a.t0_s, a.t1_s,
                  a.samples);
    EXPECT_NE(r.out.find(buf), std::string::npos) << r.out << "\nexpected " << buf;
  }
}

TEST(CliStreamed, AllanCurveEqualsTheInMemoryCurve) {
  const auto path = simulated("rest", {"--scenario", "static", "--duration", "400", "--seed", "5"});
  const auto v = load(path);
  std::string error;
  const auto a = allanDeviation(v, {}, error);
  ASSERT_TRUE(a) << error;
  const auto out = test::scratchPath("rest_allan.csv");
  const auto r = runCli({"allan", path, "--output", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = test::lines(test::readFile(out));
  ASSERT_EQ(rows.size(), a->points.size() + 1);
  char buf[512];
  for (std::size_t k = 0; k < a->points.size(); ++k) {
    const auto& p = a->points[k];
    int len = std::snprintf(buf, sizeof buf, "%.9g,%zu,%zu", p.tau_s, p.m, p.terms);
    for (int i = 0; i < 6; ++i) len += std::snprintf(buf + len, sizeof buf - static_cast<std::size_t>(len), ",%.9g", p.adev(i));
    EXPECT_EQ(rows[k + 1], buf);
  }
}

// A FIFO can be read once: its copy is what every pass reads, and messages name the FIFO.
TEST(CliStreamed, AFifoIsReadInPassesToo) {
  const auto path = simulated("fifo_src", {"--scenario", "static", "--duration", "120", "--seed", "6"});
  std::string text = test::readFile(path);
  text += "0.5 1 2 3\n";  // one bad row at the end (time goes backwards, too few columns): a message
  const auto file = test::writeFile("fifo_copy.txt", text);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"align", "@", "--init-lla", kLla}, std::vector<std::string>{"allan", "@"},
        std::vector<std::string>{"detect", "@", "--rest-capture-s", "0.5"}}) {
    auto with = [&](const std::string& input) {
      auto a = args;
      a[1] = input;
      return a;
    };
    const auto fifo = test::scratchPath("calib_fifo");
    ::unlink(fifo.c_str());
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::thread writer([&] {
      const int fd = ::open(fifo.c_str(), O_WRONLY);
      for (std::size_t done = 0; fd >= 0 && done < text.size();) {
        const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
        if (w <= 0) break;
        done += static_cast<std::size_t>(w);
      }
      if (fd >= 0) ::close(fd);
    });
    const auto piped = runCli(with(fifo));
    writer.join();
    const auto direct = runCli(with(file));
    ASSERT_EQ(direct.code, 0) << direct.err;
    EXPECT_EQ(piped.code, 0) << piped.err;
    EXPECT_EQ(piped.out, direct.out) << args[0];
    std::string err = direct.err;
    for (auto at = err.find(file); at != std::string::npos; at = err.find(file, at + fifo.size()))
      err.replace(at, file.size(), fifo);
    EXPECT_NE(err.find(fifo + ":"), std::string::npos) << err;
    EXPECT_EQ(piped.err, err) << args[0];
  }
}
