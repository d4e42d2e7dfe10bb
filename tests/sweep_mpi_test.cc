// `mpirun -n 2 wiresim sweep`: rank 0 hands out runs to itself and rank 1 and writes the
// output; the summary and messages are byte for byte those of `--jobs 1`. Skipped when CMake
// found no MPI at build time (the wiresim binary then has no MPI either).
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;

using testing::RunCli;
using testing::TempDir;

const std::string kLag = testing::LagDiagram(2);

// 40 runs; tau 0 is invalid (messages); keep: failed keeps none, keep: all would too.
constexpr const char* kSweep = R"(wiresim_sweep: 1
diagram: lag.yaml
grid:
  tau: [0.5, 0, 1, 2]
random:
  runs: 10
  seed: 11
  draw:
    k: {normal: [1, 0.2]}
metrics:
  y_end: final(scope.y)
  half: crossing_time(scope.y, 0.5)
)";

TEST(SweepMpi, TwoRanksWriteTheSummaryOfOneJob) {
#ifndef WIRESIM_MPIEXEC
  GTEST_SKIP() << "MPI was not found at build time: wiresim has no mpirun support";
#else
  const std::string dir = TempDir();
  std::ofstream(dir + "/lag.yaml") << kLag;
  std::ofstream(dir + "/s.yaml") << kSweep;
  ASSERT_EQ(RunCli("sweep s.yaml -q -o one --jobs 1", dir).exit_status, 0);
  const std::string root = ::getuid() == 0 ? " --allow-run-as-root" : "";
  const std::string cmd = "cd '" + dir + "' && '" + WIRESIM_MPIEXEC + "' -n 2 --oversubscribe" +
                          root + " '" + WIRESIM_BINARY + "' sweep s.yaml -q -o mpi > mpi.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << ReadAll(dir + "/mpi.log");
  const std::string one = ReadAll(dir + "/one/summary.csv");
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 41);
  EXPECT_EQ(ReadAll(dir + "/mpi/summary.csv"), one);
  EXPECT_EQ(ReadAll(dir + "/mpi/messages.csv"), ReadAll(dir + "/one/messages.csv"));
#endif
}

}  // namespace
}  // namespace wiresim
