// The live text decoder against the file reader: the same bytes, cut into any pieces, give the same
// samples; hostile bytes are counted, never data. And the VectorNav sentences and their checksums.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <random>

#include "core/io/reader_factory.hpp"
#include "core/io/text_stream_decoder.hpp"
#include "core/io/vectornav.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {

std::vector<ImuSample> readFile(const std::string& path, const std::string& columns = "") {
  ReaderOptions o;
  o.format = "csv";
  o.columns = columns;
  std::string error;
  auto r = openReader(path, o, error);
  EXPECT_TRUE(r) << error;
  std::vector<ImuSample> out;
  ImuSample s;
  while (r && r->next(s)) out.push_back(s);
  return out;
}

std::vector<ImuSample> decode(TextStreamDecoder& d, const std::string& bytes, unsigned seed, double host0 = 0.0) {
  std::mt19937 rng(seed);
  std::vector<ImuSample> out;
  ImuSample s;
  double host = host0;
  for (std::size_t i = 0; i < bytes.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 40, bytes.size() - i);
    d.feed(reinterpret_cast<const std::uint8_t*>(bytes.data() + i), n, host);
    host += 0.001;
    i += n;
    while (d.next(s)) out.push_back(s);
  }
  return out;
}

// decode(), then the end of the stream: a partial last line and anything held back.
std::vector<ImuSample> decodeToEnd(TextStreamDecoder& d, const std::string& bytes, unsigned seed) {
  auto out = decode(d, bytes, seed);
  d.finish(1.0);
  ImuSample s;
  while (d.next(s)) out.push_back(s);
  return out;
}

void expectSame(const std::vector<ImuSample>& a, const std::vector<ImuSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Bit for bit: one parser, one sequencer.
    ASSERT_EQ(a[i].time_s, b[i].time_s) << i;
    ASSERT_EQ(a[i].dt_s, b[i].dt_s) << i;
    ASSERT_EQ(a[i].dtheta_rad, b[i].dtheta_rad) << i;
    ASSERT_EQ(a[i].dvel_m_s, b[i].dvel_m_s) << i;
    ASSERT_EQ(a[i].gyro_rad_s, b[i].gyro_rad_s) << i;
    ASSERT_EQ(a[i].accel_m_s2, b[i].accel_m_s2) << i;
    ASSERT_EQ(a[i].flags, b[i].flags) << i;
    ASSERT_TRUE(a[i].temperature_c == b[i].temperature_c ||
                (std::isnan(a[i].temperature_c) && std::isnan(b[i].temperature_c)))
        << i;
  }
}

// 400 rows at 100 Hz of an Arduino-style log in ms, deg/s and g, with a gap and three bad rows.
std::string arduinoLog(const char* eol) {
  std::string s = std::string("t_ms,gx [deg/s],gy [deg/s],gz [deg/s],ax [g],ay [g],az [g],temp") + eol;
  char buf[200];
  for (int i = 0; i < 400; ++i) {
    if (i == 200) continue;  // one row missing: a gap
    const double t = 10.0 * i + 5.0;
    std::snprintf(buf, sizeof buf, "%.1f,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,%.2f%s", t, 0.5 * std::sin(0.01 * i),
                  -0.25, 1.0 + 0.001 * i, 0.01, -0.02, -1.0 + 1e-4 * i, 24.0 + 0.01 * i, eol);
    s += buf;
    if (i == 50) s += std::string("10,20,30") + eol;                // too few columns
    if (i == 120) s += std::string("1220,x,1,1,1,1,1,1") + eol;    // not a number
    if (i == 300) s += std::string("3000,1,1,1,1,1,1,1") + eol;    // time goes back
  }
  return s;
}

}  // namespace

TEST(TextStreamDecoder, ReadsABytestreamExactlyAsTheFileReaderReadsTheFile) {
  const std::string bytes = arduinoLog("\n");
  const auto file = readFile(test::writeFile("arduino.csv", bytes));
  ASSERT_EQ(file.size(), 399u);
  for (unsigned seed : {1u, 2u, 3u}) {
    TextStreamDecoder d(TextStreamDecoder::Options{});
    ASSERT_TRUE(d.ok()) << d.error();
    const auto live = decode(d, bytes, seed);
    expectSame(file, live);
    EXPECT_EQ(d.counters().bad_lines, 3u);
    EXPECT_EQ(d.counters().time_anomalies, 1u);
    EXPECT_EQ(d.counters().header_lines, 1u);
    EXPECT_EQ(d.mappingSource(), "device header");
    // The missing row: flagged, and counted as one lost sample.
    EXPECT_EQ(d.counters().lost_samples, 1u);
  }
  // Units from the header: 10 ms rows, deg/s and g to SI.
  EXPECT_NEAR(file[1].dt_s, 0.010, 1e-12);
  EXPECT_NEAR(file[1].gyro_rad_s.y(), -0.25 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(file[1].accel_m_s2.z(), (-1.0 + 1e-4) * units::kStandardGravity_m_s2, 1e-12);
}

TEST(TextStreamDecoder, LineEndsInAnyMixGiveTheSameSamples) {
  TextStreamDecoder lf(TextStreamDecoder::Options{});
  const auto a = decode(lf, arduinoLog("\n"), 7);
  for (const char* eol : {"\r\n", "\r", "\n\r"}) {
    TextStreamDecoder d(TextStreamDecoder::Options{});
    expectSame(a, decode(d, arduinoLog(eol), 8));
    EXPECT_EQ(d.counters().bad_lines, 3u) << "blank lines between CR and LF are not bad lines";
  }
}

TEST(TextStreamDecoder, OperatorColumnsWithoutAHeaderAndCountTimingAtTheSampleRate) {
  TextStreamDecoder::Options o;
  o.columns = "gx [deg/s],gy [deg/s],gz [deg/s],ax [g],ay [g],az [g]";
  o.sample_rate_hz = 200.0;
  TextStreamDecoder d(o);
  ASSERT_TRUE(d.ok()) << d.error();
  std::string bytes;
  for (int i = 0; i < 100; ++i) bytes += i == 40 ? "1,2,3\n" : "0,0,90,0,0,-1\n";
  const auto s = decode(d, bytes, 3);
  ASSERT_EQ(s.size(), 99u);
  EXPECT_EQ(d.mappingSource(), "operator");
  EXPECT_NEAR(s[0].dt_s, 1.0 / 200.0, 1e-15);
  EXPECT_NEAR(s[5].time_s, 5.0 / 200.0, 1e-15);
  // The cut row at index 40 kept its place in time: the next row is a gap of two intervals.
  EXPECT_TRUE(s[40].has(sample_flags::kGap));
  EXPECT_NEAR(s[40].dt_s, 2.0 / 200.0, 1e-12);
  EXPECT_NEAR(s[41].time_s, 42.0 / 200.0, 1e-12);
  EXPECT_NEAR(s[3].gyro_rad_s.z(), M_PI / 2.0, 1e-12);
  // Without a rate and without a time column the mapping cannot be used.
  o.sample_rate_hz = 0.0;
  TextStreamDecoder no_rate(o);
  EXPECT_FALSE(no_rate.ok());
  EXPECT_NE(no_rate.error().find("no time column"), std::string::npos) << no_rate.error();
}

TEST(TextStreamDecoder, GarbageNonUtf8OverlongAndCutLinesAreCountedNeverData) {
  TextStreamDecoder::Options o;
  o.max_line_bytes = 256;
  TextStreamDecoder d(o);
  std::string bytes = "time_s,gx,gy,gz,ax,ay,az\n";
  auto row = [](int i) { return std::to_string(0.01 * (i + 1)) + ",0.1,0.2,0.3,0,0,-9.8\n"; };
  int good = 0;
  for (int i = 0; i < 200; ++i) {
    bytes += row(i);
    ++good;
    if (i % 20 == 5) bytes += std::string("\xFF\xFE\x80\x01garbage\x1B[0m", 14) + "\n";  // wrong baud rate noise
    if (i % 50 == 7) bytes += std::string(300, '7') + "\n";                            // no line end for ages
    if (i % 40 == 9) bytes += "\xC3\x28,1,2\n";                                          // invalid UTF-8
  }
  const auto s = decode(d, bytes, 11);
  EXPECT_EQ(s.size(), static_cast<std::size_t>(good));
  EXPECT_EQ(d.counters().non_text_lines, 10u + 5u);
  EXPECT_EQ(d.counters().overlong_lines, 4u);
  EXPECT_EQ(d.counters().bad_lines, 19u);
  for (const auto& x : s) ASSERT_EQ(x.gyro_rad_s, Eigen::Vector3d(0.1, 0.2, 0.3));
  // A line cut by a link loss is dropped and counted; the next row after the outage is a gap.
  const std::string half = "2.01,0.1,0.";
  d.feed(reinterpret_cast<const std::uint8_t*>(half.data()), half.size(), 1.0);
  d.markGap();
  const std::string after = "2.50,0.1,0.2,0.3,0,0,-9.8\n2.51,0.1,0.2,0.3,0,0,-9.8\n";
  d.feed(reinterpret_cast<const std::uint8_t*>(after.data()), after.size(), 1.5);
  ImuSample x;
  ASSERT_TRUE(d.next(x));
  EXPECT_EQ(d.counters().cut_lines, 1u);
  EXPECT_TRUE(x.has(sample_flags::kGap));
  EXPECT_NEAR(x.dt_s, 0.5, 1e-12);
  EXPECT_EQ(d.problems().kept().front().file, "stream");
}

TEST(TextStreamDecoder, ADeviceWhoseClockRestartedAfterAReplugIsRebasedOnHostTime) {
  TextStreamDecoder d(TextStreamDecoder::Options{});
  const std::string before = "time_s,gx,gy,gz,ax,ay,az\n100.00,0,0,0,0,0,-9.8\n100.01,0,0,0,0,0,-9.8\n100.02,0,0,0,0,0,-9.8\n";
  d.feed(reinterpret_cast<const std::uint8_t*>(before.data()), before.size(), 10.0);
  d.markGap();
  const std::string after = "0.00,0,0,0,0,0,-9.8\n0.01,0,0,0,0,0,-9.8\n";
  d.feed(reinterpret_cast<const std::uint8_t*>(after.data()), after.size(), 13.0);
  std::vector<ImuSample> s;
  ImuSample x;
  while (d.next(x)) s.push_back(x);
  ASSERT_EQ(s.size(), 5u);
  EXPECT_TRUE(s[3].has(sample_flags::kGap) && s[3].has(sample_flags::kHostTime));
  EXPECT_NEAR(s[3].dt_s, 3.0, 1e-9);  // the host time of the outage
  EXPECT_NEAR(s[4].dt_s, 0.01, 1e-9);
  EXPECT_EQ(d.counters().bad_lines, 0u);
}

TEST(TextStreamDecoder, DataBeforeAnyMappingIsCountedUntilTheHeaderComes) {
  TextStreamDecoder d(TextStreamDecoder::Options{});
  const auto s = decode(d, "0.01,1,1,1,1,1,1\nhello world\ntime_s,gx,gy,gz,ax,ay,az\n0.02,1,1,1,1,1,1\n0.03,1,1,1,1,1,1\n", 1);
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(d.counters().unmapped_lines, 1u);
  EXPECT_EQ(d.counters().bad_lines, 2u);  // the early row and "hello world"
  EXPECT_EQ(d.mapping(), "time_s,gx,gy,gz,ax,ay,az");
}

TEST(TextStreamDecoder, AbsurdReadingsAndACutLastNumberAreBadLinesAsInTheFileReader) {
  // 1e308 g overflows to inf in the unit conversion, 1e308 deg/s would make the solution NaN: one
  // PlausibleRange for files and streams (plausible_range.hpp). The last row is cut inside its number.
  std::string bytes = "time_s,gx [deg/s],gy [deg/s],gz [deg/s],ax [g],ay [g],az [g]\n";
  char buf[200];
  for (int i = 0; i < 100; ++i) {
    const char* az = i == 30 ? "1e308" : "-1.000123";
    const char* gx = i == 60 ? "1e308" : i == 61 ? "2e5" : "0.5";
    std::snprintf(buf, sizeof buf, "%.2f,%s,0,0,0,0,%s\n", 0.01 * (i + 1), gx, az);
    bytes += buf;
  }
  bytes += "1.01,0.5,0,0,0,0,-1.00";  // no line end: cut by the writer
  const auto file = readFile(test::writeFile("absurd.csv", bytes));
  ASSERT_EQ(file.size(), 97u);
  TextStreamDecoder d(TextStreamDecoder::Options{});
  const auto live = decodeToEnd(d, bytes, 5);
  expectSame(file, live);
  EXPECT_EQ(d.counters().implausible_lines, 3u);
  EXPECT_EQ(d.counters().cut_lines, 1u);
  EXPECT_EQ(d.counters().bad_lines, 4u);
  for (const auto& s : live) ASSERT_TRUE(s.dtheta_rad.allFinite() && s.dvel_m_s.allFinite());
  // Increments: the first row is checked once its interval is known.
  const std::string increments = "time_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_m_s,dvel_y_m_s,dvel_z_m_s\n"
                                 "0.01,1e300,0,0,0,0,-0.098\n0.02,0,0,0,0,0,-0.098\n0.03,0,0,0,0,0,-0.098\n";
  TextStreamDecoder inc(TextStreamDecoder::Options{});
  const auto v = decode(inc, increments, 2);
  expectSame(readFile(test::writeFile("absurd_increments.csv", increments)), v);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(inc.counters().implausible_lines, 1u);
  EXPECT_NEAR(v[0].time_s, 0.02, 1e-12);
}

TEST(TextStreamDecoder, OneBadTimeStampIsRejectedAloneAndARealGapKeptAsInTheFileReader) {
  // A bit error in one stamp must not cost the session (every row after it "going backwards").
  for (const char* name : {"read_one_bad_time.csv", "read_real_gap.csv"}) {
    const std::string path = test::testData(std::string("hostile/") + name);
    const auto file = readFile(path);
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    TextStreamDecoder d(TextStreamDecoder::Options{});
    const auto live = decodeToEnd(d, bytes, 4);
    expectSame(file, live);
    const bool lone = std::string(name) == "read_one_bad_time.csv";
    EXPECT_EQ(live.size(), lone ? 99u : 100u) << name;
    EXPECT_EQ(d.counters().time_anomalies, lone ? 1u : 0u) << name;
    if (lone) {
      ASSERT_EQ(d.problems().count(), 1u);
      EXPECT_EQ(d.problems().kept()[0].line, 52u);
      EXPECT_NE(d.problems().kept()[0].reason.find("implausible time 1000 s"), std::string::npos);
    }
  }
}

TEST(VectorNav, ChecksumsMatchTheManualsExampleAndTheCrcCheckValue) {
  // VN-100 User Manual (UM001) 7.2.3, the example response to a read of register 27 (YMR).
  const std::string body =
      "VNRRG,27,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,-0.001222,-0.000450,-0.001218";
  EXPECT_EQ(vectornav::checksum8(body), 0x4F);
  // CRC16-CCITT with initial value 0 (XMODEM): the standard check value of "123456789".
  EXPECT_EQ(vectornav::crc16("123456789"), 0x31C3);
}

TEST(VectorNav, ParsesImuAndYmrSentencesAndRejectsBadChecksums) {
  vectornav::Sentence v;
  std::string reason;
  bool cs = false;
  const std::string imu = vectornav::formatImu({0.1, 0.2, 0.3}, {0.01, -0.02, -9.79}, {0.001, -0.002, 0.5}, 25.5, 101.3);
  ASSERT_EQ(imu.substr(imu.size() - 2), "\r\n");
  ASSERT_EQ(vectornav::parse(imu.substr(0, imu.size() - 2), v, reason, cs), vectornav::Status::Ok) << reason;
  EXPECT_EQ(v.kind, vectornav::Kind::Imu);
  EXPECT_EQ(v.accel_m_s2, Eigen::Vector3d(0.01, -0.02, -9.79));
  EXPECT_EQ(v.gyro_rad_s, Eigen::Vector3d(0.001, -0.002, 0.5));
  EXPECT_DOUBLE_EQ(v.temperature_c, 25.5);
  const std::string ymr_body =
      "VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,-0.001222,-0.000450,-0.001218";
  char cs_hex[8];
  std::snprintf(cs_hex, sizeof cs_hex, "*%02X", vectornav::checksum8(ymr_body));
  ASSERT_EQ(vectornav::parse("$" + ymr_body + cs_hex, v, reason, cs), vectornav::Status::Ok) << reason;
  EXPECT_EQ(v.kind, vectornav::Kind::Ymr);
  EXPECT_DOUBLE_EQ(v.yaw_deg, 6.38);
  EXPECT_DOUBLE_EQ(v.accel_m_s2.z(), -9.758);
  EXPECT_DOUBLE_EQ(v.gyro_rad_s.z(), -0.001218);
  // One flipped digit: the checksum catches it.
  std::string bad = imu.substr(0, imu.size() - 2);
  bad[10] = bad[10] == '1' ? '2' : '1';
  EXPECT_EQ(vectornav::parse(bad, v, reason, cs), vectornav::Status::Bad);
  EXPECT_TRUE(cs);
  EXPECT_NE(reason.find("bad checksum"), std::string::npos);
  EXPECT_EQ(vectornav::parse("$VNIMU,1,2,3", v, reason, cs), vectornav::Status::Bad);  // cut: no checksum
  EXPECT_FALSE(cs);
  EXPECT_EQ(vectornav::parse("$VNYPR,+1,+2,+3*" + [] {
              char h[4];
              std::snprintf(h, sizeof h, "%02X", vectornav::checksum8("VNYPR,+1,+2,+3"));
              return std::string(h);
            }(), v, reason, cs),
            vectornav::Status::OtherSentence);
}

TEST(VectorNav, AStreamIsTimedByItsRateAndABadSentenceLeavesAGap) {
  TextStreamDecoder::Options o;
  o.protocol = TextStreamDecoder::Protocol::VectorNav;
  TextStreamDecoder no_rate(o);
  EXPECT_FALSE(no_rate.ok());
  o.sample_rate_hz = 400.0;
  TextStreamDecoder d(o);
  ASSERT_TRUE(d.ok());
  std::string bytes;
  for (int i = 0; i < 50; ++i) {
    std::string line = vectornav::formatImu({0, 0, 0}, {0, 0, -9.8}, {0, 0, 0.01 * i}, 20.0, 100.0);
    if (i == 20) line[12] ^= 1;                          // a corrupted byte
    if (i == 30) line = line.substr(0, 25) + "\r\n";     // a cut sentence
    bytes += line;
  }
  const auto s = decode(d, bytes, 5);
  ASSERT_EQ(s.size(), 48u);
  EXPECT_EQ(d.counters().checksum_failures, 1u);
  EXPECT_EQ(d.counters().bad_lines, 2u);
  EXPECT_NEAR(s[1].dt_s, 1.0 / 400.0, 1e-15);
  EXPECT_TRUE(s[20].has(sample_flags::kGap));
  EXPECT_NEAR(s[20].dt_s, 2.0 / 400.0, 1e-12);
  EXPECT_NEAR(s[20].gyro_rad_s.z(), 0.21, 1e-12);
  EXPECT_EQ(d.counters().lost_samples, 2u);
  EXPECT_EQ(s[0].accel_m_s2.z(), -9.8);  // specific force as the unit sends it
}
