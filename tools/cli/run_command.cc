// `wiresim run`: compile, simulate, stream the CSVs, report.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <new>

#include "engine/compiler.h"
#include "engine/expression.h"
#include "engine/output_folder.h"
#include "engine/run_record.h"
#include "engine/simulator.h"
#include "engine/value.h"
#include "tools/cli/commands.h"

namespace wiresim::cli {

namespace {

volatile std::sig_atomic_t g_interrupt = 0;

// The first SIGINT, SIGTERM or SIGHUP (a closed terminal or ssh session) asks the run to stop
// at the next step and keep its rows; a second one ends the process at once, by the signal.
extern "C" void OnSignal(int sig) {
  if (g_interrupt != 0) {
    constexpr char kMessage[] =
        "\nwiresim: stopped at once; the previous CSVs are untouched, this run's rows are in "
        "DIR/.NAME.csv.partial\n";
    ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    (void)ignored;
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_interrupt = sig;
}

void HandleStopSignals() {
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &action, nullptr);
}

// A command-line setting, read exactly as the file's simulation key of the same name: the text
// is a YAML value (a number, .inf, an expression), checked by the same rules.
void ApplySetting(const std::optional<std::string>& text, const char* flag, const char* key,
                  SimulationSettings* s) {
  if (!text) return;
  SourceLoc loc{std::string("command line (") + flag + ")", 0, 0};
  SimulationSettings read;
  try {
    YNode value = ParseYaml(*text, loc.file);
    if (value.is_null()) throw DiagramError(loc, std::string(flag) + " needs a value");
    YNode mapping = YNode::Mapping(loc);
    mapping.Insert(YNode::Scalar(key, false, loc), std::move(value));
    read = ReadSimulationSettings(&mapping, Workspace(), loc);
  } catch (const DiagramError& e) {
    throw DiagramError(loc, e.message());  // a line and column of the option's text say nothing
  }
  const std::string k = key;
  if (k == "start_time") s->start_time = read.start_time;
  if (k == "stop_time") s->stop_time = read.stop_time;
  if (k == "rel_tol") s->rel_tol = read.rel_tol;
  if (k == "abs_tol") s->abs_tol = read.abs_tol;
  if (k == "max_step") {
    s->max_step_auto = read.max_step_auto;
    s->max_step = read.max_step;
  }
  if (k == "output_interval") s->output_interval = read.output_interval;
}

// Applies the command line's settings; returns where an error about them is to be located.
SourceLoc ApplyCommandLineSettings(const RunArgs& args, SimulationSettings* s) {
  ApplySetting(args.start_time, "--start-time", "start_time", s);
  ApplySetting(args.stop_time, "--stop-time", "stop_time", s);
  ApplySetting(args.rel_tol, "--rel-tol", "rel_tol", s);
  ApplySetting(args.abs_tol, "--abs-tol", "abs_tol", s);
  ApplySetting(args.max_step, "--max-step", "max_step", s);
  ApplySetting(args.output_interval, "--output-interval", "output_interval", s);
  SourceLoc cli{"command line", 0, 0};
  if (args.solver && !ParseSolverName(*args.solver, &s->solver))
    throw DiagramError(cli,
                       "unknown solver '" + *args.solver + "' (known: bdf, adams, rk4, euler)");
  bool any = args.start_time || args.stop_time || args.rel_tol || args.abs_tol || args.max_step ||
             args.output_interval || args.solver;
  return any ? cli : s->loc;
}

// A progress bar on stderr, redrawn at most ten times a second.
class ProgressBar {
 public:
  ProgressBar(double t0, double tf) : t0_(t0), tf_(tf) {}
  void Update(double t) {
    auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    double f = std::clamp((t - t0_) / (tf_ - t0_), 0.0, 1.0);
    int filled = static_cast<int>(f * 30);
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%  t = %-12s", filled, "##############################",
                 30 - filled, "", static_cast<int>(f * 100), FormatDouble(t).c_str());
    drawn_ = true;
  }
  void Clear() {
    if (drawn_) std::fprintf(stderr, "\r%*s\r", 60, "");
  }

 private:
  double t0_, tf_;
  std::chrono::steady_clock::time_point last_{};
  bool drawn_ = false;
};

}  // namespace

int ReportDiagramError(const std::exception& e) {
  std::cerr << e.what() << "\n";
  return 2;
}

int Run(const RunArgs& args) {
  std::shared_ptr<OutputFolderLock> folder_lock;
  std::unique_ptr<CompiledDiagram> cd;
  std::unique_ptr<Simulator> sim;
  std::unique_ptr<ProgressBar> bar;
  const bool show_bar = !args.quiet && isatty(STDERR_FILENO);
  double last_time = 0;
  try {
    CompileOptions options;
    options.sets = args.sets;
    cd = CompileDiagramFile(args.diagram, options);
    SimulationSettings& s = cd->mutable_settings();
    ValidateSettings(s, ApplyCommandLineSettings(args, &s));
    // Held until the process ends (the run record is written after the run): the recorder
    // shares it.
    folder_lock = OutputFolderLock::Acquire(args.output_dir);
    RunOptions run;
    run.output_dir = args.output_dir;
    run.events = args.events;
    run.interrupt = &g_interrupt;
    if (show_bar) bar = std::make_unique<ProgressBar>(s.start_time, s.stop_time);
    // The last time reached, for a failure that carries none (a write error mid-run).
    run.progress = [&bar, &last_time](double t) {
      last_time = t;
      if (bar) bar->Update(t);
    };
    // Before the Simulator opens the partial CSVs: a signal that finds them must find the
    // handlers too (a SIGHUP sent once the header was on disk killed the run by its default
    // action, without the message of a second signal, on a loaded machine). A signal from
    // here on stops the run at its first step, interrupted.
    HandleStopSignals();
    sim = std::make_unique<Simulator>(*cd, run);
  } catch (const DiagramError& e) {
    return ReportDiagramError(e);
  } catch (const std::bad_alloc&) {
    // A diagram too big for memory that no limit caught: report it, do not abort.
    std::cerr << args.diagram << ": error: out of memory while compiling the diagram\n";
    return 2;
  }

  auto wall_start = std::chrono::steady_clock::now();
  int status = 0;
  SimulationStats stats;
  std::string failure;
  double fail_time = 0;
  try {
    stats = sim->Run();
  } catch (const SimulationError& e) {
    status = 1;
    failure = e.what();
    fail_time = e.time_sec();
  } catch (const InterruptedError& e) {
    if (bar) bar->Clear();
    // An interrupted run is recorded too, with what it did up to the signal.
    if (auto error =
            WriteRunRecord(args.output_dir, {cd.get(), args.sets, sim->stats(), 128 + e.signal(),
                                             "interrupted by signal " + std::to_string(e.signal()) +
                                                 " at t = " + FormatDouble(e.time_sec())});
        !error.empty())
      std::cerr << "wiresim: " << error << "\n";
    std::cerr << "wiresim: interrupted at t = " << FormatDouble(e.time_sec())
              << "; the rows reached are on disk\n";
    return 128 + e.signal();
  } catch (const std::bad_alloc&) {
    status = 1;
    failure = "out of memory";
    fail_time = last_time;
  } catch (const std::exception& e) {
    status = 1;
    failure = e.what();
    fail_time = last_time;
  }
  if (bar) bar->Clear();
  // A failed run's statistics are those up to the failure (Run() left them in sim->stats()).
  if (status != 0) stats = sim->stats();
  if (auto e = WriteRunRecord(args.output_dir, {cd.get(), args.sets, stats, status, failure});
      !e.empty())
    std::cerr << "wiresim: " << e << "\n";
  double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (status != 0) {
    std::cerr << args.diagram << ": error: simulation failed at t = " << FormatDouble(fail_time)
              << ": " << failure << "\n";
    return status;
  }
  if (!args.quiet) {
    std::cerr << "wiresim: " << cd->flat.name << ": simulated " << FormatDouble(stats.start_time)
              << " to " << FormatDouble(stats.final_time) << " s"
              << (stats.stopped_by_block ? " (stopped: " + stats.stop_message + ")" : "") << ", "
              << stats.steps << " steps, " << stats.rhs_evaluations << " RHS evaluations, "
              << stats.events << " events, " << FormatDouble(std::round(wall * 1000) / 1000)
              << " s wall; " << sim->output_files().size() << " CSV file"
              << (sim->output_files().size() == 1 ? "" : "s") << " in " << args.output_dir << "\n";
  }
  sim.reset();  // the recorder renames the CSVs into place
  return args.plot ? Plot(args.output_dir) : 0;
}

}  // namespace wiresim::cli
