// Every subcommand: --help shows examples and documents the exit codes; the paths no other suite
// covers (emulate's bad inputs, the top level).

#include <gtest/gtest.h>

#include "tests/cli_test_util.hpp"
#include "tests/test_util.hpp"

using namespace sd;

TEST(CliCommands, EveryHelpHasExamplesAndExitCodes) {
  ASSERT_GE(cli::commandRegistry().size(), 11u);  // align .. simulate, bench
  for (const auto& [name, command] : cli::commandRegistry()) {
    const auto r = test::runCli({name, "--help"});
    EXPECT_EQ(r.code, 0) << name;
    EXPECT_NE(r.out.find("usage: strapdown " + name), std::string::npos) << name;
    EXPECT_NE(r.out.find("examples:\n  strapdown "), std::string::npos) << name << " --help has no example";
    EXPECT_NE(r.out.find("exit codes: 0 "), std::string::npos) << name << " --help documents no exit codes";
    EXPECT_NE(r.out.find("2 usage error"), std::string::npos) << name;
  }
}

TEST(CliCommands, TopLevelUsageAndVersion) {
  auto r = test::runCli({});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bench"), std::string::npos) << r.err;
  r = test::runCli({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, std::string("strapdown ") + STRAPDOWN_VERSION + "\n");
  r = test::runCli({"export", "--no-such-option"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--no-such-option"), std::string::npos) << r.err;
}

TEST(CliCommands, EmulateBadInputs) {
  auto r = test::runCli({"emulate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--input"), std::string::npos) << r.err;
  const std::string missing = test::scratchPath("no_such_samples.txt");
  r = test::runCli({"emulate", "--input", missing, "--max-seconds", "1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  r = test::runCli({"emulate", "--input", missing, "--baud", "-5"});
  EXPECT_EQ(r.code, 2) << r.err;
}
