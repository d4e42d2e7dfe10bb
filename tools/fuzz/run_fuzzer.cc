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
#include <unistd.h>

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

namespace {

constexpr double kMaxSpan = 2.0;           // simulated seconds
constexpr double kMaxRows = 2000;          // output rows per Scope, about
constexpr double kMinStepFraction = 1e-5;  // rk4 and euler: at most 1e5 steps
constexpr long kMaxPasses = 20000;         // passes of the event loop

std::string g_dir;   // scratch directory
std::string g_path;  // where each input is written

void CopyDiagrams(const std::filesystem::path& from) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(from, ec)) {
    if (entry.path().extension() != ".yaml") continue;
    std::filesystem::copy_file(entry.path(), std::filesystem::path(g_dir) / entry.path().filename(),
                               std::filesystem::copy_options::overwrite_existing, ec);
  }
}

std::vector<std::string> SetLines(const std::string& text) {
  std::vector<std::string> sets;
  size_t pos = 0;
  while (text.compare(pos, 5, "#set ") == 0) {
    size_t end = text.find('\n', pos);
    sets.push_back(
        text.substr(pos + 5, end == std::string::npos ? std::string::npos : end - pos - 5));
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  return sets;
}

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
  // In the system's temporary directory ($TMPDIR honoured), removed at exit.
  std::string tmpl = (std::filesystem::temp_directory_path() / "wiresim-run-fuzz-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) std::abort();
  g_dir = tmpl;
  CopyDiagrams(std::filesystem::path(WIRESIM_SOURCE_DIR) / "diagrams");
  g_path = g_dir + "/input.yaml";
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(g_dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  wiresim::CompileOptions options;
  options.sets = SetLines(text);
  {
    std::ofstream out(g_path, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) std::abort();
  }
  try {
    auto cd = wiresim::CompileDiagramFile(g_path, options);
    (void)cd->StateNames();
    RunBounded(*cd);
  } catch (const wiresim::DiagramError& e) {
    // Expected for a bad diagram; formatting the message must work too.
    std::string message = e.what();
    (void)message;
  }
  return 0;
}
