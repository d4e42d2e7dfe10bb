// Compiling and running diagrams on several threads at once, from a cold start: the first
// compile of the process happens on 8 threads together. Built as its own small binary
// (wiresim_thread_tests) so that tools/test.sh can build it alone with ThreadSanitizer
// (-DWIRESIM_TSAN=ON) and run it in seconds; any data race TSan sees fails the run.
//
// Each thread compiles, simulates and records a paper diagram into its own directory; every
// thread's CSVs must be byte-identical to the others' (one process, one input: one answer).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "engine/compiler.h"
#include "engine/simulator.h"
#include "tests/threads/csv_files.h"

namespace wiresim {
namespace {

const int kThreads = std::getenv("WIRESIM_THREADS") ? std::atoi(std::getenv("WIRESIM_THREADS")) : 8;

using thread_testing::Csvs;

struct ThreadResult {
  std::string error;
  long steps = 0;
};

// Compiles and runs `diagram` (shortened to `stop_time`) into `dir`.
ThreadResult CompileAndRun(const std::string& diagram, double stop_time,
                           const std::filesystem::path& dir) {
  ThreadResult result;
  try {
    CompileOptions options;
    options.sets = {"x_step=1"};
    auto cd = CompileDiagramFile(diagram, options);
    cd->mutable_settings().stop_time = stop_time;
    RunOptions run;
    run.output_dir = dir.string();
    Simulator sim(*cd, run);
    result.steps = sim.Run().steps;
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  return result;
}

TEST(CompileThreads, EightThreadsCompileAndRunFromAColdStart) {
  const std::string diagram = std::string(WIRESIM_SOURCE_DIR) + "/diagrams/fig5_nominal.yaml";
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() / ("wiresim_threads_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  std::vector<ThreadResult> results(kThreads);
  std::vector<std::thread> threads;
  // 1 s of the 10 s figure: the same code paths, a fraction of the time under TSan.
  for (int k = 0; k < kThreads; ++k)
    threads.emplace_back(
        [&, k] { results[k] = CompileAndRun(diagram, 1.0, root / std::to_string(k)); });
  for (std::thread& t : threads) t.join();

  const auto reference = Csvs(root / "0");
  ASSERT_FALSE(reference.empty()) << results[0].error;
  for (int k = 0; k < kThreads; ++k) {
    ASSERT_EQ(results[k].error, "") << "thread " << k;
    EXPECT_GT(results[k].steps, 0) << "thread " << k;
    EXPECT_EQ(results[k].steps, results[0].steps) << "thread " << k;
    EXPECT_TRUE(Csvs(root / std::to_string(k)) == reference)
        << "thread " << k << " wrote different CSVs";
  }
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace wiresim
