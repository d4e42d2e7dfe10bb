// The cost of one run inside a sweep, against the loop written by hand on CVODE.
//
// The sweep side is what a worker thread of `wiresim sweep` does per run (SweepRunner::Run on
// a SweepWorker): re-bind the run's value into the worker's compiled diagram (engine/rebind.h),
// simulate bench/twbmr_pid_loop.yaml with its Scope captured in memory, compute two metrics
// (final x, peak |theta|), make the summary row. Consecutive runs take the same number written
// two ways (-0.1 and -0.10 for D_x.I; 1.13 and 1.130 for robot.Mp), so every run re-binds a
// block (a PID, or the plant) and integrates exactly the hand-written loop
// (bench/hand_loops.cc: the same equations, CVODE settings and output grid).
//
//   build/sweep_run_bench [--pairs=N]
//
// Per case, the two sides are timed alternately, hand then sweep, N pairs (default 21), each a
// batch of runs lasting about 20 ms of this thread's CPU time; the ratio is the median of the
// pairs' ratios sweep / hand. Timed the same way, for reference: the engine alone (the same
// compiled diagram simulated again, no capture, no metrics: engine_overhead_bench's twbmr_pid)
// and the compile-every-run path (`wiresim sweep --recompile`).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "bench/hand_loops.h"
#include "engine/simulator.h"
#include "engine/sweep_runner.h"

namespace {

using wiresim::SweepRunner;

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Seconds per call of `f` over `count` calls.
double SecondsPerCall(int count, const std::function<void()>& f) {
  const double start = CpuSeconds();
  for (int i = 0; i < count; ++i) f();
  return (CpuSeconds() - start) / count;
}

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

wiresim::SweepFile MakeSweep(const std::string& name, const std::string& values) {
  const std::string text = "wiresim_sweep: 1\ndiagram: twbmr_pid_loop.yaml\ngrid:\n  " + name +
                           ": " + values +
                           "\nmetrics:\n  x_end: final(scope.x)\n  theta_peak: "
                           "max_abs(scope.theta)\n";
  return wiresim::ParseSweepText(text, WIRESIM_SOURCE_DIR "/bench/sweep_run_bench.yaml");
}

// Per side: the median time of a run and the median of the pairs' ratios to the hand loop.
struct Side {
  std::string name;
  std::function<void()> run;
  std::vector<double> times, ratios;
};

void Measure(const SweepRunner& runner, int pairs, const char* label) {
  wiresim::SweepWorker worker;
  auto engine_cd = wiresim::CompileDiagramFile(WIRESIM_SOURCE_DIR "/bench/twbmr_pid_loop.yaml");
  long next = 0, checksum = 0;
  auto hand = [&] { checksum += wiresim::bench::RunTwbmrPidByHand().steps; };
  auto sweep = [&] {
    const wiresim::RunResult r = runner.Run(next++ % 2, nullptr, &worker);
    checksum += static_cast<long>(wiresim::SummaryRow(runner.sweep(), r).size());
  };
  auto compiled = [&] {
    const wiresim::RunResult r = runner.Run(next++ % 2);
    checksum += static_cast<long>(wiresim::SummaryRow(runner.sweep(), r).size());
  };
  auto engine = [&] {
    wiresim::RunOptions options;
    options.record = false;
    checksum += wiresim::Simulator(*engine_cd, options).Run().steps;
  };
  std::vector<Side> sides = {{"sweep run", sweep, {}, {}},
                             {"engine alone", engine, {}, {}},
                             {"compiling every run", compiled, {}, {}}};
  const int batch = std::max(1, static_cast<int>(0.02 / SecondsPerCall(5, hand)));
  std::vector<double> th;
  for (int p = 0; p < pairs; ++p) {
    th.push_back(SecondsPerCall(batch, hand));
    for (Side& s : sides) {
      s.times.push_back(SecondsPerCall(batch, s.run));
      s.ratios.push_back(s.times.back() / th.back());
    }
  }
  if (checksum == 42) std::printf(" ");  // keeps the work alive
  std::printf("%s (%d pairs of %d runs): hand %.1f us", label, pairs, batch, 1e6 * MedianOf(th));
  for (const Side& s : sides)
    std::printf("; %s %.1f us, %.3f x hand", s.name.c_str(), 1e6 * MedianOf(s.times),
                MedianOf(s.ratios));
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  int pairs = 21;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--pairs=", 0) != 0) {
      std::fprintf(stderr, "usage: %s [--pairs=N]\n", argv[0]);
      return 2;
    }
    pairs = std::max(1, std::atoi(a.c_str() + 8));
  }
  const struct {
    const char* label;
    const char* name;
    const char* values;
  } cases[] = {{"rebind_pid", "D_x.I", "[-0.1, -0.10]"},
               {"rebind_plant", "robot.Mp", "[1.13, 1.130]"}};
  for (const auto& c : cases) {
    const wiresim::SweepFile sweep = MakeSweep(c.name, c.values);
    SweepRunner runner(sweep);
    runner.Validate();
    Measure(runner, pairs, c.label);
  }
  return 0;
}
