// `wiresim sweep-merge`: shards run apart (--shard I/N, each into its own directory) merge into
// the summary.csv and messages.csv that one process writes, byte for byte; incomplete, mixed
// or changed shards are refused with a located error and nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;

using testing::RunCli;
using testing::TempDir;

const std::string kLag = testing::LagDiagram(1);

// 8 runs: tau 0 makes the diagram invalid (a message), keep: all writes runs/<i>/.
constexpr const char* kSweep = R"(wiresim_sweep: 1
diagram: lag.yaml
grid:
  tau: [0.5, 0, 1, 2]
random:
  runs: 2
  seed: 3
  draw:
    k: {uniform: [1, 2]}
metrics:
  y_end: final(scope.y)
keep: all
)";

std::string MergeDir() {
  const std::string dir = TempDir();
  std::ofstream(dir + "/lag.yaml") << kLag;
  std::ofstream(dir + "/s.yaml") << kSweep;
  return dir;
}

TEST(SweepMerge, ThreeShardsMergeIntoTheSingleProcessOutputByteForByte) {
  const std::string dir = MergeDir();
  ASSERT_EQ(RunCli("sweep s.yaml -q -o single --jobs 1", dir).exit_status, 0);
  for (int i = 0; i < 3; ++i)
    ASSERT_EQ(RunCli("sweep s.yaml -q --jobs 2 -o shard" + std::to_string(i) + " --shard " +
                         std::to_string(i) + "/3",
                     dir)
                  .exit_status,
              0);
  // Shards named in any order.
  auto r = RunCli("sweep-merge s.yaml shard2 shard0 shard1 -o merged", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.err.find("8 runs from 3 shards"), std::string::npos) << r.err;
  const std::string single = ReadAll(dir + "/single/summary.csv");
  EXPECT_EQ(std::count(single.begin(), single.end(), '\n'), 9);
  EXPECT_EQ(ReadAll(dir + "/merged/summary.csv"), single);
  const std::string messages = ReadAll(dir + "/single/messages.csv");
  EXPECT_NE(messages.find("\n2,invalid,"), std::string::npos) << messages;
  EXPECT_EQ(ReadAll(dir + "/merged/messages.csv"), messages);
  EXPECT_EQ(ReadAll(dir + "/merged/runs/7/scope.csv"), ReadAll(dir + "/single/runs/7/scope.csv"));
  // The merged directory is a whole sweep's: --resume finds nothing to do and keeps it.
  r = RunCli("sweep s.yaml -o merged --resume", dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.err.find("0 runs carried out"), std::string::npos) << r.err;
  EXPECT_EQ(ReadAll(dir + "/merged/summary.csv"), single);
}

TEST(SweepMerge, MissingDuplicatedOrChangedShardsAreRefusedAndNothingIsWritten) {
  const std::string dir = MergeDir();
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(RunCli("sweep s.yaml -q -o shard" + std::to_string(i) + " --shard " +
                         std::to_string(i) + "/2",
                     dir)
                  .exit_status,
              0);
  auto r = RunCli("sweep-merge s.yaml shard0 -o merged", dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("s.yaml: error: sweep-merge: 4 runs missing: 1, 3, 5, 7"), std::string::npos)
      << r.err;
  r = RunCli("sweep-merge s.yaml shard0 shard1 shard0 -o merged", dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("shard0/summary.csv:2:1: error: sweep-merge: run 0 is also in 'shard0'"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/merged"));
  // A diagram changed after the shards ran: their digests no longer match.
  std::ofstream(dir + "/lag.yaml", std::ios::app) << "# changed\n";
  r = RunCli("sweep-merge s.yaml shard0 shard1 -o merged", dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("SHA-256 differs"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/merged"));
}

}  // namespace
}  // namespace wiresim
