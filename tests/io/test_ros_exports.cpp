// IMU messages exported from ROS bags, read as the tools write them: rostopic's CSV (a "%time" of
// recording and the message's "field.header.stamp", both integer nanoseconds without a unit, a text
// frame_id), and bagpy's (a recording "Time" in seconds, the stamp split in secs and nsecs).
#include <gtest/gtest.h>

#include "core/io/csv_columns.hpp"
#include "core/io/import_preview.hpp"
#include "core/io/reader_factory.hpp"
#include "tests/io/read_all.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::readAll;

// Two rows 5 ms apart (200 Hz) by the message stamps; the recording times jitter by milliseconds.
const std::string kRostopic =
    "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.orientation.x,field.orientation.y,"
    "field.orientation.z,field.orientation.w,field.angular_velocity.x,field.angular_velocity.y,"
    "field.angular_velocity.z,field.linear_acceleration.x,field.linear_acceleration.y,field.linear_acceleration.z\n"
    "1600000000013000000,41,1600000000000000000,imu_link,0,0,0,1,0.01,-0.02,0.03,0.1,-0.2,9.81\n"
    "1600000000016500000,42,1600000000005000000,imu_link,0,0,0,1,0.01,-0.02,0.03,0.1,-0.2,9.81\n"
    "1600000000024000000,43,1600000000010000000,imu_link,0,0,0,1,0.01,-0.02,0.03,0.1,-0.2,9.81\n";
}  // namespace

TEST(RosExports, RostopicCsvIsReadOnTheMessageStampsInNanoseconds) {
  const auto path = test::writeFile("rostopic_imu.csv", kRostopic);
  std::string error;
  ASSERT_EQ(detectFormat(path, error), "csv") << error;  // the text frame_id does not hide the data rows
  auto r = openReader(path, ReaderOptions{}, error);
  ASSERT_TRUE(r) << error;
  const auto s = readAll(*r);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(r->problems().empty());
  // The stamp, not the recording time: 1.6e9 s held in a double has a 0.24 us ulp.
  EXPECT_NEAR(s[0].time_s, 1600000000.0, 1e-6);
  EXPECT_NEAR(s[1].dt_s, 0.005, 1e-6);
  EXPECT_NEAR(s[2].dt_s, 0.005, 1e-6);
  EXPECT_EQ(s[1].gyro_rad_s, Eigen::Vector3d(0.01, -0.02, 0.03));  // REP 103: rad/s and m/s^2
  EXPECT_EQ(s[1].accel_m_s2, Eigen::Vector3d(0.1, -0.2, 9.81));
  bool said_ns = false, said_ignored = false;
  for (const auto& w : r->warnings().kept()) {
    said_ns |= w.message().find("time column 'field.header.stamp' has no unit: its typical step of 5e+06 reads as ns "
                                "(200 Hz)") != std::string::npos;
    said_ignored |= w.message().find("'%time'") != std::string::npos;
  }
  EXPECT_TRUE(said_ns);
  EXPECT_TRUE(said_ignored);  // the recording clock is named among the ignored columns
}

TEST(RosExports, BagpyCsvJoinsTheSplitStamp) {
  const auto path = test::writeFile(
      "bagpy_imu.csv",
      "Time,header.seq,header.stamp.secs,header.stamp.nsecs,header.frame_id,angular_velocity.x,angular_velocity.y,"
      "angular_velocity.z,linear_acceleration.x,linear_acceleration.y,linear_acceleration.z\n"
      "1600000000.0121,7,1599999999,997500000,\"base_imu\",0.5,0,0,0,0,9.8\n"
      "1600000000.0133,8,1600000000,2500000,\"base_imu\",0.5,0,0,0,0,9.8\n"
      "1600000000.0200,9,1600000000,7500000,\"base_imu\",0.5,0,0,0,0,9.8\n");
  std::string error;
  auto r = openReader(path, ReaderOptions{}, error);
  ASSERT_TRUE(r) << error;
  const auto s = readAll(*r);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(s[0].time_s, 1599999999.9975, 1e-6);
  EXPECT_NEAR(s[1].dt_s, 0.005, 1e-6);  // across the whole second: 0.9975 -> 1.0025
  EXPECT_NEAR(s[2].dt_s, 0.005, 1e-6);
  EXPECT_DOUBLE_EQ(s[2].gyro_rad_s.x(), 0.5);
}

TEST(RosExports, ANanosecondsPartWithoutItsSecondsIsRefused) {
  ColumnMap map;
  std::string error;
  EXPECT_FALSE(mapColumns({"header.stamp.nsecs", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"}, {},
                          9.81, map, error));
  EXPECT_EQ(error, "column 1 'header.stamp.nsecs' is the nanoseconds of a stamp whose seconds column is missing");
}

TEST(RosExports, ATimeWithoutUnitIsInSecondsUnlessItsStepSaysOtherwise) {
  // The largest unit that puts the step at 0.1 s or less; steps up to 1 are seconds (no IMU is slower).
  EXPECT_STREQ(timeUnitFromStep(0.005).name, "s");
  EXPECT_STREQ(timeUnitFromStep(1.0).name, "s");
  EXPECT_STREQ(timeUnitFromStep(10.0).name, "ms");    // 100 Hz
  EXPECT_STREQ(timeUnitFromStep(100.0).name, "ms");   // 10 Hz
  EXPECT_STREQ(timeUnitFromStep(1000.0).name, "us");  // 1 kHz, not 1 Hz
  EXPECT_STREQ(timeUnitFromStep(2500.0).name, "us");  // 400 Hz
  EXPECT_STREQ(timeUnitFromStep(5e6).name, "ns");     // 200 Hz
  EXPECT_DOUBLE_EQ(timeUnitFromStep(5e6).to_si, 1e-9);

  const auto path = test::writeFile("ms_unitless.csv",
                                    "time,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n"
                                    "1000,0,0,0,0,0,-9.8\n1010,0,0,0,0,0,-9.8\n1020,0,0,0,0,0,-9.8\n");
  std::string error;
  auto r = openReader(path, ReaderOptions{}, error);
  ASSERT_TRUE(r) << error;
  const auto s = readAll(*r);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(s[2].time_s, 1.02, 1e-12);
  // --time-unit overrides the guess.
  ReaderOptions o;
  o.time_unit = "us";
  auto forced = openReader(path, o, error);
  ASSERT_TRUE(forced) << error;
  ImuSample first;
  ASSERT_TRUE(forced->next(first));
  EXPECT_NEAR(first.time_s, 1e-3, 1e-15);
  EXPECT_TRUE(forced->warnings().kept().empty());
}

TEST(RosExports, ThePreviewShowsTheGuessedUnitAndRate) {
  const auto path = test::writeFile("rostopic_preview.csv", kRostopic);
  const ImportPreview p = previewImport(path, ReaderOptions{});
  EXPECT_FALSE(p.needs_mapping) << p.problem;
  ASSERT_GE(p.columns.size(), 3u);
  EXPECT_EQ(p.columns[2].quantity, Quantity::Time);
  EXPECT_EQ(p.columns[2].unit, "ns");
  EXPECT_NEAR(p.stamp_rate_hz, 200.0, 0.02);  // 1.6e18 ns in a double: a 256 ns ulp on the 5 ms step
}
