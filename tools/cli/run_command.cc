// `wiresim run`: compile, simulate, stream the CSVs, report.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <new>

#include "engine/compiler.h"
#include "engine/simulator.h"
#include "engine/value.h"
#include "tools/cli/commands.h"

namespace wiresim::cli {

namespace {

volatile std::sig_atomic_t g_interrupt = 0;
extern "C" void OnSignal(int sig) { g_interrupt = sig; }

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
    SourceLoc cli{"command line", 0, 0};
    if (args.stop_time) s.stop_time = *args.stop_time;
    if (args.rel_tol) {
      if (!(*args.rel_tol > 0)) throw DiagramError(cli, "--rel-tol must be positive");
      s.rel_tol = *args.rel_tol;
    }
    if (args.abs_tol) {
      if (!(*args.abs_tol > 0)) throw DiagramError(cli, "--abs-tol must be positive");
      s.abs_tol = *args.abs_tol;
    }
    if (args.solver && !ParseSolverName(*args.solver, &s.solver))
      throw DiagramError(cli,
                         "unknown solver '" + *args.solver + "' (known: bdf, adams, rk4, euler)");
    ValidateSettings(s, args.stop_time ? cli : s.loc);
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
    sim = std::make_unique<Simulator>(*cd, run);
  } catch (const DiagramError& e) {
    return ReportDiagramError(e);
  } catch (const std::bad_alloc&) {
    // A diagram too big for memory that no limit caught: report it, do not abort.
    std::cerr << args.diagram << ": error: out of memory while compiling the diagram\n";
    return 2;
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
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
    std::cerr << "wiresim: interrupted at t = " << FormatDouble(e.time_sec())
              << "; the rows reached are on disk\n";
    return 128 + e.signal();
  } catch (const std::exception& e) {
    status = 1;
    failure = e.what();
    fail_time = last_time;
  }
  if (bar) bar->Clear();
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
  return args.plot ? Plot(args.output_dir) : 0;
}

}  // namespace wiresim::cli
