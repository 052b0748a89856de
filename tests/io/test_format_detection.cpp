#include <gtest/gtest.h>

#include <filesystem>

#include "core/io/reader_factory.hpp"
#include "tests/io/dmu_test_stream.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
std::string detect(const std::string& name, const std::string& content, std::string& error) {
  error.clear();
  return detectFormat(test::writeFile(name, content), error);
}
}  // namespace

TEST(FormatDetection, RecognisesEachFormat) {
  std::string error;
  const std::string gv_header = "a\nb\nc\nd\ne\nf\ng\nh\n";
  EXPECT_EQ(detect("d_gv.txt", gv_header + "0.0 1 2 3 0 0 1 25 100\n", error), "gyroview") << error;
  EXPECT_EQ(detect("d_gv10.txt", gv_header + "0.0 1 2 3 0 0 1 25 100 0\n", error), "gyroview") << error;
  EXPECT_EQ(detect("d_inc.txt", "# time_s dtheta...\n# FRD\n0.005 0 0 0 0 0 -0.049\n", error), "increments");
  EXPECT_EQ(detect("d_csv.csv", "time_s,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,-9.8\n", error), "csv") << error;
  EXPECT_EQ(detect("d_euroc.csv", "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
                                  "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n1,0,0,0,0,0,9.8\n",
                   error),
            "csv")
      << error;
  const auto dmu_bytes = test::testStream(0, 3);
  std::string raw(dmu_bytes.begin(), dmu_bytes.end());
  EXPECT_EQ(detect("d.dmu", "\x01\x02" + raw, error), "dmu") << error;
}

TEST(FormatDetection, SaysWhyWhenUnsure) {
  std::string error;
  auto path = test::writeFile("d_unsure.txt", "1 2 3 4 5\n");
  EXPECT_EQ(detectFormat(path, error), "");
  EXPECT_EQ(error, path + ": cannot tell the format: the first data row (line 1) has 5 numeric columns and no "
                          "header; use --format gyroview (8 header lines, 9-10 columns), increments (7 columns), or "
                          "csv with --columns");
  path = test::writeFile("d_hdr.txt", "alpha,beta\n1,2\n");
  EXPECT_EQ(detectFormat(path, error), "");
  EXPECT_EQ(error, path + ": cannot tell the format: the first data row (line 2) has 2 numeric columns, header not "
                          "recognised (need gyro x, y, z and accel x, y, z columns (or dtheta and dvel x, y, z); name "
                          "the columns with --columns); use --format gyroview (8 header lines, 9-10 columns), "
                          "increments (7 columns), or csv with --columns");
  path = test::writeFile("d_bin.bin", std::string("\x00\x01\x02\xFF", 4));
  EXPECT_EQ(detectFormat(path, error), "");
  EXPECT_EQ(error, path + ": binary data without two consecutive DMU packets at the start; use --format dmu to decode "
                          "it anyway");
  path = test::writeFile("d_text.txt", "hello\nworld\n");
  EXPECT_EQ(detectFormat(path, error), "");
  EXPECT_EQ(error, path + ": cannot tell the format: no numeric data row in the first 12 bytes; use --format "
                          "gyroview, csv, increments or dmu");
  EXPECT_EQ(detectFormat(test::scratchPath("d_none"), error), "");
  EXPECT_EQ(error, test::scratchPath("d_none") + ": cannot open file: No such file or directory");
}

TEST(FormatDetection, UnknownFormatName) {
  std::string error;
  ReaderOptions o;
  o.format = "xml";
  EXPECT_FALSE(openReader(test::writeFile("d_x.txt", "1\n"), o, error));
  EXPECT_EQ(error, "unknown format 'xml' (known: gyroview, csv, increments, dmu, auto)");
  EXPECT_EQ(readerFormatNames(), (std::vector<std::string>{"auto", "gyroview", "csv", "increments", "dmu", "run"}));
}

TEST(FormatDetection, AxesAreAppliedByTheReaderOrRefused) {
  // ReaderOptions::axes is the one place sensor axes become body axes: every command and the window
  // read through it. A z-up sensor at rest, turning left at 3 deg/s.
  const std::string path = test::writeFile("d_axes.csv", "time_s,gx,gy,gz,ax,ay,az\n0,0.01,0.02,0.05,0.1,0.2,9.8\n"
                                                         "0.01,0.01,0.02,0.05,0.1,0.2,9.8\n");
  ReaderOptions o;
  o.axes = "x,-y,-z";
  std::string error;
  auto r = openReader(path, o, error);
  ASSERT_TRUE(r) << error;
  ImuSample s;
  ASSERT_TRUE(r->next(s));
  EXPECT_TRUE(s.gyro_rad_s.isApprox(Eigen::Vector3d(0.01, -0.02, -0.05)));
  EXPECT_TRUE(s.accel_m_s2.isApprox(Eigen::Vector3d(0.1, -0.2, -9.8)));
  o.axes = "x,y,-z";  // a reflection: refused before any sample is read, with the reason
  EXPECT_FALSE(openReader(path, o, error));
  EXPECT_NE(error.find("reflection"), std::string::npos) << error;
}

TEST(FormatDetection, TheGravitySignCheckJudgesTheBodyAxes) {
  // A level z-up unit, 1 s still at 100 Hz: upside down as written, upright once the axes map it.
  std::string text = "time_s,gx,gy,gz,ax,ay,az\n";
  for (int k = 0; k < 100; ++k) text += std::to_string(0.01 * k) + ",0,0,0,0.01,-0.02,9.8\n";
  const std::string path = test::writeFile("d_sign_axes.csv", text);
  auto warnings = [&](const std::string& axes) {
    ReaderOptions o;
    o.axes = axes;
    std::string error, all;
    auto r = openReader(path, o, error);
    EXPECT_TRUE(r) << error;
    ImuSample s;
    while (r && r->next(s)) {
    }
    for (const auto& w : r->warnings().kept()) all += w.message() + "\n";
    return all;
  };
  EXPECT_NE(warnings("").find("upside down"), std::string::npos);
  EXPECT_EQ(warnings("x,-y,-z").find("upside down"), std::string::npos) << warnings("x,-y,-z");
}

TEST(FormatDetection, ReferenceDataWhenPresent) {
  const std::string inc = std::string(STRAPDOWN_SHARED_DIR) + "/data/navego-synthetic/imu2_increments.txt";
  const std::string rates = std::string(STRAPDOWN_SHARED_DIR) + "/data/navego-synthetic/imu2_rates.csv";
  std::string error;
  if (!std::ifstream(inc)) GTEST_SKIP() << "no ../shared";
  EXPECT_EQ(detectFormat(inc, error), "increments") << error;
  EXPECT_EQ(detectFormat(rates, error), "csv") << error;
}

TEST(FormatDetection, RunFolderIsReadAsARun) {
  // A folder that is not a run is refused with the reason; a real run is covered in tests/live.
  std::string error;
  const std::string dir = test::scratchPath("not_a_run");
  std::filesystem::create_directories(dir);
  EXPECT_FALSE(openReader(dir, ReaderOptions{}, error));
  EXPECT_FALSE(error.empty());
}
