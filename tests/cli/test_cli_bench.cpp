// strapdown bench: that it runs and prints its fields (timing itself belongs to bench/, not to tests).

#include <gtest/gtest.h>

#include <regex>

#include "tests/cli_test_util.hpp"

using namespace sd;

TEST(CliBench, RunsATinyBenchmarkAndPrintsEveryFigure) {
  const auto r = test::runCli({"bench", "--seconds", "0.5", "--repeats", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  // 0.5 s at 207 Hz: samples 1..103 (t = k / 207 <= 0.5).
  EXPECT_NE(r.out.find("0.5 s = 103 samples"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("median of 3 repeats"), std::string::npos) << r.out;
  for (const char* field : {"mechanization +[0-9.]+ ns/epoch", "pipeline none +[0-9.]+ us/sample",
                            "pipeline zupt\\+nhc +[0-9.]+ us/sample", "real-time factor"}) {
    EXPECT_TRUE(std::regex_search(r.out, std::regex(field))) << field << "\n" << r.out;
  }
}

TEST(CliBench, BadOptionsAreUsageErrors) {
  auto r = test::runCli({"bench", "--seconds", "-1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--seconds must be within 0.1 .. 3600"), std::string::npos) << r.err;
  r = test::runCli({"bench", "--repeats", "0"});
  EXPECT_EQ(r.code, 2);
  r = test::runCli({"bench", "extra"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(test::runCli({"bench", "--help"}).out.find("examples:"), std::string::npos);
}
