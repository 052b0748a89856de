// OutputFile (core/io/output_file.hpp): an output appears whole or not at all, through symbolic links
// to their targets, and never by renaming over /dev or /proc (/dev/stdout must stay a link).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "core/io/nav_csv_writer.hpp"
#include "core/io/output_file.hpp"
#include "tests/test_util.hpp"

using namespace sd;
namespace fs = std::filesystem;

TEST(OutputFile, AppearsOnlyWhenCommitted) {
  const std::string path = test::writeFile("of_target.txt", "old\n");
  {
    OutputFile out(path);
    ASSERT_TRUE(out.ok()) << out.error();
    std::fputs("new\n", out.get());
    EXPECT_EQ(test::readFile(path), "old\n");  // not yet
  }  // dropped without commit
  EXPECT_EQ(test::readFile(path), "old\n");
  OutputFile out(path);
  std::fputs("new\n", out.get());
  ASSERT_TRUE(out.commit()) << out.error();
  EXPECT_TRUE(out.commit());  // idempotent
  EXPECT_EQ(test::readFile(path), "new\n");
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
}

TEST(OutputFile, ASymbolicLinkKeepsPointingAtTheNewFile) {
  const std::string target = test::writeFile("of_link_target.txt", "old\n");
  const std::string link = test::scratchPath("of_link.txt");
  fs::create_symlink(target, link);
  OutputFile out(link);
  std::fputs("new\n", out.get());
  ASSERT_TRUE(out.commit()) << out.error();
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(test::readFile(target), "new\n");
}

TEST(OutputFile, DevAndProcAreWrittenInPlace) {
  EXPECT_EQ(partialPathFor("/dev/stdout"), "");
  EXPECT_EQ(partialPathFor("/dev/null"), "");
  const std::string link = test::scratchPath("of_to_proc");
  fs::create_symlink("/proc/self/fd/1", link);
  EXPECT_EQ(partialPathFor(link), "");
  OutputFile out("/dev/null");
  ASSERT_TRUE(out.ok()) << out.error();
  std::fputs("discarded\n", out.get());
  ASSERT_TRUE(out.commit()) << out.error();
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(OutputFile, AFailedOpenSaysWhy) {
  OutputFile out(test::scratchPath("no-such-dir/x.txt"));
  EXPECT_FALSE(out.ok());
  EXPECT_NE(out.error().find("cannot open for writing: No such file or directory"), std::string::npos) << out.error();
  EXPECT_FALSE(out.commit());
}

TEST(OutputFile, ANonFiniteSolutionIsNeverWritten) {
  // Issue 19: no NaN or infinity reaches a file. A diverged solution fails the writer: the old file
  // stays as it was, and the message names the time.
  const std::string path = test::writeFile("of_nan.csv", "old\n");
  NavState s;
  s.time_s = 1.5;
  {
    NavCsvWriter w(path, {"sigma_n_m"});
    ASSERT_TRUE(w.ok()) << w.error();
    w.write(s, {std::nan("")});  // NaN in an extra column means "not defined": fine
    EXPECT_TRUE(w.ok());
    s.time_s = 2.25;
    s.vel_n_m_s.y() = std::numeric_limits<double>::infinity();
    w.write(s);
    EXPECT_FALSE(w.ok());
    EXPECT_FALSE(w.close());
    EXPECT_NE(w.error().find("not finite at 2.25 s"), std::string::npos) << w.error();
  }
  EXPECT_EQ(test::readFile(path), "old\n");
}
