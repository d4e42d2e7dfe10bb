// Memory over many runs: a worker re-binding its diagram run after run (engine/rebind.h) holds
// no more memory at run 2000 than at run 100. Measured as the growth of the process's peak
// resident set (getrusage), not as time.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <fstream>

#include "engine/sweep_runner.h"
#include "test_util.h"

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

}  // namespace
}  // namespace wiresim
