// `wiresim sweep` end to end: summaries against closed forms and against single `wiresim run`
// calls, byte-identical for any --jobs, --resume, statuses, located errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;

using testing::RunCli;
using testing::TempDir;
using testing::Write;

// y' = (k u - y) / tau, a unit step at 0: y = k (1 - exp(-t / tau)).
const std::string kLag = testing::LagDiagram(3);

constexpr const char* kLagSweep = R"(wiresim_sweep: 1
diagram: lag.yaml
grid:
  k: [1, 2]
  tau: {from: 0.5, to: 1.5, count: 3}
metrics:
  y_end: final(scope.y)
  half: crossing_time(scope.y, k / 2)
  area: integral(scope.y)
  settle: settling_time(scope.y, k * (1 - exp(-3 / tau)), 0.02)
)";

std::vector<std::vector<std::string>> ReadRows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(ReadAll(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

std::string LagDir() {
  std::string dir = TempDir();
  Write(dir, "lag.yaml", kLag);
  Write(dir, "sweep.yaml", kLagSweep);
  return dir;
}

TEST(SweepCli, MetricsAgreeWithTheClosedForm) {
  std::string dir = LagDir();
  auto r = RunCli("sweep sweep.yaml -o out -q --jobs 1", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  auto rows = ReadRows(dir + "/out/summary.csv");
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(ReadAll(dir + "/out/summary.csv").substr(0, 63),
            "run,k,tau,status,end_time,steps,y_end,half,area,settle\n0,1,0.5,");
  const double taus[] = {0.5, 1, 1.5};
  for (int i = 0; i < 6; ++i) {
    const auto& c = rows[i + 1];
    ASSERT_EQ(c.size(), 10u);
    const double k = i < 3 ? 1 : 2, tau = taus[i % 3];
    EXPECT_EQ(c[0], std::to_string(i));
    EXPECT_EQ(c[3], "ok");
    EXPECT_EQ(c[4], "3");
    EXPECT_NEAR(std::stod(c[6]), k * (1 - std::exp(-3 / tau)), 1e-5 * k);
    // Linear interpolation on the 10 ms grid: error about h^2 / 8 / tau.
    EXPECT_NEAR(std::stod(c[7]), tau * std::log(2.0), 5e-5);
    // The trapezoid on the 10 ms grid: error about h^2 / 12 times the integral of |y''|.
    EXPECT_NEAR(std::stod(c[8]), k * (3 - tau * (1 - std::exp(-3 / tau))), 1e-4 * k);
    // |y - F| <= 0.02 F with F = y(3): exp(-t/tau) <= exp(-3/tau) + 0.02 (1 - exp(-3/tau)),
    // to within a grid step.
    const double e3 = std::exp(-3 / tau);
    const double settle = -tau * std::log(e3 + 0.02 * (1 - e3));
    EXPECT_NEAR(std::stod(c[9]), settle, 0.011);
  }
}

TEST(SweepCli, SummaryIsByteIdenticalForOneTwoAndEightJobs) {
  std::string dir = LagDir();
  for (const char* jobs : {"1", "2", "8"}) {
    auto r = RunCli(std::string("sweep sweep.yaml -q -o out") + jobs + " --jobs " + jobs, dir);
    ASSERT_EQ(r.exit_status, 0) << r.err;
  }
  std::string one = ReadAll(dir + "/out1/summary.csv");
  EXPECT_EQ(one, ReadAll(dir + "/out2/summary.csv"));
  EXPECT_EQ(one, ReadAll(dir + "/out8/summary.csv"));
}

// --recompile compiles every run anew instead of re-binding the worker's diagram: the same
// summary, byte for byte.
TEST(SweepCli, RecompilingEveryRunGivesTheSameSummaryAsReBinding) {
  std::string dir = LagDir();
  ASSERT_EQ(RunCli("sweep sweep.yaml -q -o rebound --jobs 2", dir).exit_status, 0);
  auto r = RunCli("sweep sweep.yaml -q -o compiled --jobs 1 --recompile", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(ReadAll(dir + "/rebound/summary.csv"), ReadAll(dir + "/compiled/summary.csv"));
  EXPECT_EQ(ReadAll(dir + "/rebound/messages.csv"), ReadAll(dir + "/compiled/messages.csv"));
}

TEST(SweepCli, KeptRunEqualsASingleRunWithTheSameSets) {
  std::string dir = LagDir();
  std::string text = kLagSweep;
  Write(dir, "keep.yaml", text + "keep: all\n");
  auto r = RunCli("sweep keep.yaml -o out -q", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  // Run 4: k = 2, tau = 1.
  auto single = RunCli("run lag.yaml -q -o single --set k=2 --set tau=1", dir);
  ASSERT_EQ(single.exit_status, 0) << single.err;
  std::string csv = ReadAll(dir + "/single/scope.csv");
  EXPECT_EQ(ReadAll(dir + "/out/runs/4/scope.csv"), csv);
  // Its final value is the summary's y_end, to the last digit.
  std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_EQ(ReadRows(dir + "/out/summary.csv")[5][6] + "\n", last.substr(last.find(',') + 1));
}

TEST(SweepCli, WithoutKeepNoRunCsvIsWritten) {
  std::string dir = LagDir();
  ASSERT_EQ(RunCli("sweep sweep.yaml -o out -q", dir).exit_status, 0);
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/runs"));
  EXPECT_EQ(ReadAll(dir + "/out/messages.csv"), "run,status,message\n");
}

TEST(SweepCli, InvalidAndStoppedRunsHaveTheirStatusAndTheSweepGoesOn) {
  std::string dir = LagDir();
  Write(dir, "bad.yaml", R"(wiresim_sweep: 1
diagram: lag.yaml
simulation: {stop_time: 1}
grid:
  g.den: [[1, 1], [0, 0]]
metrics:
  y_end: final(scope.y)
)");
  auto r = RunCli("sweep bad.yaml -o out -q", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::string summary = ReadAll(dir + "/out/summary.csv");
  EXPECT_NE(summary.find("\n0,\"[1, 1]\",ok,1,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\n1,\"[0, 0]\",invalid,,,\n"), std::string::npos) << summary;
  std::string messages = ReadAll(dir + "/out/messages.csv");
  EXPECT_EQ(messages.find("run,status,message\n1,invalid,"), 0u) << messages;
}

TEST(SweepCli, ErrorsOfTheSweepFileAreLocatedAndNothingRuns) {
  std::string dir = LagDir();
  Write(dir, "unknown.yaml", "wiresim_sweep: 1\ndiagram: lag.yaml\ngrid:\n  kk: [1, 2]\n");
  auto r = RunCli("sweep unknown.yaml -o out", dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_EQ(r.err.find("unknown.yaml:4:3: error: 'kk' names nothing: 'lag.yaml' has no parameter "
                       "'kk' (its parameters: k, tau)"),
            0u)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));

  Write(dir, "block.yaml", "wiresim_sweep: 1\ndiagram: lag.yaml\nset: {g.gain: 2}\n");
  r = RunCli("sweep block.yaml", dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_EQ(r.err.find("block.yaml:3:7: error: 'g.gain' names nothing: block 'g' (TransferFcn) "
                       "has no parameter 'gain'"),
            0u)
      << r.err;

  Write(dir, "scope.yaml", "wiresim_sweep: 1\ndiagram: lag.yaml\nmetrics:\n  e: final(scope.z)\n");
  r = RunCli("sweep scope.yaml", dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_EQ(r.err.find("scope.yaml:4:6: error: metric 'e': Scope 'scope' has no column 'z' "
                       "(columns: y)"),
            0u)
      << r.err;

  // The diagram invalid with only `set` applied: exit 2, nothing run.
  Write(dir, "set.yaml", "wiresim_sweep: 1\ndiagram: lag.yaml\nset: {g.den: [0, 0]}\n");
  EXPECT_EQ(RunCli("sweep set.yaml -o out", dir).exit_status, 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

TEST(SweepCli, DryRunPrintsTheTableAndWritesNothing) {
  std::string dir = LagDir();
  auto r = RunCli("sweep sweep.yaml --dry-run -o out", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(r.out,
            "0 k=1 tau=0.5\n1 k=1 tau=1\n2 k=1 tau=1.5\n3 k=2 tau=0.5\n4 k=2 tau=1\n"
            "5 k=2 tau=1.5\n");
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

TEST(SweepCli, ResumeKeepsTheRowsAndRunsTheRestAndRefusesChangedInputs) {
  std::string dir = LagDir();
  ASSERT_EQ(RunCli("sweep sweep.yaml -o full -q", dir).exit_status, 0);
  const std::string full = ReadAll(dir + "/full/summary.csv");
  ASSERT_EQ(RunCli("sweep sweep.yaml -o part -q", dir).exit_status, 0);
  // Keep the header, run 0 and run 3 (a row whose runs before it are missing), as an
  // interrupted sweep may leave them; cut the last row short.
  auto lines = ReadRows(dir + "/part/summary.csv");
  std::istringstream in(full);
  std::vector<std::string> text;
  for (std::string line; std::getline(in, line);) text.push_back(line + "\n");
  Write(dir + "/part", "summary.csv", text[0] + text[1] + text[4] + text[5].substr(0, 5));
  auto r = RunCli("sweep sweep.yaml -o part -q --resume", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(ReadAll(dir + "/part/summary.csv"), full);

  // A changed diagram: refused, the summary left alone.
  Write(dir, "lag.yaml", std::string(kLag) + "# changed\n");
  r = RunCli("sweep sweep.yaml -o part -q --resume", dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("is not what the summary was made from"), std::string::npos) << r.err;
  EXPECT_EQ(ReadAll(dir + "/part/summary.csv"), full);
}

// inputs.sha256 holds the CSV a FromFile block reads: a sweep made from other data is not
// resumed into.
TEST(SweepCli, ResumeRefusesAChangedDataFile) {
  std::string dir = TempDir();
  Write(dir, "u.csv", "time,u\n0,1\n1,2\n");
  Write(dir, "lag.yaml", R"(wiresim: 1
parameters: {k: 1}
simulation: {stop_time: 1}
blocks:
  u: {type: FromFile, file: u.csv}
  g: {type: Gain, gain: k}
  scope: {type: Scope, inputs: [y]}
connections:
  - u -> g
  - g -> scope.y
)");
  Write(dir, "sweep.yaml",
        "wiresim_sweep: 1\ndiagram: lag.yaml\ngrid: {k: [1, 2]}\nmetrics: {y: final(scope.y)}\n");
  auto r = RunCli("sweep sweep.yaml -o out -q", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(ReadAll(dir + "/out/inputs.sha256").find("  u.csv\n"), std::string::npos);
  const std::string summary = ReadAll(dir + "/out/summary.csv");
  ASSERT_EQ(RunCli("sweep sweep.yaml -o out -q --resume", dir).exit_status, 0);

  Write(dir, "u.csv", "time,u\n0,1\n1,3\n");
  r = RunCli("sweep sweep.yaml -o out -q --resume", dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("'u.csv' is not what the summary was made from"), std::string::npos)
      << r.err;
  EXPECT_EQ(ReadAll(dir + "/out/summary.csv"), summary);
}

// A data file that only some runs name (a grid over FromFile's `file`) is in inputs.sha256 too,
// from the run that first read it: changing it refuses --resume, whichever worker ran it.
TEST(SweepCli, ResumeRefusesAChangedDataFileThatOnlyOneRunNames) {
  for (const char* jobs : {"1", "2"}) {
    SCOPED_TRACE(std::string("--jobs ") + jobs);
    std::string dir = TempDir();
    Write(dir, "a.csv", "time,u\n0,1\n1,2\n");
    Write(dir, "b.csv", "time,u\n0,5\n1,7\n");
    Write(dir, "lag.yaml", R"(wiresim: 1
simulation: {stop_time: 1}
blocks:
  u: {type: FromFile, file: a.csv}
  scope: {type: Scope, inputs: [y]}
connections:
  - u -> scope.y
)");
    Write(dir, "sweep.yaml",
          "wiresim_sweep: 1\ndiagram: lag.yaml\ngrid: {u.file: [a.csv, a.csv, b.csv, a.csv]}\n"
          "metrics: {y: final(scope.y)}\n");
    const std::string run = std::string("sweep sweep.yaml -o out -q --jobs ") + jobs;
    auto r = RunCli(run, dir);
    ASSERT_EQ(r.exit_status, 0) << r.err;
    const std::string summary = ReadAll(dir + "/out/summary.csv");
    // Run 2 read b.csv: its final value, 7.
    EXPECT_NE(summary.find("\n2,b.csv,ok,1,"), std::string::npos) << summary;
    EXPECT_NE(summary.find(",7\n3,"), std::string::npos) << summary;
    EXPECT_NE(ReadAll(dir + "/out/inputs.sha256").find("  b.csv\n"), std::string::npos);
    ASSERT_EQ(RunCli(run + " --resume", dir).exit_status, 0);

    Write(dir, "b.csv", "time,u\n0,5\n1,8\n");
    r = RunCli(run + " --resume", dir);
    EXPECT_EQ(r.exit_status, 2);
    EXPECT_NE(r.err.find("'b.csv' is not what the summary was made from"), std::string::npos)
        << r.err;
    EXPECT_EQ(ReadAll(dir + "/out/summary.csv"), summary);
  }
}

}  // namespace
}  // namespace wiresim

namespace wiresim {
namespace {

// A lightly damped oscillator driven at resonance: about 20 ms a run.
constexpr const char* kOscillator = R"(wiresim: 1
parameters: {w: 10}
simulation: {stop_time: 60}
blocks:
  u: {type: Sine, amplitude: 1, frequency: w}
  g: {type: TransferFcn, num: [1], den: [1, 0.1, 100]}
  scope: {type: Scope, inputs: [y]}
connections:
  - u -> g
  - g -> scope.y
)";

TEST(SweepCli, InterruptLeavesCompleteRowsAndResumeFinishesTheSameSummary) {
  std::string dir = TempDir();
  Write(dir, "osc.yaml", kOscillator);
  Write(dir, "s.yaml",
        "wiresim_sweep: 1\ndiagram: osc.yaml\ngrid: {w: {from: 9, to: 11, count: 400}}\n"
        "metrics: {peak: max_abs(scope.y)}\n");
  // Appended, not one operator+ chain from a literal: GCC 12 warns falsely (-Wrestrict).
  std::string cmd = "'";
  cmd += WIRESIM_BINARY;
  cmd += "' sweep s.yaml -q --jobs 2 ";
  // Started in the background and interrupted once it has written a few rows (not after a
  // fixed time: a fast machine finished 40 runs in 0.3 s, a loaded one had not started).
  const std::string script =
      "cd '" + dir + "' && (" + cmd +
      "-o cut & pid=$!; for i in $(seq 3000); do [ -f cut/summary.csv ] && "
      "[ $(wc -l < cut/summary.csv) -ge 4 ] && break; sleep 0.01; done; kill -INT $pid; "
      "wait $pid; echo $? > status)";
  ASSERT_EQ(std::system(script.c_str()), 0);
  const int status = std::stoi(ReadAll(dir + "/status"));
  const std::string cut = ReadAll(dir + "/cut/summary.csv");
  ASSERT_EQ(RunCli("sweep s.yaml -q -o full", dir).exit_status, 0);
  const std::string full = ReadAll(dir + "/full/summary.csv");
  if (status == 0) GTEST_SKIP() << "the sweep finished before the signal";
  EXPECT_EQ(status, 130);
  // Every row written is a whole row of the uninterrupted summary, and some runs are missing.
  ASSERT_FALSE(cut.empty());
  EXPECT_EQ(cut.back(), '\n');
  std::istringstream rows(cut);
  int n = 0;
  for (std::string line; std::getline(rows, line); ++n)
    EXPECT_NE(full.find(line + "\n"), std::string::npos) << line;
  EXPECT_LT(n, 401);
  auto r = RunCli("sweep s.yaml -q -o cut --resume --jobs 2", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(ReadAll(dir + "/cut/summary.csv"), full);
}

}  // namespace
}  // namespace wiresim
