// Scaling with the size of the model: compile time and memory per block, and the cost of one
// evaluation per block, for a Sine through a chain of N Gain blocks into a Scope (the diagram of
// bench/chain_diagram.py gain N).
//
//   build/scale_bench [N ...]     default: 100 1000 10000 100000
//
// Compile: CompileDiagramFile of the written file (YAML loading, flattening, widths, sorting),
// this thread's CPU time, and the heap it holds afterwards (mallinfo2) per block. Evaluation:
// Evaluator::CalcOutputs (every block's output) repeated for about 0.2 s of CPU, in ns per
// block per evaluation.
#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/compiler.h"
#include "engine/evaluator.h"

namespace {

double ThreadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string GainChain(int n) {
  std::string s = "wiresim: 1\nblocks:\n  src: {type: Sine, frequency: 1}\n";
  for (int i = 0; i < n; ++i) s += "  b" + std::to_string(i) + ": {type: Gain, gain: 1}\n";
  s += "  scope: {type: Scope, inputs: 1}\nconnections:\n  - src -> b0\n";
  for (int i = 0; i + 1 < n; ++i)
    s += "  - b" + std::to_string(i) + " -> b" + std::to_string(i + 1) + "\n";
  s += "  - b" + std::to_string(n - 1) + " -> scope.in1\n";
  return s;
}

void Measure(int n) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("wiresim_scale_" + std::to_string(n) + ".yaml"))
          .string();
  std::ofstream(path) << GainChain(n);
  const size_t heap_before = mallinfo2().uordblks;
  const double t0 = ThreadSeconds();
  auto cd = wiresim::CompileDiagramFile(path);
  const double compile = ThreadSeconds() - t0;
  const size_t heap_after = mallinfo2().uordblks;
  std::filesystem::remove(path);

  wiresim::Evaluator ev(*cd);
  std::vector<double> x(std::max(cd->num_states, 1), 0.0);
  ev.Start(0, x);
  long evaluations = 0;
  const double e0 = ThreadSeconds();
  double elapsed = 0;
  while (elapsed < 0.2) {
    for (int k = 0; k < std::max(1, 100000 / n); ++k, ++evaluations) {
      ev.run().time = 1e-3 * static_cast<double>(evaluations);
      ev.CalcOutputs();
    }
    elapsed = ThreadSeconds() - e0;
  }
  const double blocks = static_cast<double>(cd->flat.blocks.size());
  std::printf(
      "%7d blocks  compile %8.3f s  %6.2f us/block  heap %7.0f B/block  "
      "evaluation %6.2f ns/block\n",
      n, compile, 1e6 * compile / blocks, static_cast<double>(heap_after - heap_before) / blocks,
      1e9 * elapsed / (static_cast<double>(evaluations) * blocks));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {100, 1000, 10000, 100000};
  for (int n : sizes) {
    if (n < 1) {
      std::fprintf(stderr, "usage: %s [N ...]  (N >= 1 blocks)\n", argv[0]);
      return 2;
    }
    Measure(n);
  }
  return 0;
}
