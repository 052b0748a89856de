#include <gtest/gtest.h>

#include "core/io/increments_reader.hpp"
#include "core/io/sample_writer.hpp"
#include "tests/io/read_all.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
using test::readAll;
}  // namespace

TEST(IncrementsReader, ReadsRowsAndInfersTheFirstInterval) {
  const auto path = test::writeFile("inc_ok.txt",
                                    "# time_s dtheta dvel\n"
                                    "0.005 1e-6 2e-6 3e-6 0.01 0.02 -0.049\n"
                                    "0.010 4e-6 5e-6 6e-6 0.02 0.03 -0.048\n"
                                    "\n"
                                    "0.015,7e-6,8e-6,9e-6,0.03,0.04,-0.047\r\n");
  IncrementsReader r(path);
  const auto s = readAll(r);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].dt_s, 0.005);
  EXPECT_DOUBLE_EQ(s[0].time_s, 0.005);
  EXPECT_NEAR(s[1].dt_s, 0.005, 1e-15);
  EXPECT_EQ(s[2].dtheta_rad.z(), 9e-6);
  EXPECT_EQ(s[2].dvel_m_s.z(), -0.047);
  EXPECT_NEAR(s[2].accel_m_s2.z(), -0.047 / 0.005, 1e-9);
  EXPECT_TRUE(r.problems().empty());
}

TEST(IncrementsReader, ReportsEveryBadLineWithFileLineAndReason) {
  const auto path = test::writeFile("inc_bad.txt",
                                    "# header\n"
                                    "0.01 0 0 0 0 0 -0.098\n"
                                    "0.02 0 0 0 0 0\n"
                                    "0.03 0 x 0 0 0 -0.098\n"
                                    "0.04 0 0 nan 0 0 -0.098\n"
                                    "0.05 0 0 0 0 0 -0.098\n"
                                    "0.05 0 0 0 0 0 -0.098\n"
                                    "0.045 0 0 0 0 0 -0.098\n"
                                    "0.07 0 0 0 inf 0 -0.098\n"
                                    "0.08 0 0 0 0 0 -0.0");
  IncrementsReader r(path);
  const auto s = readAll(r);
  ASSERT_EQ(s.size(), 2u);  // 0.01 and 0.05: the last line is cut inside its last number (-0.098 -> -0.0)
  EXPECT_NEAR(s[1].dt_s, 0.04, 1e-15);  // the gap is kept as a longer interval
  const auto& p = r.problems().kept();
  ASSERT_EQ(p.size(), 7u);
  EXPECT_EQ(p[0].message(), path + ":3: expected 7 columns (time, 3 dtheta, 3 dvel), found 6");
  EXPECT_EQ(p[1].message(), path + ":4: column 3: not a number: 'x'");
  EXPECT_EQ(p[2].message(), path + ":5: column 4: non-finite value 'nan'");
  EXPECT_EQ(p[3].message(), path + ":7: duplicate time 0.05 s after 0.05 s");
  EXPECT_EQ(p[4].message(), path + ":8: time goes backwards to 0.045 s after 0.05 s");
  EXPECT_EQ(p[5].message(), path + ":9: column 5: non-finite value 'inf'");
  EXPECT_EQ(p[6].message(), path + ":10: truncated last line: its last number has 3 characters where the row before had 5");
  EXPECT_FALSE(r.stoppedOnError());
}

TEST(IncrementsReader, TruncatedLastLineIsReported) {
  const auto path = test::writeFile("inc_trunc.txt", "0.01 0 0 0 0 0 -0.098\n0.02 0 0 0 0 0 -0.098\n0.03 0 0");
  IncrementsReader r(path);
  EXPECT_EQ(readAll(r).size(), 2u);
  ASSERT_EQ(r.problems().count(), 1u);
  EXPECT_EQ(r.problems().kept()[0].message(),
            path + ":3: expected 7 columns (time, 3 dtheta, 3 dvel), found 3 (truncated last line)");
}

TEST(IncrementsReader, StopPolicyEndsAtTheFirstProblem) {
  const auto path = test::writeFile("inc_stop.txt", "0.01 0 0 0 0 0 -0.098\n0.02 0 0 0 0 0 -0.098\nbad\n0.04 0 0 0 0 0 -0.098\n");
  IncrementsReader r(path, ErrorPolicy::StopAtFirst);
  EXPECT_EQ(readAll(r).size(), 2u);
  EXPECT_TRUE(r.stoppedOnError());
  EXPECT_EQ(r.problems().count(), 1u);
}

TEST(IncrementsReader, MissingFileAndSingleRow) {
  IncrementsReader missing(test::scratchPath("does-not-exist.txt"));
  ImuSample s;
  EXPECT_FALSE(missing.next(s));
  EXPECT_TRUE(missing.stoppedOnError());
  EXPECT_EQ(missing.problems().kept()[0].message(), test::scratchPath("does-not-exist.txt") + ": byte 0: cannot open file");
  IncrementsReader one(test::writeFile("inc_one.txt", "0.01 0 0 0 0 0 -0.098\n"));
  EXPECT_FALSE(one.next(s));
  EXPECT_TRUE(one.stoppedOnError());
}

TEST(IncrementsWriter, RoundTripIsLossless) {
  const auto path = test::scratchPath("inc_roundtrip.txt");
  std::string error;
  WriterOptions wo;
  wo.header_comments = {"written by a test"};
  auto w = openWriter(path, wo, error);
  ASSERT_TRUE(w) << error;
  std::vector<ImuSample> in;
  for (int k = 1; k <= 5; ++k) {
    ImuSample s;
    s.time_s = k / 207.0;
    s.dt_s = 1 / 207.0;
    s.dtheta_rad = {1e-3 / k, -2e-7 * k, 3.14159e-5};
    s.dvel_m_s = {0.1 / 3.0, -0.2 * k, -9.80665 / 207.0};
    in.push_back(s);
    ASSERT_TRUE(w->write(s));
  }
  ASSERT_TRUE(w->close());
  IncrementsReader r(path);
  const auto out = readAll(r);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].time_s, in[i].time_s);
    EXPECT_EQ(out[i].dtheta_rad, in[i].dtheta_rad);
    EXPECT_EQ(out[i].dvel_m_s, in[i].dvel_m_s);
  }
  EXPECT_FALSE(openWriter(path, WriterOptions{"nosuch", {}}, error));
  EXPECT_EQ(error, "unknown output format 'nosuch'");
}
