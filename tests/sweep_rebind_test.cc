// Parameter re-binding (engine/rebind.h): a worker's diagram re-bound from run to run gives the
// summary rows that compiling every run anew gives, byte for byte; values that change the
// structure compile anew; values reach every block whose parameters mention them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "engine/sweep_runner.h"
#include "test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;

using testing::SourceDir;
using testing::TempDir;

// Runs `runs` of the sweep one after another on one worker (re-bound from each run to the
// next, however far apart) and compiled for each run alone; expects the same rows.
void ExpectSameRows(const SweepFile& sweep, const std::vector<long>& runs, SweepWorker* worker) {
  SweepRunner runner(sweep);
  runner.Validate();
  for (long i : runs) {
    const RunResult rebound = runner.Run(i, nullptr, worker);
    const RunResult compiled = runner.Run(i);
    EXPECT_EQ(SummaryRow(sweep, rebound), SummaryRow(sweep, compiled)) << "run " << i;
    EXPECT_EQ(MessageRow(rebound), MessageRow(compiled)) << "run " << i;
  }
}

// The paper's studies, shortened to 2 s and 3 draws a point; a sample of their runs, spread
// over the whole table (every structural axis value, every delay).
class PaperStudyRebind : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperStudyRebind, SameRowsAsCompilingEveryRun) {
  const std::string path = SourceDir() + "/diagrams/sweeps/" + GetParam() + ".yaml";
  std::string text = ReadAll(path);
  text = std::regex_replace(text, std::regex("stop_time: 20"), "stop_time: 2");
  text = std::regex_replace(text, std::regex("runs: 100"), "runs: 3");
  const SweepFile sweep = ParseSweepText(text, path);
  std::vector<long> runs;
  const long step = std::max(1L, sweep.total_runs() / 12);
  for (long i = 0; i < sweep.total_runs(); i += step) runs.push_back(i);
  runs.push_back(1);  // a neighbour: only the fastest name changes
  SweepWorker worker;
  ExpectSameRows(sweep, runs, &worker);
  ASSERT_TRUE(worker.diagram);
  EXPECT_GT(worker.diagram->rebinds(), 0) << "every run compiled anew";
}

INSTANTIATE_TEST_SUITE_P(Sweeps, PaperStudyRebind,
                         ::testing::Values("delay_pid_step", "delay_pid_regulation",
                                           "delay_smc_step", "delay_smc_regulation", "mass_pid",
                                           "mass_smc", "noise_pid", "noise_smc"));

// A name reaches blocks through the top-level workspace, a subsystem's parameter mapping, an
// Fcn's expression and a block parameter: y = 2 k + 3 (k + 1) + g, g the gain.
constexpr const char* kInner = R"(wiresim: 1
parameters: {m: 1}
blocks:
  in: {type: Inport}
  f: {type: Fcn, expr: "m * u"}
  out: {type: Outport}
connections:
  - in -> f
  - f -> out
)";

constexpr const char* kOuter = R"(wiresim: 1
parameters: {k: 1, kk: 2 * k}
simulation: {stop_time: 1}
blocks:
  one: {type: Constant, value: 1}
  sub: {type: Subsystem, file: inner.yaml, parameters: {m: kk}}
  c: {type: Constant, value: 3 * (k + 1)}
  gain: {type: Gain, gain: 1}
  w: {type: Constant, value: [1, 1]}
  sum: {type: Sum, signs: "+++"}
  scope: {type: Scope, inputs: [y, w]}
connections:
  - one -> sub, gain
  - sub -> sum.in1
  - c -> sum.in2
  - gain -> sum.in3
  - sum -> scope.y
  - w -> scope.w
)";

SweepFile WriteSweep(const std::string& dir, const std::string& grid) {
  std::ofstream(dir + "/inner.yaml") << kInner;
  std::ofstream(dir + "/outer.yaml") << kOuter;
  const std::string path = dir + "/s.yaml";
  std::ofstream(path) << "wiresim_sweep: 1\ndiagram: outer.yaml\ngrid:\n"
                      << grid << "metrics:\n  y: final(scope.y)\n";
  return LoadSweepFile(path);
}

TEST(SweepRebind, ValuesReachWorkspacesSubsystemsFcnAndBlocks) {
  const std::string dir = TempDir();
  const SweepFile sweep = WriteSweep(dir, "  k: [1, 2, 3]\n  gain.gain: [1, 10]\n");
  SweepRunner runner(sweep);
  runner.Validate();
  SweepWorker worker;
  for (long i = 0; i < sweep.total_runs(); ++i) {
    const double k = 1 + static_cast<double>(i / 2), g = i % 2 ? 10 : 1;
    const RunResult r = runner.Run(i, nullptr, &worker);
    ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
    ASSERT_TRUE(r.metrics[0].has_value());
    EXPECT_DOUBLE_EQ(*r.metrics[0], 2 * k + 3 * (k + 1) + g) << "run " << i;
  }
  EXPECT_EQ(worker.diagram->compiles(), 1);
  EXPECT_EQ(worker.diagram->rebinds(), sweep.total_runs() - 1);
}

TEST(SweepRebind, AWidthChangeCompilesAnewAndAnInvalidRunLeavesTheDiagramBound) {
  const std::string dir = TempDir();
  // w's width: 2 (compiled), 3 (a new structure), then 2 again; [1, 2, 3, 4] is a width the
  // Scope accepts too. k = 0 makes nothing invalid; a text value for the gain does.
  const SweepFile sweep =
      WriteSweep(dir, "  w.value: [[1, 1], [1, 2, 3], [5, 5]]\n  gain.gain: [2, \"x y\", 3]\n");
  SweepWorker worker;
  std::vector<long> runs;
  for (long i = 0; i < sweep.total_runs(); ++i) runs.push_back(i);
  ExpectSameRows(sweep, runs, &worker);
  SweepRunner runner(sweep);
  runner.Validate();
  const RunResult bad = runner.Run(1, nullptr, &worker);
  EXPECT_EQ(bad.status, RunStatus::kInvalid);
  EXPECT_GE(worker.diagram->compiles(), 3);  // the first, the width 3, the width 2 again
  EXPECT_GT(worker.diagram->rebinds(), 0);
}

}  // namespace
}  // namespace wiresim
