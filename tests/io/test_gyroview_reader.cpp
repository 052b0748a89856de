#include <gtest/gtest.h>

#include "core/io/gyroview_reader.hpp"
#include "core/io/reader_factory.hpp"
#include "tests/io/read_all.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
const std::string kHeader =
    "GyroView data file\nIMU300CC-100 serial 0123\nscaled sensor mode\n\ndate 2003-04-01\n"
    "columns\nroll pitch yaw ax ay az temp time\n-----\n";

using test::readAll;
// n rows of a still, level Crossbow unit (+1 g on z in the file) at 207 Hz, z reading `az_g`.
std::string stillRows(int n, double az_g = 1.0) {
  std::string s;
  for (int k = 0; k < n; ++k) {
    char line[160];
    std::snprintf(line, sizeof line, "%.6f 0.01 -0.02 0.03 0.001 -0.002 %.4f 25.5 %d\n", k / 207.0, az_g,
                  60000 - 6115 * k % 65536);
    s += line;
  }
  return s;
}
}  // namespace

TEST(GyroViewReader, ReadsColumnsInSiWithTheCrossbowSign) {
  const auto path = test::writeFile("gv_ok.txt", kHeader +
                                                     "10.000 1.5 -2.0 90.0 0.01 -0.02 1.0 26.25 48000\n"
                                                     "10.005 1.5 -2.0 90.0 0.01 -0.02 1.0 26.25 41675 7\n"
                                                     "10.010\t3.0 0 0 0 0 0.5 26.5 35350\n");
  GyroViewReader r(path, GyroViewOptions{});
  const auto s = readAll(r);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(r.problems().empty());
  EXPECT_DOUBLE_EQ(s[0].time_s, 10.0);
  EXPECT_NEAR(s[0].dt_s, 0.005, 1e-12);  // the first interval is the second's
  EXPECT_NEAR(s[0].gyro_rad_s.z(), 90.0 * units::kRadPerDeg, 1e-15);
  EXPECT_NEAR(s[0].gyro_rad_s.y(), -2.0 * units::kRadPerDeg, 1e-15);
  // Specific force = -(reading) * 9.80665.
  EXPECT_DOUBLE_EQ(s[0].accel_m_s2.z(), -9.80665);
  EXPECT_DOUBLE_EQ(s[0].accel_m_s2.x(), -0.01 * 9.80665);
  EXPECT_EQ(s[0].dtheta_rad, s[0].gyro_rad_s * s[0].dt_s);
  EXPECT_EQ(s[0].dvel_m_s, s[0].accel_m_s2 * s[0].dt_s);
  EXPECT_DOUBLE_EQ(s[0].temperature_c, 26.25);
  EXPECT_EQ(s[0].raw[7], 48000);
  EXPECT_TRUE(s[0].has(sample_flags::kHasRates));
  EXPECT_EQ(s[2].raw[7], 35350);  // tab-separated row
  EXPECT_NEAR(s[2].accel_m_s2.z(), -0.5 * 9.80665, 1e-12);
}

TEST(GyroViewReader, GravityAndSignAreOptions) {
  const auto path = test::writeFile("gv_opt.txt", kHeader + stillRows(3));
  GyroViewOptions o;
  o.g_m_s2 = 9.8;  // the seed's value
  o.negate_accel = false;
  GyroViewReader r(path, o);
  const auto s = readAll(r);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[1].accel_m_s2.z(), 9.8);
}

TEST(GyroViewReader, EveryBadLineIsCountedWithFileLineAndReason) {
  const auto path = test::writeFile("gv_bad.txt", kHeader +
                                                      "0.000 0 0 0 0 0 1 25 100\n"   // 9
                                                      "0.005 0 0 0 0 0 1 25\n"       // 10: 8 columns
                                                      "0.010 0 0 x 0 0 1 25 100\n"   // 11
                                                      "0.015 0 0 0 nan 0 1 25 100\n" // 12
                                                      "0.020 0 0 0 0 -inf 1 25 100\n"// 13
                                                      "0.025 0 0 0 0 0 1 25 100\n"   // 14
                                                      "0.025 0 0 0 0 0 1 25 100\n"   // 15: duplicate
                                                      "0.022 0 0 0 0 0 1 25 100\n"   // 16: backwards
                                                      "0.060 0 0 0 0 0 1 25 100\n"   // 17
                                                      "0.065 0 0 0 0 0 1 25 100 1 2\n"  // 18: 11 columns
                                                      "0.070 0 0 0 0");                 // 19: truncated
  GyroViewReader r(path, GyroViewOptions{});
  const auto s = readAll(r);
  ASSERT_EQ(s.size(), 3u);  // 0.000, 0.025, 0.060
  EXPECT_NEAR(s[1].dt_s, 0.025, 1e-12);  // rejected rows leave the interval to the next good row
  const auto& p = r.problems().kept();
  ASSERT_EQ(p.size(), 8u);
  const std::string cols = "expected 9 or 10 columns (time [s], 3 rates [deg/s], 3 accelerations [g], temperature, "
                           "time counts, optional extra), found ";
  EXPECT_EQ(p[0].message(), path + ":10: " + cols + "8");
  EXPECT_EQ(p[1].message(), path + ":11: column 4: not a number: 'x'");
  EXPECT_EQ(p[2].message(), path + ":12: column 5: non-finite value 'nan'");
  EXPECT_EQ(p[3].message(), path + ":13: column 6: non-finite value '-inf'");
  EXPECT_EQ(p[4].message(), path + ":15: duplicate time 0.025 s after 0.025 s");
  EXPECT_EQ(p[5].message(), path + ":16: time goes backwards to 0.022 s after 0.025 s");
  EXPECT_EQ(p[6].message(), path + ":18: " + cols + "11");
  EXPECT_EQ(p[7].message(), path + ":19: " + cols + "5 (truncated last line)");
  // 0.060 is 0.035 s after 0.025, within 1.5 x the nominal interval set by the first two rows (0.025 s):
  // no gap here; GapsAreFlaggedAndWarned uses a regular rate.
  EXPECT_TRUE(r.warnings().empty());
  EXPECT_FALSE(r.stoppedOnError());
}

TEST(GyroViewReader, GapsAreFlaggedAndWarned) {
  std::string rows;
  for (double t : {0.000, 0.005, 0.010, 0.015, 0.035, 0.040}) {
    char line[96];
    std::snprintf(line, sizeof line, "%.3f 0 0 0 0 0 1 25 100\n", t);
    rows += line;
  }
  const auto path = test::writeFile("gv_gap.txt", kHeader + rows);
  GyroViewReader r(path, GyroViewOptions{});
  const auto s = readAll(r);
  ASSERT_EQ(s.size(), 6u);
  EXPECT_TRUE(s[4].has(sample_flags::kGap));
  EXPECT_NEAR(s[4].dt_s, 0.020, 1e-12);  // the interval spans the gap
  EXPECT_FALSE(s[5].has(sample_flags::kGap));
  EXPECT_TRUE(r.problems().empty());
  ASSERT_EQ(r.warnings().count(), 1u);
  EXPECT_EQ(r.warnings().kept()[0].message(), path + ":13: gap of 0.02 s before this row (about 3 samples missing)");
}

TEST(GyroViewReader, StopPolicyEndsAtTheFirstBadLine) {
  const auto path = test::writeFile("gv_stop.txt", kHeader + stillRows(4) + "bad\n" + "1.0 0 0 0 0 0 1 25 1\n");
  GyroViewOptions o;
  o.policy = ErrorPolicy::StopAtFirst;
  GyroViewReader r(path, o);
  EXPECT_EQ(readAll(r).size(), 4u);
  EXPECT_TRUE(r.stoppedOnError());
  EXPECT_EQ(r.problems().count(), 1u);
}

TEST(GyroViewReader, WarnsWhenTheStillLevelUnitContradictsTheSign) {
  // z reads -1 g: after the Crossbow negation the specific force points up, as for an upside-down unit.
  const auto path = test::writeFile("gv_sign.txt", kHeader + stillRows(207, -1.0));
  GyroViewReader r(path, GyroViewOptions{});
  EXPECT_EQ(readAll(r).size(), 207u);
  ASSERT_EQ(r.warnings().count(), 1u);
  EXPECT_EQ(r.warnings().kept()[0].message(),
            path + ":112: the first 0.50 s are still and level but specific force z is +9.807 m/s^2 (an upright "
                   "level unit reads -9.807) with accelerations negated (Crossbow convention, specific force = "
                   "-reading): the unit is upside down or the sign convention is wrong (see --accel-sign)");
  GyroViewReader good(test::writeFile("gv_sign_ok.txt", kHeader + stillRows(207, 1.0)), GyroViewOptions{});
  readAll(good);
  EXPECT_TRUE(good.warnings().empty());
}

TEST(GyroViewReader, ThroughOpenReaderWithOptions) {
  const auto path = test::writeFile("gv_factory.txt", kHeader + stillRows(5));
  ReaderOptions o;
  o.format = "gyroview";
  o.g_m_s2 = 9.8;
  o.accel_sign = AccelSign::SpecificForce;
  std::string error;
  auto r = openReader(path, o, error);
  ASSERT_TRUE(r) << error;
  ImuSample s;
  ASSERT_TRUE(r->next(s));
  EXPECT_DOUBLE_EQ(s.accel_m_s2.z(), 9.8);
  EXPECT_FALSE(openReader(test::scratchPath("gv_missing.txt"), o, error));
  // openReader asks the system first (docs/cli.md, "Outputs and inputs").
  EXPECT_EQ(error, test::scratchPath("gv_missing.txt") + ": cannot open: No such file or directory");
}

TEST(GyroViewReader, AWildTimeJumpIsAGapNotACrash) {
  // Found by fuzz_reader_gyroview: the missing-sample count of a 1e300 s gap overflowed a long.
  const auto path = test::writeFile("gv_wild.txt", kHeader + "0 0 0 0 0 0 1 25 1\n0.005 0 0 0 0 0 1 25 1\n"
                                                             "1e300 0 0 0 0 0 1 25 1\n");
  GyroViewReader r(path, GyroViewOptions{});
  const auto s = readAll(r);
  // Since issue 19: a time beyond 1e11 s is no time at all: a bad row (docs/formats.md, Time stamps).
  ASSERT_EQ(s.size(), 2u);
  ASSERT_EQ(r.problems().count(), 1u);
  EXPECT_EQ(r.problems().kept()[0].message(), path + ":11: implausible time 1e+300 s (beyond 1e+11 s)");
  // A jump within that range on the last row is a gap, its sample count computed in double.
  const auto far = test::writeFile("gv_far.txt", kHeader + "0 0 0 0 0 0 1 25 1\n0.005 0 0 0 0 0 1 25 1\n"
                                                           "9e10 0 0 0 0 0 1 25 1\n");
  GyroViewReader r2(far, GyroViewOptions{});
  const auto s2 = readAll(r2);
  ASSERT_EQ(s2.size(), 3u);
  EXPECT_TRUE(s2[2].has(sample_flags::kGap));
  ASSERT_EQ(r2.warnings().count(), 1u);
  EXPECT_EQ(r2.warnings().kept()[0].message(), far + ":11: gap of 9e+10 s before this row (about 1.8e+13 samples missing)");
}
