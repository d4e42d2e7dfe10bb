// Memory over many runs: a worker re-binding its diagram run after run (engine/rebind.h) holds
// no more memory at run 2000 than at run 100, measured as the growth of the process's peak
// resident set (getrusage), not as time; and the output holds only the rows that wait for an
// earlier run, not every row of the sweep.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <fstream>

#include "engine/sweep_output.h"
#include "engine/sweep_runner.h"
#include "test_util.h"
#include "tests/sweep_rows.h"

namespace wiresim {
namespace {

long PeakResidentKb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

TEST(SweepMemory, PeakResidentSetDoesNotGrowFromRun100ToRun2000) {
#if defined(WIRESIM_TEST_UNDER_ASAN) || defined(WIRESIM_TEST_UNDER_TSAN)
  GTEST_SKIP() << "a sanitizer's quarantine keeps freed memory resident: no bound holds";
#endif
  const std::string dir = testing::TempDir();
  // A drawn gain, a kept nothing; every run re-binds the TransferFcn and records 101 rows.
  std::ofstream(dir + "/lag.yaml") << R"(wiresim: 1
parameters: {k: 1}
simulation: {stop_time: 1}
blocks:
  u: {type: Step, time: 0, before: 0, after: 1}
  g: {type: TransferFcn, num: [k], den: [0.5, 1]}
  scope: {type: Scope, inputs: [y]}
connections:
  - u -> g
  - g -> scope.y
)";
  std::ofstream(dir + "/s.yaml") << "wiresim_sweep: 1\ndiagram: lag.yaml\nrandom:\n  runs: 2000\n"
                                    "  draw: {k: {uniform: [1, 2]}}\nmetrics:\n"
                                    "  y_end: final(scope.y)\n  iae: integral_abs(scope.y)\n";
  const SweepFile sweep = LoadSweepFile(dir + "/s.yaml");
  SweepRunner runner(sweep);
  runner.Validate();
  SweepWorker worker;
  long at_100 = 0;
  for (long i = 0; i < sweep.total_runs(); ++i) {
    const RunResult r = runner.Run(i, nullptr, &worker);
    ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
    if (i == 99) at_100 = PeakResidentKb();
  }
  EXPECT_EQ(worker.diagram->rebinds(), sweep.total_runs() - 1);
  // 1,900 runs: a leak of 300 bytes a run would pass 512 kB.
  EXPECT_LT(PeakResidentKb() - at_100, 512) << "kB of growth over 1,900 runs";
}

using testing::DoneRun;

TEST(SweepMemory, OutputHoldsOnlyTheRowsWaitingForAnEarlierRun) {
  const std::string dir = testing::TempDir();
  std::ofstream(dir + "/lag.yaml") << "wiresim: 1\nblocks: {}\n";
  std::ofstream(dir + "/s.yaml") << "wiresim_sweep: 1\n";
  const SweepFile sweep = ParseSweepText(
      "wiresim_sweep: 1\ndiagram: lag.yaml\nrandom: {runs: 1000}\nmetrics: {x: final(s.x)}\n",
      dir + "/s.yaml");
  SweepOutput output(sweep, dir + "/out", [](long) { return true; });
  output.Begin();
  WriteInputDigests(dir + "/out", sweep.path, {});
  std::string expected = SummaryHeader(sweep);
  // Runs finish in pairs out of order, as two workers finish them: 1, 0, 3, 2, ...
  for (long i = 0; i < sweep.total_runs(); i += 2) {
    output.Add(DoneRun(i + 1, 0.5 * static_cast<double>(i + 1)));
    EXPECT_EQ(output.pending_rows(), 1u) << "run " << i + 1 << " waits for run " << i;
    EXPECT_TRUE(output.Done(i + 1));
    EXPECT_FALSE(output.Done(i));
    output.Add(DoneRun(i, 0.5 * static_cast<double>(i)));
    ASSERT_EQ(output.pending_rows(), 0u) << "rows kept after they were written, run " << i;
    EXPECT_TRUE(output.Done(i));
  }
  for (long i = 0; i < sweep.total_runs(); ++i)
    expected += SummaryRow(sweep, DoneRun(i, 0.5 * static_cast<double>(i)));
  EXPECT_EQ(output.done_count(), sweep.total_runs());
  output.Finish();
  EXPECT_EQ(testing::ReadAll(dir + "/out/summary.csv"), expected);

  // --resume of the complete summary: the rows loaded are written again, then dropped.
  SweepOutput resumed(sweep, dir + "/out", [](long) { return true; });
  resumed.LoadExisting();
  EXPECT_EQ(resumed.done_count(), sweep.total_runs());
  resumed.Begin();
  EXPECT_EQ(resumed.pending_rows(), 0u);
  EXPECT_TRUE(resumed.Done(sweep.total_runs() - 1));
  resumed.Finish();
  EXPECT_EQ(testing::ReadAll(dir + "/out/summary.csv"), expected);
}

}  // namespace
}  // namespace wiresim
