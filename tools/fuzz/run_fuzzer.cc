// libFuzzer target over the whole pipeline: load, compile, and then run the compiled diagram
// for a bounded amount of work, with its Scopes recorded to CSV files in a scratch folder.
//
// The input bytes are a diagram file, as for diagram_fuzzer.cc ("#set NAME=VALUE" lines first
// become --set arguments). The work of a run is bounded twice, so that a slow but legitimate
// diagram is not a finding while a run that spins is:
//   * the simulated span is cut to at most kMaxSpan seconds and the rows to about kMaxRows;
//   * the event loop's passes are counted through the progress callback, which the loop calls
//     on every pass: past kMaxPasses the interrupt flag is raised, and the run must end at its
//     next check with InterruptedError, as it does for SIGINT.
// A run that does not end then is a hang (libFuzzer's -timeout reports it), which is the defect
// class of issue 9's spinning event loop.
//
// Expected answers: DiagramError (a bad diagram), SimulationError (a failed run, exit 1) and
// InterruptedError (the cap). Any other exception escapes and libFuzzer reports it, as it does
// crashes, sanitizer findings, leaks and timeouts.
//
// The same file is built without libFuzzer into fuzz_replay (replay_main.cc), which replays the
// regression corpus tools/fuzz/corpus/ in the normal test suite.
#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/compiler.h"
#include "engine/diagnostics.h"
#include "engine/simulator.h"
#include "tools/fuzz/fuzz_input.h"

namespace {

constexpr double kMaxSpan = 2.0;           // simulated seconds
constexpr double kMaxRows = 2000;          // output rows per Scope, about
constexpr double kMinStepFraction = 1e-5;  // rk4 and euler: at most 1e5 steps
constexpr long kMaxPasses = 20000;         // passes of the event loop

std::string g_dir;   // scratch directory
std::string g_path;  // where each input is written

// Cuts the run to a bounded span and row count; keeps everything else as the input wrote it.
void BoundTheRun(wiresim::SimulationSettings& s) {
  if (!(s.stop_time - s.start_time <= kMaxSpan)) s.stop_time = s.start_time + kMaxSpan;
  const double span = s.stop_time - s.start_time;
  s.output_interval = std::max(s.output_interval, span / kMaxRows);
  if (!s.variable_step()) s.step = std::max(s.step, span * kMinStepFraction);
}

void RunBounded(wiresim::CompiledDiagram& cd) {
  BoundTheRun(cd.mutable_settings());
  wiresim::ValidateSettings(cd.settings(), cd.settings().loc);
  static volatile std::sig_atomic_t stop = 0;
  stop = 0;
  long passes = 0;
  wiresim::RunOptions options;
  options.output_dir = g_dir + "/out";
  options.events = true;
  options.interrupt = &stop;
  options.progress = [&passes](double) {
    if (++passes > kMaxPasses) stop = SIGINT;
  };
  try {
    wiresim::Simulator sim(cd, options);
    sim.Run();
  } catch (const wiresim::SimulationError&) {
  } catch (const wiresim::InterruptedError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  g_dir = wiresim::fuzz::MakeScratchDir("wiresim-run-fuzz",
                                        std::filesystem::path(WIRESIM_SOURCE_DIR) / "diagrams");
  g_path = g_dir + "/input.yaml";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  wiresim::fuzz::CompileAndInspect(g_path, std::string(reinterpret_cast<const char*>(data), size),
                                   RunBounded);
  return 0;
}
