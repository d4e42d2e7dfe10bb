// End-to-end runs of the wiresim command line: every subcommand, options, exit statuses and
// the located error format on stderr.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunCli;

std::string WriteDiagram(const std::string& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir + "/" + name) << text;
  return dir + "/" + name;
}

const char kDecay[] = R"(wiresim: 1
parameters:
  a: 1.5
simulation: {stop_time: 2, output_interval: 0.5, rel_tol: 1e-10, abs_tol: 1e-12}
blocks:
  x: {type: Integrator, initial: 1}
  k: {type: Gain, gain: -a}
  scope: {type: Scope, inputs: [x]}
connections:
  - x -> k, scope.x
  - k -> x
)";

TEST(CliRun, WritesTheCsvAndASummary) {
  std::string dir = testing::TempDir();
  std::string path = WriteDiagram(dir, "decay.yaml", kDecay);
  auto r = RunCli("run '" + path + "' -o '" + dir + "/out'");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.err.find("simulated 0 to 2 s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("RHS evaluations"), std::string::npos) << r.err;
  testing::ScopeData s = testing::ReadCsv(dir + "/out/scope.csv");
  ASSERT_EQ(s.columns, (std::vector<std::string>{"time", "x"}));
  ASSERT_EQ(s.rows.size(), 5u);
  for (const auto& row : s.rows) EXPECT_NEAR(row[1], std::exp(-1.5 * row[0]), 1e-8);
}

TEST(CliRun, OptionsOverrideTheFile) {
  std::string dir = testing::TempDir();
  std::string path = WriteDiagram(dir, "decay.yaml", kDecay);
  auto r = RunCli("run '" + path + "' -o '" + dir +
                  "/o' --set a=3 --set x.initial=2 "
                  "--stop-time 3 --solver rk4 --quiet");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // --quiet: no summary
  testing::ScopeData s = testing::ReadCsv(dir + "/o/scope.csv");
  ASSERT_EQ(s.rows.size(), 7u);
  EXPECT_NEAR(s.rows.back()[1], 2 * std::exp(-3.0 * 3), 1e-9);  // rk4 at h = 1e-3
}

TEST(CliRun, DefaultOutputDirectoryIsOut) {
  std::string dir = testing::TempDir();
  WriteDiagram(dir, "decay.yaml", kDecay);
  auto r = RunCli("run decay.yaml --quiet", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/scope.csv"));
}

TEST(CliRun, InvalidDiagramExits2WithALocatedError) {
  std::string dir = testing::TempDir();
  std::string path =
      WriteDiagram(dir, "bad.yaml", "wiresim: 1\nblocks:\n  k: {type: Gain, gian: 1}\n");
  auto r = RunCli("run '" + path + "' -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_EQ(r.err.rfind(path + ":3:19: error: block 'k': unknown parameter 'gian'", 0), 0u)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/scope.csv"));  // nothing simulated
}

TEST(CliRun, BadCommandLineExits2) {
  EXPECT_EQ(RunCli("").exit_status, 2);
  EXPECT_EQ(RunCli("run").exit_status, 2);
  EXPECT_EQ(RunCli("frobnicate x.yaml").exit_status, 2);
  std::string dir = testing::TempDir();
  std::string path = WriteDiagram(dir, "decay.yaml", kDecay);
  auto solver = RunCli("run '" + path + "' --solver rk5");
  EXPECT_EQ(solver.exit_status, 2);
  EXPECT_NE(solver.err.find("unknown solver 'rk5'"), std::string::npos) << solver.err;
  auto stop = RunCli("run '" + path + "' --stop-time -1");
  EXPECT_EQ(stop.exit_status, 2);
  EXPECT_NE(stop.err.find("stop_time"), std::string::npos) << stop.err;
  auto missing = RunCli("run '" + dir + "/nowhere.yaml'");
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_NE(missing.err.find("cannot open file"), std::string::npos) << missing.err;
}

TEST(CliRun, SolverFailureExits1AndNamesTheTime) {
  std::string dir = testing::TempDir();
  std::string path = WriteDiagram(dir, "blow.yaml", testing::BlowUpDiagram("{stop_time: 2}"));
  auto r = RunCli("run '" + path + "' -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_NE(r.err.find("simulation failed at t = 0.99"), std::string::npos) << r.err;
  testing::ScopeData s = testing::ReadCsv(dir + "/out/scope.csv");
  EXPECT_GE(s.rows.size(), 99u);  // every row up to t = 0.98 is kept
}

TEST(CliCheck, PrintsOrderStatesZeroCrossingsAndRates) {
  std::string dir = testing::TempDir();
  std::string path = WriteDiagram(dir, "d.yaml", R"(wiresim: 1
blocks:
  s: {type: Sine}
  sg: {type: Sign}
  z: {type: UnitDelay, sample_time: 0.2}
  x: {type: Integrator}
  t: {type: Terminator}
connections:
  - s -> sg
  - sg -> x
  - x -> z
  - z -> t
)");
  auto r = RunCli("check '" + path + "'");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_LT(r.out.find("s (Sine)"), r.out.find("sg (Sign)"));
  EXPECT_NE(r.out.find("continuous states: 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("x.x"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("zero-crossing functions: 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[discrete 0.2 s]"), std::string::npos) << r.out;
}

TEST(CliGraph, PrintsDot) {
  std::string dir = testing::TempDir();
  std::string path = WriteDiagram(dir, "decay.yaml", kDecay);
  auto r = RunCli("graph '" + path + "'");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("digraph \"decay\" {", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"x\" -> \"k\" [label=\"out -> in\"]"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.back(), '\n');
}

TEST(CliRun, PaperDiagramRunsFromTheRepository) {
  std::string dir = testing::TempDir();
  auto r = RunCli("run '" + testing::SourceDir() + "/diagrams/fig5_nominal.yaml' -o '" + dir +
                  "' --quiet");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/smc.scope.csv"));  // a scope inside a subsystem
}

}  // namespace
}  // namespace wiresim

namespace wiresim {
namespace {

// A diagram of each block family runs from the command line.
TEST(CliExamples, EveryFamilyDiagramRuns) {
  for (const char* name : {"sources", "math", "continuous", "discrete", "sinks", "spring"}) {
    std::string dir = testing::TempDir();
    auto r = RunCli("run '" + testing::SourceDir() + "/diagrams/examples/" + name + ".yaml' -o '" +
                    dir + "' --quiet");
    EXPECT_EQ(r.exit_status, 0) << name << ": " << r.err;
    EXPECT_TRUE(std::filesystem::exists(dir + "/scope.csv")) << name;
  }
  // The dropped ball stops at the ground: h = 2 - g t^2 / 2 = 0 at t = sqrt(4 / 9.81), located
  // to 1e-9 s with tolerances that make the solution itself that accurate (the last row is the
  // stop instant).
  std::string dir = testing::TempDir();
  ASSERT_EQ(RunCli("run '" + testing::SourceDir() + "/diagrams/examples/sinks.yaml' -o '" + dir +
                   "' --quiet --rel-tol 1e-11 --abs-tol 1e-13")
                .exit_status,
            0);
  testing::ScopeData s = testing::ReadCsv(dir + "/scope.csv");
  ASSERT_FALSE(s.rows.empty());
  EXPECT_NEAR(s.rows.back()[0], std::sqrt(4 / 9.81), 1e-9);
  EXPECT_NEAR(s.rows.back()[1], 0, 1e-8);
}

}  // namespace
}  // namespace wiresim
