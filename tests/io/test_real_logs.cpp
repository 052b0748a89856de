// Reading logs as published (issue 20 item 1) and the time, plausibility and pipe rules (issue 19
// items 2-4): two-row ';' headers, sample counters, --sample-rate, one implausible time stamp, absurd
// values, a number cut inside the last line, pipes, and the bounded warning summary.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fcntl.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

#include "core/io/csv_columns.hpp"
#include "core/io/reader_factory.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
struct Read {
  std::vector<ImuSample> samples;
  std::unique_ptr<SampleReader> reader;
  std::string error;
};
Read readAll(const std::string& path, ReaderOptions o = {}) {
  Read r;
  r.reader = openReader(path, o, r.error);
  if (!r.reader) return r;
  ImuSample s;
  while (r.reader->next(s)) r.samples.push_back(s);
  return r;
}
bool allFinite(const std::vector<ImuSample>& v) {
  for (const auto& s : v)
    if (!std::isfinite(s.time_s) || !std::isfinite(s.dt_s) || !s.gyro_rad_s.allFinite() || !s.accel_m_s2.allFinite() ||
        !s.dtheta_rad.allFinite() || !s.dvel_m_s.allFinite())
      return false;
  return true;
}
std::string hostile(const std::string& name) { return test::testData("hostile/" + name); }
}  // namespace

TEST(RealLogs, TwoRowHeaderNamesAreCombined) {
  EXPECT_EQ(headerNames({"Time (s);Vicon Orientation;;;;IMU Acceleration;;;IMU Gyroscope;;;",
                         ";W;X;Y;Z;X;Y;Z;X;Y;Z;"}),
            (std::vector<std::string>{"Time (s)", "Vicon Orientation W", "Vicon Orientation X", "Vicon Orientation Y",
                                      "Vicon Orientation Z", "IMU Acceleration X", "IMU Acceleration Y",
                                      "IMU Acceleration Z", "IMU Gyroscope X", "IMU Gyroscope Y", "IMU Gyroscope Z"}));
  // A group's unit goes after the axis, where the unit parser looks for it.
  EXPECT_EQ(headerNames({"t [ms],Gyroscope (deg/s),,", ",X,Y,Z"}),
            (std::vector<std::string>{"t [ms]", "Gyroscope X (deg/s)", "Gyroscope Y (deg/s)", "Gyroscope Z (deg/s)"}));
  // One header row, or two full rows (a title over names): the last row alone.
  EXPECT_EQ(headerNames({"a,b,c"}), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(headerNames({"x,y,z", "a,b,c"}), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(splitHeader("a;b;c;"), (std::vector<std::string>{"a", "b", "c"}));
}

TEST(RealLogs, RepoImuExcerptIsReadAsPublished) {
  // RepoIMU TStick static trial (Szczesna et al. 2016), first 300 rows as published: ';', two header
  // rows, time in s, acceleration m/s^2 and rate rad/s without units in the header (SI), z up.
  const std::string path = test::testData("real/repoimu_tstick_static_excerpt.csv");
  std::string error;
  EXPECT_EQ(detectFormat(path, error), "csv") << error;
  const auto r = readAll(path);
  ASSERT_TRUE(r.reader) << r.error;
  ASSERT_EQ(r.samples.size(), 300u);
  EXPECT_TRUE(r.reader->problems().empty());
  EXPECT_NEAR(r.samples[0].time_s, 0.01, 1e-12);
  EXPECT_NEAR(r.samples[0].dt_s, 0.01, 1e-12);
  // Row 3 of the file: accel -0.008888 0.18545 9.7905, gyro 0.008604 0.002842 0.005299.
  EXPECT_EQ(r.samples[0].accel_m_s2, Eigen::Vector3d(-0.008888, 0.18545, 9.7905));
  EXPECT_EQ(r.samples[0].gyro_rad_s, Eigen::Vector3d(0.008604, 0.002842, 0.005299));
  // The z-up sensor reads +g: the sign check says so (the axes map is the operator's, --axes).
  ASSERT_FALSE(r.reader->warnings().empty());
  bool sign_warning = false;
  for (const auto& w : r.reader->warnings().kept()) sign_warning |= w.reason.find("specific force z is +") != std::string::npos;
  EXPECT_TRUE(sign_warning);
}

TEST(RealLogs, TheWholeRecordsWhenPresent) {
  const char* env = std::getenv("STRAPDOWN_SHARED_DIR");
  const std::string dir = std::string(env ? env : STRAPDOWN_SHARED_DIR) + "/data/real/";
  if (!std::ifstream(dir + "TStick_Test01_Static.csv")) GTEST_SKIP() << "no ../shared/data/real";
  const auto t = readAll(dir + "TStick_Test01_Static.csv");
  ASSERT_TRUE(t.reader) << t.error;
  EXPECT_EQ(t.samples.size(), 18154u);  // every row: 181.54 s at 100 Hz
  EXPECT_TRUE(t.reader->problems().empty());
  EXPECT_NEAR(t.samples.back().time_s, 181.54, 1e-9);
  // x-io Gait-Tracking: units in the header, ~200 exact duplicate rows (rejected, each counted once).
  const auto w = readAll(dir + "short_walk.csv");
  ASSERT_TRUE(w.reader) << w.error;
  EXPECT_GT(w.samples.size(), 10000u);
  EXPECT_TRUE(allFinite(w.samples));
  EXPECT_LE(summarise(w.reader->problems()).size(), 10u + w.reader->problems().kinds().size());
}

TEST(RealLogs, NoTimeColumnTakesTheSampleRate) {
  const auto path = test::writeFile("rl_notime.csv", "gx,gy,gz,ax,ay,az\n0,0,0,0,0,-9.8\n0,0,0,0,0,-9.8\n0,0,0,0,0,-9.8\n");
  auto r = readAll(path);
  EXPECT_FALSE(r.reader);
  EXPECT_NE(r.error.find("no time column"), std::string::npos) << r.error;
  ReaderOptions o;
  o.sample_rate_hz = 50.0;
  r = readAll(path, o);
  ASSERT_TRUE(r.reader) << r.error;
  ASSERT_EQ(r.samples.size(), 3u);
  EXPECT_NEAR(r.samples[2].time_s, 0.04, 1e-15);
  EXPECT_NEAR(r.samples[0].dt_s, 0.02, 1e-15);
  ASSERT_EQ(r.reader->warnings().count(), 1u);  // said once
  EXPECT_EQ(r.reader->warnings().kept()[0].message(),
            path + ": byte 0: no time column: time taken from the sample index at 50 Hz (3 rows)");
}

TEST(RealLogs, ACounterIsNeverATimeButGivesOneWithTheRate) {
  const auto path = test::writeFile("rl_counter.csv",
                                    "PacketCounter,gx,gy,gz,ax,ay,az\n"
                                    "65534,0,0,0,0,0,-9.8\n65535,0,0,0,0,0,-9.8\n0,0,0,0,0,0,-9.8\n"
                                    "1,0,0,0,0,0,-9.8\n4,0,0,0,0,0,-9.8\n5,0,0,0,0,0,-9.8\n");
  auto r = readAll(path);
  EXPECT_FALSE(r.reader);
  EXPECT_EQ(r.error, path + ":1: column 1 'PacketCounter' is a sample counter, not a time; give the sample rate "
                            "(--sample-rate HZ)");
  ReaderOptions o;
  o.sample_rate_hz = 100.0;
  r = readAll(path, o);
  ASSERT_TRUE(r.reader) << r.error;
  ASSERT_EQ(r.samples.size(), 6u);
  EXPECT_NEAR(r.samples[2].time_s, 0.02, 1e-12);  // through the 16-bit wrap
  EXPECT_NEAR(r.samples[4].time_s, 0.06, 1e-12);  // two lost samples: a gap, kept and flagged
  EXPECT_TRUE(r.samples[4].has(sample_flags::kGap));
  EXPECT_NEAR(r.samples[4].dt_s, 0.03, 1e-12);
}

TEST(RealLogs, CoarseStampsGiveWayToTheSampleIndexWithCounts) {
  // Stamps with 10 ms resolution on a 200 Hz stream: every other stamp repeats.
  std::string text = "time_s,gx,gy,gz,ax,ay,az\n";
  for (int k = 0; k < 400; ++k) text += std::to_string(0.01 * (k / 2)) + ",0,0,0,0,0,-9.8\n";
  const auto path = test::writeFile("rl_coarse.csv", text);
  auto plain = readAll(path);
  ASSERT_TRUE(plain.reader);
  EXPECT_EQ(plain.samples.size(), 200u);  // without the rate: duplicates rejected
  EXPECT_EQ(plain.reader->problems().count(), 200u);
  ReaderOptions o;
  o.sample_rate_hz = 200.0;
  const auto r = readAll(path, o);
  ASSERT_TRUE(r.reader) << r.error;
  ASSERT_EQ(r.samples.size(), 400u);
  EXPECT_TRUE(r.reader->problems().empty());
  EXPECT_NEAR(r.samples[399].time_s, 399 * 0.005, 1e-9);
  ASSERT_EQ(r.reader->warnings().count(), 1u);
  EXPECT_EQ(r.reader->warnings().kept()[0].reason,
            "time taken from the sample index at 200 Hz, not from the file's time stamps: of 399 steps, 200 repeat a "
            "stamp and 199 differ from the 0.005 s step by more than 10 %");
  // Good stamps at the given rate are kept (they carry the gaps).
  const auto good = readAll(test::testData("samples.csv"), [] {
    ReaderOptions g;
    g.sample_rate_hz = 207.0;
    return g;
  }());
  ASSERT_TRUE(good.reader) << good.error;
  for (const auto& w : good.reader->warnings().kept()) EXPECT_EQ(w.reason.find("time taken"), std::string::npos);
}

TEST(RealLogs, OneImplausibleTimeStampIsRejectedAlone) {
  const auto path = hostile("read_one_bad_time.csv");
  const auto r = readAll(path);
  ASSERT_TRUE(r.reader) << r.error;
  EXPECT_EQ(r.samples.size(), 99u);  // 100 rows, one of them at 1000 s
  ASSERT_EQ(r.reader->problems().count(), 1u);
  EXPECT_EQ(r.reader->problems().kept()[0].message(),
            path + ":52: implausible time 1000 s: a jump of 999.5 s after 0.5 s that the next row (0.52 s) does not "
                   "follow; row rejected");
  EXPECT_NEAR(r.samples.back().time_s, 1.0, 1e-12);
  EXPECT_NEAR(r.samples[50].dt_s, 0.02, 1e-12);  // 0.52 follows 0.50: the lost row is a short gap
  // A real gap (the rows after it follow it) is kept as a gap.
  const auto g = readAll(hostile("read_real_gap.csv"));
  ASSERT_TRUE(g.reader) << g.error;
  EXPECT_EQ(g.samples.size(), 100u);
  EXPECT_TRUE(g.reader->problems().empty());
  EXPECT_TRUE(g.samples[50].has(sample_flags::kGap));
  EXPECT_NEAR(g.samples[50].dt_s, 0.51, 1e-12);
}

TEST(RealLogs, AbsurdValuesAreBadRowsAndNothingNonFiniteComesOut) {
  const auto path = hostile("read_absurd_values.csv");
  const auto r = readAll(path);
  ASSERT_TRUE(r.reader) << r.error;
  EXPECT_EQ(r.samples.size(), 37u);
  EXPECT_TRUE(allFinite(r.samples));
  const auto& p = r.reader->problems().kept();
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].message(), path + ":11: implausible acceleration 1e+308 m/s^2 (no IMU reads beyond 1e+04 m/s^2)");
  EXPECT_EQ(p[1].message(), path + ":21: implausible angular rate 1e+308 rad/s (no IMU reads beyond 1e+05 deg/s)");
  EXPECT_EQ(p[2].message(), path + ":31: implausible acceleration 1e+300 m/s^2 (no IMU reads beyond 1e+04 m/s^2)");
  ReaderOptions tight;
  tight.range.max_accel_m_s2 = 5.0;  // a configurable range: here every row (|f_z| = 9.8) is beyond it
  EXPECT_TRUE(readAll(path, tight).samples.empty());
}

TEST(RealLogs, ANumberCutInsideTheLastLineIsATruncatedLine) {
  const auto path = hostile("read_truncated_number.csv");
  const auto r = readAll(path);
  ASSERT_TRUE(r.reader) << r.error;
  EXPECT_EQ(r.samples.size(), 20u);
  ASSERT_EQ(r.reader->problems().count(), 1u);
  EXPECT_EQ(r.reader->problems().kept()[0].message(),
            path + ":22: truncated last line: its last number has 4 characters where the row before had 8");
}

TEST(RealLogs, PipesAndFifosAreReadCompletely) {
  // More than the 64 KiB format detection inspects, so a reader that re-opened the stream would lose rows.
  std::string text = "time_s,gx,gy,gz,ax,ay,az\n";
  std::size_t rows = 0;
  while (text.size() < 300000) {
    ++rows;
    text += std::to_string(0.005 * static_cast<double>(rows)) + ",0.001,0.002,0.003,0.1,0.2,-9.8\n";
  }
  const auto file = test::writeFile("rl_pipe.csv", text);
  const auto ref = readAll(file);
  ASSERT_EQ(ref.samples.size(), rows);
  auto feed = [&](const std::string& into) {
    const int fd = ::open(into.c_str(), O_WRONLY);
    for (std::size_t done = 0; fd >= 0 && done < text.size();) {
      const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    if (fd >= 0) ::close(fd);
  };
  const std::string fifo = test::scratchPath("rl_fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer(feed, fifo);
  const auto r = readAll(fifo);
  writer.join();
  ASSERT_TRUE(r.reader) << r.error;
  EXPECT_EQ(r.samples.size(), rows);
  EXPECT_EQ(r.reader->sourceName(), fifo);  // messages name the FIFO, not the buffer
  EXPECT_EQ(r.samples.back().time_s, ref.samples.back().time_s);
  // An anonymous pipe as /dev/fd/N (what a shell's <(cat f) gives).
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  std::thread w2([&] {
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t w = ::write(p[1], text.data() + done, text.size() - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    ::close(p[1]);
  });
  const auto r2 = readAll("/dev/fd/" + std::to_string(p[0]));
  w2.join();
  ::close(p[0]);
  ASSERT_TRUE(r2.reader) << r2.error;
  EXPECT_EQ(r2.samples.size(), rows);
}

TEST(RealLogs, WarningsAreSummarisedPerKind) {
  ProblemLog log;
  for (int i = 0; i < 200; ++i) log.add({"f.csv", static_cast<std::uint64_t>(i + 2), 0, "duplicate time 0.5 s after 0.5 s"});
  for (int i = 0; i < 3; ++i) log.add({"f.csv", 300, 0, "column 4: non-finite value 'inf'"});
  const auto lines = summarise(log);
  ASSERT_EQ(lines.size(), 12u);
  EXPECT_EQ(lines[0], "f.csv:2: duplicate time 0.5 s after 0.5 s");
  EXPECT_EQ(lines[10], "... 3 more of 'column: non-finite value' (3 in all)");
  EXPECT_EQ(lines[11], "... 190 more of 'duplicate time' (200 in all)");
}
