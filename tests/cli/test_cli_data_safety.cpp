// Issue 19, item 1 and 7: no command writes over what it reads or into a run folder, outputs appear
// whole or not at all and are checked before any work, and the smaller hostile cases (a directory or an
// unreadable file as input, a full stdout, an interrupted run, a 10 MB bad token).

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/io/run_format.hpp"
#include "core/io/run_writer.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/run_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;
namespace fs = std::filesystem;

namespace {

using test::runCli;

// A scratch copy of a fixture, so a test that failed to refuse cannot damage tests/data.
std::string copyOf(const std::string& fixture, const std::string& name) {
  const std::string path = test::scratchPath(name);
  fs::copy_file(test::testData(fixture), path, fs::copy_options::overwrite_existing);
  return path;
}

// Leftovers of OutputFile (".NAME.partial-PID-N") anywhere in `dir`.
std::size_t partialFiles(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".partial-") != std::string::npos) ++n;
  return n;
}

const std::string kLla = "40.75,-89.67,250";

// The command lines that write `out` while reading `in`, one per writing command.
std::vector<std::vector<std::string>> writersOf(const std::string& in, const std::string& out) {
  return {{"convert", in, "--output", out},
          {"process", in, "--init-lla", kLla, "--output", out},
          {"export", in, "--init-lla", kLla, "--csv", out},
          {"export", in, "--init-lla", kLla, "--json", out},
          {"export", in, "--init-lla", kLla, "--kml", out},
          {"detect", in, "--output", out},
          {"allan", in, "--output", out}};
}

TEST(CliDataSafety, NoCommandWritesOverItsInput) {
  const std::string input = copyOf("gyroview_sample.txt", "safety_in.txt");
  const std::string original = test::readFile(input);
  const std::string hard = test::scratchPath("safety_in_hardlink.txt");
  const std::string soft = test::scratchPath("safety_in_symlink.txt");
  fs::create_hard_link(input, hard);
  fs::create_symlink(input, soft);
  // The same file by its name, a detour, a hard link (same inode) and a symbolic link.
  const std::string detour = (fs::path(input).parent_path() / "." / fs::path(input).filename()).string();
  for (const std::string& out : {input, detour, hard, soft}) {
    for (const auto& argv : writersOf(input, out)) {
      const auto r = runCli(argv);
      EXPECT_EQ(r.code, 1) << argv[0] << " " << argv.back() << ": " << r.err;
      EXPECT_NE(r.err.find("which this command reads"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("nothing written"), std::string::npos) << r.err;
      EXPECT_EQ(test::readFile(input), original) << argv[0] << " changed its input through " << out;
    }
  }
  EXPECT_EQ(partialFiles(fs::path(input).parent_path().string()), 0u);
}

TEST(CliDataSafety, NoCommandWritesIntoARunFolder) {
  const std::string run = test::writeSimulatedRun("safety_run");
  const std::string samples = test::readFile(run + "/samples.csv");
  const std::string meta = test::readFile(run + "/run.json");
  const std::vector<std::vector<std::string>> attempts = {
      {"export", run, "--csv", run + "/samples.csv"},
      {"export", run, "--json", run + "/run.json"},
      {"export", run, "--csv", run + "/extra.csv"},  // a new file inside the run is refused too
      {"convert", run, "--output", run + "/samples.csv"},
      {"convert", test::testData("samples.csv"), "--output", run + "/samples.csv"},
      {"process", run, "--init-lla", kLla, "--output", run + "/events.csv"}};
  for (const auto& argv : attempts) {
    const auto r = runCli(argv);
    EXPECT_EQ(r.code, 1) << argv[0] << " " << argv.back();
    EXPECT_TRUE(r.err.find("run folder") != std::string::npos || r.err.find("which this command reads") != std::string::npos)
        << r.err;
  }
  EXPECT_EQ(test::readFile(run + "/samples.csv"), samples);
  EXPECT_EQ(test::readFile(run + "/run.json"), meta);
  EXPECT_FALSE(fs::exists(run + "/extra.csv"));
  const RunInfo info = inspectRun(run);
  EXPECT_TRUE(info.valid) << info.error;
  EXPECT_EQ(info.state, "closed");
}

TEST(CliDataSafety, EveryOutputIsCheckedBeforeAnyIsWritten) {
  const std::string ok = test::scratchPath("safety_ok.csv");
  const auto r = runCli({"export", test::testData("samples.csv"), "--init-lla", kLla, "--csv", ok, "--json",
                         test::scratchPath("missing-dir/x.json")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such directory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(ok)) << "the CSV was written before the JSON path was checked";
  // One path for two outputs.
  const std::string track = test::scratchPath("safety_track.xml");
  const auto twice = runCli({"export", test::testData("samples.csv"), "--init-lla", kLla, "--kml", track, "--gpx", track});
  EXPECT_EQ(twice.code, 1);
  EXPECT_NE(twice.err.find("also the output of --kml"), std::string::npos) << twice.err;
  EXPECT_FALSE(fs::exists(track));
  // simulate checks --truth before it writes the samples.
  const std::string sim = test::scratchPath("safety_sim.txt");
  const auto s = runCli({"simulate", "--scenario", "seed_push", "--output", sim, "--truth", test::scratchPath("nope/t.csv")});
  EXPECT_EQ(s.code, 1) << s.err;
  EXPECT_FALSE(fs::exists(sim));
  // A directory is not a file output.
  const auto d = runCli({"convert", test::testData("samples.csv"), "--output", fs::path(ok).parent_path().string()});
  EXPECT_EQ(d.code, 1);
  EXPECT_NE(d.err.find("is a directory"), std::string::npos) << d.err;
}

TEST(CliDataSafety, AFailedCommandLeavesThePreviousOutputAndNoHalfFile) {
  // Row 4 is not a sample; with --on-error stop the command fails after writing rows 1-3.
  std::string bad = test::readFile(test::testData("samples.csv"));
  std::size_t at = 0;
  for (int k = 0; k < 4; ++k) at = bad.find('\n', at) + 1;
  bad.insert(at, "this is not a sample\n");
  const std::string input = test::writeFile("safety_bad.csv", bad);
  const std::string dir = fs::path(input).parent_path().string();
  for (const std::string cmd : {"convert", "process", "export"}) {
    const std::string out = test::writeFile("safety_prev_" + cmd + ".csv", "previous contents\n");
    std::vector<std::string> argv = {cmd, input, "--on-error", "stop", cmd == "export" ? "--csv" : "--output", out};
    if (cmd != "convert") argv.insert(argv.end(), {"--init-lla", kLla});
    const auto r = runCli(argv);
    EXPECT_EQ(r.code, 1) << cmd << ": " << r.err;
    EXPECT_EQ(test::readFile(out), "previous contents\n") << cmd << " replaced its output on failure";
  }
  EXPECT_EQ(partialFiles(dir), 0u);
  // Success replaces the file whole and keeps its permissions.
  const std::string out = test::writeFile("safety_replace.csv", "old\n");
  ::chmod(out.c_str(), 0640);
  ASSERT_EQ(runCli({"convert", test::testData("samples.csv"), "--output", out}).code, 0);
  EXPECT_EQ(test::readFile(out).rfind("time_s,", 0), 0u);
  struct stat st {};
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(partialFiles(dir), 0u);
}

TEST(CliDataSafety, ADirectoryAsInputIsNamedAsOne) {
  const std::string dir = test::scratchPath("safety_plain_dir");
  fs::create_directories(dir);
  for (const std::vector<std::string>& argv : std::vector<std::vector<std::string>>{
           {"convert", dir, "--output", test::scratchPath("safety_dir.csv")}, {"detect", dir}}) {
    const auto r = runCli(argv);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(dir + ": is a directory, not a run folder"), std::string::npos) << r.err;
  }
}

TEST(CliDataSafety, AnUnreadableInputGivesTheSystemsReason) {
  // Holds for root too: a path through a regular file fails with ENOTDIR whoever asks.
  const std::string through = test::testData("samples.csv") + "/x.csv";
  const auto r = runCli({"convert", through, "--output", test::scratchPath("safety_nd.csv")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot open: Not a directory"), std::string::npos) << r.err;
  const auto missing = runCli({"convert", test::scratchPath("no-such-file.txt"), "--output", test::scratchPath("safety_nf.csv")});
  EXPECT_NE(missing.err.find("No such file or directory"), std::string::npos) << missing.err;
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: file modes do not deny root, so EACCES cannot be produced";
  const std::string locked = copyOf("samples.csv", "safety_locked.csv");
  ::chmod(locked.c_str(), 0);
  const auto denied = runCli({"convert", locked, "--output", test::scratchPath("safety_locked_out.csv")});
  EXPECT_EQ(denied.code, 1);
  EXPECT_NE(denied.err.find("cannot open: Permission denied"), std::string::npos) << denied.err;
  const std::string ro_dir = test::scratchPath("safety_ro_dir");
  fs::create_directories(ro_dir);
  ::chmod(ro_dir.c_str(), 0555);
  const auto ro = runCli({"convert", test::testData("samples.csv"), "--output", ro_dir + "/out.csv"});
  EXPECT_EQ(ro.code, 1);
  EXPECT_NE(ro.err.find("Permission denied"), std::string::npos) << ro.err;
}

TEST(CliDataSafety, AnInterruptedRunIsReportedAsInterrupted) {
  const std::string dir = test::scratchPath("safety_interrupted_live");
  const std::string crashed = test::scratchPath("safety_interrupted");
  {
    RunWriter w(dir, {});
    for (int k = 1; k <= 50; ++k) {
      ImuSample s;
      s.time_s = k * 0.01;
      s.dt_s = 0.01;
      s.dvel_m_s = {0.0, 0.0, -9.80665 * 0.01};
      w.writeSample(s, 100.0 + s.time_s);
    }
    ASSERT_TRUE(w.flush());
    fs::copy(dir, crashed);  // the folder as a kill -9 leaves it: state still "recording"
  }
  ASSERT_TRUE(inspectRun(crashed).interrupted);
  const auto c = runCli({"convert", crashed, "--output", test::scratchPath("safety_int.csv")});
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.err.find("interrupted recording"), std::string::npos) << c.err;
  EXPECT_NE(c.out.find("1 warnings"), std::string::npos) << c.out;
  const auto e = runCli({"export", crashed, "--init-lla", kLla, "--csv", test::scratchPath("safety_int_export.csv")});
  EXPECT_EQ(e.code, 0) << e.err;
  EXPECT_NE(e.err.find("interrupted recording"), std::string::npos) << e.err;
  // A cleanly closed run says nothing of the kind.
  const auto closed = runCli({"convert", dir, "--output", test::scratchPath("safety_closed.csv")});
  EXPECT_EQ(closed.err.find("interrupted"), std::string::npos) << closed.err;
}

TEST(CliDataSafety, ABadTokenIsEchoedCapped) {
  std::string text = test::readFile(test::testData("samples.csv"));
  const std::size_t row2 = text.find('\n', text.find('\n') + 1) + 1;
  const std::size_t comma = text.find(',', row2);
  text.insert(comma + 1, std::string(10'000'000, 'x'));  // a 10 MB token in gyro_x
  const std::string input = test::writeFile("safety_token.csv", text);
  const auto r = runCli({"convert", input, "--output", test::scratchPath("safety_token_out.csv")});
  EXPECT_EQ(r.code, 0) << r.err.substr(0, 500);
  EXPECT_LT(r.err.size(), 1000u) << "the token was echoed whole";
  EXPECT_NE(r.err.find(" bytes)"), std::string::npos) << r.err.substr(0, 500);
}

TEST(CliDataSafety, AFullStdoutIsAnError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  // The real binary: the check is in main(), after the command, where stdout is flushed.
  const std::string err = test::scratchPath("safety_full.err");
  const std::string cmd = std::string("'") + STRAPDOWN_CLI_PATH + "' align '" + test::testData("lasergyro_600_900_10hz.txt") +
                          "' --init-lla 34.246048,108.909664,380 --window 600:900 >/dev/full 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(test::readFile(err).find("stdout: write failed: No space left on device"), std::string::npos)
      << test::readFile(err);
  const int ok = std::system(("'" + std::string(STRAPDOWN_CLI_PATH) + "' --version >/dev/null").c_str());
  EXPECT_EQ(WEXITSTATUS(ok), 0);
}

}  // namespace
