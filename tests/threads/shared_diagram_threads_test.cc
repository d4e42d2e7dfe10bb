// One compiled diagram, run from 8 threads at once: the diagram is immutable during a run and
// each run keeps what it changes in its own Evaluator (the blocks' run data), so the runs share
// nothing they write. Every thread's CSVs must be byte-identical to a single run's, made before
// the threads start; under ThreadSanitizer (tools/test.sh) any write to shared state is a
// reported race.
//
// The diagrams keep run state in every block kind that has any: modes and zero crossings,
// discrete states, delay histories, noise generators, Fcn evaluators, edge counters, a
// FromFile row, a Backlash's extreme tracker, a SlidingMode's sign (the paper's noisy SMC).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "engine/compiler.h"
#include "engine/simulator.h"
#include "tests/threads/csv_files.h"

namespace wiresim {
namespace {

const int kThreads = std::getenv("WIRESIM_THREADS") ? std::atoi(std::getenv("WIRESIM_THREADS")) : 8;

// Every block type with run state, wired so that each one's state shows in a Scope.
const char kEveryRunState[] = R"(wiresim: 1
simulation: {stop_time: 1.5, output_interval: 0.01}
blocks:
  sine:     {type: Sine, frequency: 3}
  square:   {type: SignalGenerator, waveform: square, frequency: 5}
  saw:      {type: SignalGenerator, waveform: sawtooth, frequency: 4}
  pulse:    {type: PulseGenerator, period: 0.7, duty: 0.3}
  step:     {type: Step, time: 0.5}
  ramp:     {type: Ramp, slope: 0.5, start: 1}
  uniform:  {type: UniformNoise, seed: 7, sample_time: 0.05}
  gauss:    {type: GaussianNoise, seed: 3, sample_time: 0.1}
  white:    {type: BandLimitedWhiteNoise, seed: 5, sample_time: 0.1}
  mix:      {type: Sum, signs: "+++"}
  delay:    {type: TransportDelay, delay: 0.3}
  fcn:      {type: Fcn, expr: "u1*cos(t) + 0.5*u2", inputs: 2}
  sat:      {type: Saturation, upper: 0.8, lower: -0.6}
  sgn:      {type: Sign}
  abs:      {type: Abs}
  relay:    {type: Relay, on_point: 0.3, off_point: -0.3}
  deadzone: {type: DeadZone}
  quant:    {type: Quantizer, interval: 0.25}
  limiter:  {type: RateLimiter, rising: 1, falling: -1, time_constant: 0.05}
  backlash: {type: Backlash, deadband: 0.4}
  max:      {type: MinMax, function: max, inputs: 2}
  switch:   {type: Switch, threshold: 0.2}
  less:     {type: RelationalOperator, operator: "<"}
  zoh:      {type: ZeroOrderHold, sample_time: 0.1}
  unit:     {type: UnitDelay, sample_time: 0.1}
  memory:   {type: Memory}
  dint:     {type: DiscreteIntegrator, sample_time: 0.05, upper: 1, lower: -1}
  dpid:     {type: DiscretePID, P: 1, I: 2, D: 0.1, sample_time: 0.05, upper: 2, lower: -2}
  dtf:      {type: DiscreteTransferFcn, num: [0.5], den: [1, -0.5], sample_time: 0.1}
  error:    {type: Sum, signs: "+-"}
  pid:      {type: PID, P: 2, I: 1, D: 0.1, upper: 1.5, lower: -1.5}
  plant:    {type: TransferFcn, num: [1], den: [1, 1]}
  integ:    {type: Integrator, upper: 0.5, lower: -0.5, reset: rising}
  smc:      {type: SlidingMode, gain: 0.5}
  scope:    {type: Scope, inputs: 26}
connections:
  - sine -> mix.in1, sgn, relay, quant, backlash, max.in1, switch.in1, less.in1, integ.in, smc.s
  - uniform -> mix.in2, dtf
  - pulse -> mix.in3, integ.reset
  - mix -> delay
  - delay -> fcn.in1, abs
  - saw -> fcn.in2, max.in2, switch.in2, less.in2
  - fcn -> sat, deadzone, zoh
  - square -> limiter
  - ramp -> switch.in3
  - zoh -> unit
  - sat -> memory
  - sgn -> dint
  - step -> error.in1, smc.ueq
  - plant -> error.in2
  - error -> pid, dpid
  - pid -> plant
  - delay -> scope.in1
  - fcn -> scope.in2
  - sat -> scope.in3
  - sgn -> scope.in4
  - abs -> scope.in5
  - relay -> scope.in6
  - deadzone -> scope.in7
  - quant -> scope.in8
  - limiter -> scope.in9
  - backlash -> scope.in10
  - max -> scope.in11
  - switch -> scope.in12
  - less -> scope.in13
  - unit -> scope.in14
  - memory -> scope.in15
  - dint -> scope.in16
  - dpid -> scope.in17
  - dtf -> scope.in18
  - plant -> scope.in19
  - integ -> scope.in20
  - smc -> scope.in21
  - gauss -> scope.in22
  - white -> scope.in23
  - pulse -> scope.in24
  - square -> scope.in25
  - ramp -> scope.in26
)";

using thread_testing::Csvs;

struct RunResult {
  std::string error;
  long steps = 0;
};

// One run of the shared `cd` into `dir`: its own Simulator, so its own Evaluator and run data.
RunResult RunInto(const CompiledDiagram& cd, const std::filesystem::path& dir) {
  RunResult result;
  try {
    RunOptions run;
    run.output_dir = dir.string();
    Simulator sim(cd, run);
    result.steps = sim.Run().steps;
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  return result;
}

// Runs `cd` once alone, then from kThreads threads at once; every run's CSVs must equal the
// first's.
void ExpectThreadsMatchASingleRun(const CompiledDiagram& cd, const std::filesystem::path& root) {
  std::filesystem::remove_all(root);
  const RunResult single = RunInto(cd, root / "single");
  ASSERT_EQ(single.error, "");
  const auto reference = Csvs(root / "single");
  ASSERT_FALSE(reference.empty());
  std::vector<RunResult> results(kThreads);
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k)
    threads.emplace_back([&, k] { results[k] = RunInto(cd, root / std::to_string(k)); });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < kThreads; ++k) {
    ASSERT_EQ(results[k].error, "") << "thread " << k;
    EXPECT_EQ(results[k].steps, single.steps) << "thread " << k;
    EXPECT_TRUE(Csvs(root / std::to_string(k)) == reference)
        << "thread " << k << " wrote other CSVs than the single run";
  }
  std::filesystem::remove_all(root);
}

std::filesystem::path Scratch(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("wiresim_shared_" + name + "_" + std::to_string(::getpid()));
}

TEST(SharedDiagramThreads, EveryBlockWithRunStateFromEightThreads) {
  const std::filesystem::path root = Scratch("every");
  std::filesystem::create_directories(root);
  const std::filesystem::path file = root / "every_run_state.yaml";
  std::ofstream(file) << kEveryRunState;
  const std::unique_ptr<CompiledDiagram> cd = CompileDiagramFile(file.string());
  ExpectThreadsMatchASingleRun(*cd, root / "runs");
  std::filesystem::remove_all(root);
}

// The paper's noisy sliding-mode loop (noise, a ZC sign, Stop) and a FromFile source, 1 s each.
TEST(SharedDiagramThreads, PaperAndFromFileDiagramsFromEightThreads) {
  for (const char* name : {"diagrams/fig8_noise_smc.yaml", "diagrams/examples/from_file.yaml"}) {
    SCOPED_TRACE(name);
    std::unique_ptr<CompiledDiagram> cd =
        CompileDiagramFile(std::string(WIRESIM_SOURCE_DIR) + "/" + name);
    cd->mutable_settings().stop_time = std::min(cd->settings().stop_time, 1.0);
    ExpectThreadsMatchASingleRun(*cd, Scratch("paper"));
  }
}

}  // namespace
}  // namespace wiresim
