// Engine overhead: closed loops run through the engine against the same loops written by hand
// on CVODE (bench/hand_loops.cc), with identical CVODE settings (BDF, dense linear solver,
// rel_tol 1e-6, abs_tol 1e-8, the step bounded by (stop - start)/50 as the engine's default
// max_step auto bounds it, one-step mode to the stop time, the state interpolated at every
// point of a 0.01 s output grid and the loop's output computed there). The bench prints both
// sides' steps and right-hand-side evaluations, which must agree.
//
//   pid4       a 4-state linear plant under one PID, 10 s
//   twbmr_pid  the TWBMR under the two PIDs of bench/twbmr_pid_loop.yaml, 5 s
//
//   build/engine_overhead_bench [--pairs=N] [--case=NAME] [--side=both|hand|engine]
//
// The two sides are timed alternately, hand then engine, N pairs (default 21), each a batch of
// runs lasting about 20 ms of this thread's CPU time; the overhead is the median of the pairs'
// ratios engine / hand, so that drift of the machine between pairs cancels. --side=hand or
// engine times one side only (bench/compare_stock.sh runs them in alternating processes, one on
// Debian's stock CVODE). Any --benchmark_* argument runs Google Benchmark's own loop instead.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench/hand_loops.h"
#include "engine/compiler.h"
#include "engine/simulator.h"

namespace {

const char kPid4Diagram[] = R"(wiresim: 1
simulation: {stop_time: 10, output_interval: 0.01, rel_tol: 1e-6, abs_tol: 1e-8}
blocks:
  ref: {type: Constant, value: 1}
  err: {type: Sum, signs: "+-"}
  pid: {type: PID, P: 2, I: 1, D: 0.5, N: 100}
  plant:
    type: StateSpace
    A: [[0, 1, 0, 0], [-2, -0.5, 1, 0], [0, 0, 0, 1], [1, 0, -1, -0.3]]
    B: [[0], [1], [0], [0]]
    C: [[0, 0, 1, 0]]
    D: [[0]]
  sink: {type: Terminator}
connections:
  - ref -> err.in1
  - plant -> err.in2, sink
  - err -> pid
  - pid -> plant
)";

std::unique_ptr<wiresim::CompiledDiagram> CompileText(const std::string& text) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "wiresim_bench_pid4.yaml").string();
  std::ofstream(path) << text;
  auto cd = wiresim::CompileDiagramFile(path);
  std::filesystem::remove(path);
  return cd;
}

struct Case {
  std::string name;
  std::function<std::unique_ptr<wiresim::CompiledDiagram>()> compile;
  std::function<wiresim::bench::HandRun()> hand;
};

std::vector<Case> Cases() {
  return {
      {"pid4", [] { return CompileText(kPid4Diagram); },
       [] { return wiresim::bench::RunPid4ByHand(); }},
      {"twbmr_pid",
       [] { return wiresim::CompileDiagramFile(WIRESIM_SOURCE_DIR "/bench/twbmr_pid_loop.yaml"); },
       [] { return wiresim::bench::RunTwbmrPidByHand(); }},
  };
}

wiresim::SimulationStats RunEngine(wiresim::CompiledDiagram& cd) {
  wiresim::RunOptions options;
  options.record = false;
  wiresim::Simulator sim(cd, options);
  return sim.Run();
}

// This thread's CPU time: other processes on the machine do not count, only their cache effects.
double ThreadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Seconds per call of f, over a batch of `count` calls.
double PerCall(int count, const std::function<void()>& f) {
  const double t0 = ThreadSeconds();
  for (int i = 0; i < count; ++i) f();
  return (ThreadSeconds() - t0) / count;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void RunInterleaved(const Case& c, int pairs, const std::string& side) {
  auto cd = c.compile();
  const wiresim::bench::HandRun hand = c.hand();
  const wiresim::SimulationStats engine = RunEngine(*cd);
  auto run_hand = [&] { benchmark::DoNotOptimize(c.hand().checksum); };
  auto run_engine = [&] { benchmark::DoNotOptimize(RunEngine(*cd).steps); };
  // Batches of about 20 ms, sized on the faster side.
  const double one = PerCall(3, side == "engine" ? std::function<void()>(run_engine) : run_hand);
  const int batch = std::max(1, static_cast<int>(0.02 / std::max(one, 1e-7)));
  std::vector<double> th, te, ratio;
  for (int p = 0; p < pairs; ++p) {
    if (side != "engine") th.push_back(PerCall(batch, run_hand));
    if (side != "hand") te.push_back(PerCall(batch, run_engine));
    if (side == "both") ratio.push_back(te.back() / th.back());
  }
  std::printf("%-10s", c.name.c_str());
  if (side != "engine")
    std::printf("  hand %8.1f us (%ld steps, %ld rhs)", 1e6 * Median(th), hand.steps,
                hand.rhs_evaluations);
  if (side != "hand")
    std::printf("  engine %8.1f us (%ld steps, %ld rhs)", 1e6 * Median(te), engine.steps,
                engine.rhs_evaluations);
  if (side == "both") {
    std::printf("  engine/hand median %.3f (min %.3f, max %.3f; %d pairs of %d runs)",
                Median(ratio), *std::min_element(ratio.begin(), ratio.end()),
                *std::max_element(ratio.begin(), ratio.end()), pairs, batch);
  }
  std::printf("\n");
}

// ---- Google Benchmark's loop (one side after the other) ----
void BM_HandWritten(benchmark::State& state, const Case& c) {
  for (auto _ : state) benchmark::DoNotOptimize(c.hand().checksum);
}

void BM_Engine(benchmark::State& state, const Case& c) {
  auto cd = c.compile();
  for (auto _ : state) benchmark::DoNotOptimize(RunEngine(*cd).steps);
}

int RunGoogleBenchmark(int argc, char** argv) {
  static const std::vector<Case> cases = Cases();
  for (const Case& c : cases) {
    benchmark::RegisterBenchmark(("BM_HandWritten/" + c.name).c_str(), BM_HandWritten, c)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_Engine/" + c.name).c_str(), BM_Engine, c)
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int pairs = 21;
  std::string only, side = "both";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--benchmark", 0) == 0) return RunGoogleBenchmark(argc, argv);
    if (a.rfind("--pairs=", 0) == 0) {
      pairs = std::max(1, std::atoi(a.c_str() + 8));
    } else if (a.rfind("--case=", 0) == 0) {
      only = a.substr(7);
    } else if (a.rfind("--side=", 0) == 0 &&
               (a == "--side=both" || a == "--side=hand" || a == "--side=engine")) {
      side = a.substr(7);
    } else {
      std::fprintf(stderr,
                   "usage: %s [--pairs=N] [--case=pid4|twbmr_pid] [--side=both|hand|engine]\n"
                   "       %s --benchmark_... (Google Benchmark)\n",
                   argv[0], argv[0]);
      return 2;
    }
  }
  for (const Case& c : Cases())
    if (only.empty() || only == c.name) RunInterleaved(c, pairs, side);
  return 0;
}
