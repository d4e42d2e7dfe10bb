// tools/sweeps/plot_fall_probability.sh: the noise Monte Carlo's fall probability per
// amplitude, counted from the `noise` and `status` columns of two summaries (columns found by
// name, amplitudes in the summary's order), as a table and a PNG.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "test_util.h"

namespace wiresim {
namespace {

TEST(SweepFallProbability, CountsTheStoppedRunsOfEachAmplitude) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  const std::string dir = testing::TempDir();
  // The columns of noise_pid.yaml's summary; a failed run is not a fall.
  const std::string header = "run,noise,seed_x,seed_theta,status,end_time,steps,theta_peak\n";
  testing::Write(dir, "pid.csv",
                 header +
                     "0,0.05,1,2,ok,20,9,0.1\n1,0.05,3,4,ok,20,9,0.1\n"
                     "2,0.1,5,6,stopped,3,9,1.57\n3,0.1,7,8,failed,2,9,0.5\n");
  testing::Write(dir, "smc.csv",
                 header +
                     "0,0.05,1,2,stopped,1,9,1.57\n1,0.05,3,4,ok,20,9,0.1\n"
                     "2,0.1,5,6,stopped,1,9,1.57\n3,0.1,7,8,stopped,2,9,1.57\n");
  const std::string png = dir + "/fall.png", out = dir + "/table.md";
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a long operator+ chain.
  std::string cmd = "'";
  for (const std::string& part : {testing::SourceDir() + "/tools/sweeps/plot_fall_probability.sh",
                                  dir + "/pid.csv", dir + "/smc.csv", png})
    cmd += part + "' '";
  cmd.resize(cmd.size() - 2);
  cmd += ">'" + out + "' 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(testing::ReadAll(out),
            "| a | 0.05 | 0.10 |\n|---|---|---|\n| PID-LQR | 0/2 | 1/2 |\n| SMC | 1/2 | 2/2 |\n");
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

}  // namespace
}  // namespace wiresim
