#include <gtest/gtest.h>

#include "core/io/csv_reader.hpp"
#include "core/io/reader_factory.hpp"
#include "tests/io/read_all.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::readAll;
std::unique_ptr<SampleReader> open(const std::string& path, ReaderOptions o, std::string& error) {
  o.format = "csv";
  return openReader(path, o, error);
}
const std::string kSiHeader =
    "time_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,temperature_c,flags\n";
}  // namespace

TEST(CsvReader, ReadsTheConvertLayout) {
  const auto path = test::writeFile("csv_si.csv", kSiHeader +
                                                      "0.01,0.1,0.2,0.3,1,2,-9.8,25.5,0\n"
                                                      "0.02,0.1,0.2,0.3,1,2,-9.8,nan,1\n"
                                                      "0.03,0.1,0.2,0.3,1,2,-9.8,25.5,48\n");
  std::string error;
  auto r = open(path, {}, error);
  ASSERT_TRUE(r) << error;
  const auto s = readAll(*r);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(r->problems().empty());
  EXPECT_NEAR(s[0].dt_s, 0.01, 1e-15);
  EXPECT_EQ(s[0].gyro_rad_s, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(s[0].accel_m_s2.z(), -9.8);  // specific force as written: no sign change
  EXPECT_EQ(s[1].dvel_m_s, s[1].accel_m_s2 * s[1].dt_s);
  EXPECT_TRUE(std::isnan(s[1].temperature_c));  // an unknown temperature is allowed
  EXPECT_TRUE(s[1].has(sample_flags::kGap));
  EXPECT_FALSE(s[2].has(sample_flags::kHasRaw));  // only event flags come through a file (48 = rates|raw)
  EXPECT_TRUE(s[2].has(sample_flags::kHasRates));
}

TEST(CsvReader, UnitsFromBracketsAndSuffixes) {
  const auto path = test::writeFile("csv_units.txt",
                                    "# a comment\n"
                                    "t_ms\tgyro_x [deg/s]\tgyro_y [deg/s]\tgyro_z_deg_s\tax [g]\tay [g]\taz (g)\tnote\n"
                                    "10\t90\t0\t-45\t0\t0\t-1\t7\n"
                                    "20\t90\t0\t-45\t0\t0\t-1\t8\n");
  std::string error;
  ReaderOptions o;
  o.g_m_s2 = 9.8;
  auto r = open(path, o, error);
  ASSERT_TRUE(r) << error;
  const auto s = readAll(*r);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[1].time_s, 0.02, 1e-15);
  EXPECT_NEAR(s[1].gyro_rad_s.x(), units::kPi / 2, 1e-15);
  EXPECT_NEAR(s[1].gyro_rad_s.z(), -units::kPi / 4, 1e-15);
  EXPECT_DOUBLE_EQ(s[1].accel_m_s2.z(), -9.8);
  ASSERT_EQ(r->warnings().count(), 1u);
  EXPECT_EQ(r->warnings().kept()[0].message(), path + ":2: column 'note' ignored");
}

TEST(CsvReader, EurocStyleCommentHeaderWithNanoseconds) {
  const auto path = test::writeFile(
      "euroc.csv",
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m "
      "s^-2],a_RS_S_z [m s^-2]\n"
      "1403636579758555392,-0.099134701513277898,0.14032447186034408,0.02722713633111154,8.1476917083333333,"
      "-0.37592158333333331,-2.4026292499999999\n"
      "1403636579763555584,-0.099134701513277898,0.14032447186034408,0.029321531433504733,8.033280791666666,"
      "-0.40861041666666664,-2.4026292499999999\n");
  std::string error;
  auto r = openReader(path, ReaderOptions{}, error);  // auto detection
  ASSERT_TRUE(r) << error;
  const auto s = readAll(*r);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].time_s, 1403636579.758555392, 1e-6);
  // 5.000192 ms; the absolute time is held in a double (ulp 0.24 us at 1.4e9 s).
  EXPECT_NEAR(s[1].dt_s, 0.005000192, 5e-7);
  EXPECT_DOUBLE_EQ(s[0].gyro_rad_s.y(), 0.14032447186034408);
  EXPECT_DOUBLE_EQ(s[0].accel_m_s2.x(), 8.1476917083333333);
}

TEST(CsvReader, IncrementColumnsAndColumnOverride) {
  const auto path = test::writeFile("csv_inc.csv",
                                    "time,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_m_s,dvel_y_m_s,dvel_z_m_s\n"
                                    "0.005,1e-6,2e-6,3e-6,0.01,0.02,-0.049\n"
                                    "0.010,1e-6,2e-6,3e-6,0.01,0.02,-0.049\n");
  std::string error;
  auto r = open(path, {}, error);
  ASSERT_TRUE(r) << error;
  const auto s = readAll(*r);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].dvel_m_s.z(), -0.049);
  EXPECT_NEAR(s[0].accel_m_s2.z(), -0.049 / 0.005, 1e-12);
  // The same file read as rates in deg/s and g with the header replaced and units overridden.
  ReaderOptions o;
  o.columns = "time [s],gx,gy,gz,ax,ay,az";
  o.gyro_unit = "deg/s";
  o.accel_unit = "g";
  o.accel_sign = AccelSign::Negated;
  auto r2 = open(path, o, error);
  ASSERT_TRUE(r2) << error;
  const auto s2 = readAll(*r2);
  ASSERT_EQ(s2.size(), 2u);
  EXPECT_NEAR(s2[0].gyro_rad_s.z(), 3e-6 * units::kRadPerDeg, 1e-20);
  EXPECT_NEAR(s2[0].accel_m_s2.z(), 0.049 * 9.80665, 1e-12);
}

TEST(CsvReader, HeaderProblemsFailTheOpenWithAClearMessage) {
  std::string error;
  auto no_time = test::writeFile("csv_notime.csv", "gx,gy,gz,ax,ay,az\n1,2,3,4,5,6\n");
  EXPECT_FALSE(open(no_time, {}, error));
  EXPECT_EQ(error, no_time + ":1: no time column (names like time_s, 'time [s]', '#timestamp [ns]'); give the "
                             "sample rate (--sample-rate HZ) or name the columns with --columns");
  auto bad_unit = test::writeFile("csv_unit.csv", "time_s,gx [furlong/s],gy,gz,ax,ay,az\n1,2,3,4,5,6,7\n");
  EXPECT_FALSE(open(bad_unit, {}, error));
  EXPECT_EQ(error, bad_unit + ":1: column 2 'gx [furlong/s]': unknown unit 'furlong/s' for an angular rate "
                              "(rad/s, deg/s, deg/h)");
  auto twice = test::writeFile("csv_twice.csv", "time_s,gx,gy,gz,ax,ay,az,gyro_x\n1,2,3,4,5,6,7,8\n");
  EXPECT_FALSE(open(twice, {}, error));
  EXPECT_EQ(error, twice + ":1: column 8 'gyro_x': the same quantity as column 2 'gx'");
  auto partial = test::writeFile("csv_partial.csv", "time_s,gx,gy,gz,ax,ay\n1,2,3,4,5,6\n");
  EXPECT_FALSE(open(partial, {}, error));
  EXPECT_EQ(error, partial + ":1: need gyro x, y, z and accel x, y, z columns (or dtheta and dvel x, y, z); name "
                             "the columns with --columns");
  auto bare = test::writeFile("csv_bare.csv", "1,2,3,4,5,6,7\n2,2,3,4,5,6,7\n");
  EXPECT_FALSE(open(bare, {}, error));
  EXPECT_EQ(error.rfind(bare + ":1: no column header before the first data row", 0), 0u) << error;
  std::string wide = "time_s";
  for (int i = 0; i < 300; ++i) wide += ",c" + std::to_string(i);
  auto too_wide = test::writeFile("csv_wide.csv", wide + "\n1\n");
  EXPECT_FALSE(open(too_wide, {}, error));
  EXPECT_EQ(error, too_wide + ":1: more than 256 columns");
  ReaderOptions o;
  o.columns = "time_s,gx";
  EXPECT_FALSE(open(bare, o, error));
  EXPECT_EQ(error.rfind(bare + ": byte 0: --columns: need gyro x, y, z", 0), 0u) << error;
}

TEST(CsvReader, BadRowsAreCountedWithExactMessages) {
  const auto path = test::writeFile("csv_bad.csv", kSiHeader +
                                                       "0.01,0,0,0,0,0,-9.8,25,0\n"
                                                       "0.02,0,0,0,0,0,-9.8,25\n"
                                                       "0.03,0,0,inf,0,0,-9.8,25,0\n"
                                                       "0.04,0,0,0,0,abc,-9.8,25,0\n"
                                                       "0.05,0,0,0,0,0,-9.8,25,0\n"
                                                       "0.05,0,0,0,0,0,-9.8,25,0\n"
                                                       "0.06,0,0,0,0,0,-9.8,,0\n"
                                                       "0.07,0,0,0,0,0,-9.8,25,0\n"
                                                       "0.08,0,0");
  std::string error;
  auto r = open(path, {}, error);
  ASSERT_TRUE(r) << error;
  EXPECT_EQ(readAll(*r).size(), 3u);
  const auto& p = r->problems().kept();
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p[0].message(), path + ":3: expected 9 columns as in the header, found 8");
  EXPECT_EQ(p[1].message(), path + ":4: column 4: non-finite value 'inf'");
  EXPECT_EQ(p[2].message(), path + ":5: column 6: not a number: 'abc'");
  EXPECT_EQ(p[3].message(), path + ":7: duplicate time 0.05 s after 0.05 s");
  EXPECT_EQ(p[4].message(), path + ":8: column 8: not a number: ''");
  EXPECT_EQ(p[5].message(), path + ":10: expected 9 columns as in the header, found 3 (truncated last line)");
  ReaderOptions stop;
  stop.policy = ErrorPolicy::StopAtFirst;
  const auto stop_path = test::writeFile("csv_stop.csv", kSiHeader +
                                                            "0.01,0,0,0,0,0,-9.8,25,0\n"
                                                            "0.02,0,0,0,0,0,-9.8,25,0\n"
                                                            "0.03,0,0,0,0,0,-9.8,25\n"
                                                            "0.04,0,0,0,0,0,-9.8,25,0\n");
  auto r2 = open(stop_path, stop, error);
  EXPECT_EQ(readAll(*r2).size(), 2u);
  EXPECT_TRUE(r2->stoppedOnError());
  EXPECT_EQ(r2->problems().count(), 1u);
}
