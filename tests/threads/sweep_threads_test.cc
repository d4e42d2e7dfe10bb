// A sweep on 8 worker threads (tools/test.sh runs this binary under ThreadSanitizer): every
// thread compiles its diagram once and re-binds it per run (engine/rebind.h), sharing the parsed
// files, the sweep and the block registry. The summary rows must equal those of one thread
// compiling every run anew, byte for byte.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "engine/sweep_executor.h"

namespace wiresim {
namespace {

const int kJobs = std::getenv("WIRESIM_THREADS") ? std::atoi(std::getenv("WIRESIM_THREADS")) : 8;

// The rows of every run, by run, as the summary would hold them.
std::map<long, std::string> Rows(const SweepFile& sweep, int jobs, bool rebind) {
  SweepRunner runner(sweep);
  runner.Validate();
  std::vector<long> runs;
  for (long i = 0; i < sweep.total_runs(); ++i) runs.push_back(i);
  ExecuteOptions options;
  options.jobs = jobs;
  options.rebind = rebind;
  std::map<long, std::string> rows;
  EXPECT_TRUE(ExecuteRuns(runner, runs, options, [&](RunResult r) {
    rows[r.run] = SummaryRow(sweep, r) + MessageRow(r);
  }));
  return rows;
}

TEST(SweepThreads, EightThreadsReBindingGiveTheRowsOfOneThreadCompilingEveryRun) {
  // The noise study (a subsystem, noise seeds drawn per run), 1 s of its 20, 3 draws a point:
  // 30 runs.
  const std::string path = std::string(WIRESIM_SOURCE_DIR) + "/diagrams/sweeps/noise_pid.yaml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string shortened =
      std::regex_replace(text.str(), std::regex("stop_time: 20"), "stop_time: 1");
  shortened = std::regex_replace(shortened, std::regex("runs: 100"), "runs: 3");
  const SweepFile sweep = ParseSweepText(shortened, path);
  ASSERT_EQ(sweep.total_runs(), 30);
  const std::map<long, std::string> one = Rows(sweep, 1, false);
  const std::map<long, std::string> many = Rows(sweep, kJobs, true);
  ASSERT_EQ(one.size(), 30u);
  EXPECT_EQ(many, one);
}

}  // namespace
}  // namespace wiresim
