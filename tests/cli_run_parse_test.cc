// tools/cli/main.cc parses a plain `wiresim run` command line with an application of the run
// subcommand alone (building every subcommand's options was a tenth of a whole run). Here
// each command line that takes that path is run beside one of the same meaning that does not
// (combined short flags, `--output=`, which OnlyRun leaves to the whole application): the same
// CSV and run.yaml. A line the short path cannot parse is reported by the whole application.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;
using testing::RunCli;

TEST(CliRunParse, TheShortPathMeansWhatTheWholeApplicationMeans) {
  const std::string dir = testing::TempDir();
  testing::Write(dir, "lag.yaml", testing::LagDiagram(2));
  struct Pair {
    std::string short_path, whole;
  } pairs[] = {
      {"run lag.yaml -q -o a", "run lag.yaml -qo b"},
      {"run -q lag.yaml --stop-time 0.5 --set tau=3 -o a",
       "run -qo b lag.yaml --stop-time=0.5 --set=tau=3"},
      {"run lag.yaml --quiet --solver rk4 --events -o a",
       "run lag.yaml -q --solver=rk4 --events --output=b"},
  };
  for (const Pair& p : pairs) {
    std::filesystem::remove_all(dir + "/a");
    std::filesystem::remove_all(dir + "/b");
    const auto fast = RunCli(p.short_path, dir);
    const auto whole = RunCli(p.whole, dir);
    ASSERT_EQ(fast.exit_status, 0) << p.short_path << "\n" << fast.err;
    ASSERT_EQ(whole.exit_status, 0) << p.whole << "\n" << whole.err;
    EXPECT_EQ(fast.err, whole.err);
    EXPECT_EQ(ReadAll(dir + "/a/scope.csv"), ReadAll(dir + "/b/scope.csv")) << p.short_path;
    EXPECT_EQ(ReadAll(dir + "/a/run.yaml"), ReadAll(dir + "/b/run.yaml")) << p.short_path;
    EXPECT_FALSE(ReadAll(dir + "/a/scope.csv").empty());
  }
}

TEST(CliRunParse, WhatTheShortPathCannotParseTheWholeApplicationReports) {
  const std::string dir = testing::TempDir();
  testing::Write(dir, "lag.yaml", testing::LagDiagram(2));
  for (const char* line :
       {"run lag.yaml --stop-time", "run lag.yaml lag.yaml -q", "run lag.yaml -q --solver"}) {
    const auto r = RunCli(line, dir);
    EXPECT_EQ(r.exit_status, 2) << line;
    EXPECT_NE(r.err.find("wiresim: error: "), std::string::npos) << line << "\n" << r.err;
    EXPECT_NE(r.err.find("(run 'wiresim --help' for usage)"), std::string::npos) << r.err;
  }
  // Help and version are never the short path's.
  const auto help = RunCli("run --help", dir);
  EXPECT_EQ(help.exit_status, 0);
  EXPECT_NE(help.out.find("--output-interval"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace wiresim
