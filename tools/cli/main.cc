// wiresim: run block diagrams written in YAML and get every Scope's signals as CSV.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <new>
#include <string_view>

#include "engine/diagnostics.h"
#include "tools/cli/commands.h"
#include "tools/cli/sweep_mpi.h"

namespace {

#ifndef WIRESIM_VERSION
#define WIRESIM_VERSION "unknown"
#endif

constexpr const char* kFooter = R"(Examples:
  wiresim run diagrams/fig5_nominal.yaml -o out
  wiresim run model.yaml --set Kp=3 --set 'den=[1, 3]' --stop-time 20
  wiresim run model.yaml --start-time 5 --max-step .inf --output-interval 1e-3 --events
  wiresim check model.yaml      wiresim blocks PID      wiresim graph model.yaml | dot -Tpng

Exit status: 0 success, 1 the simulation failed (or its output could not be written),
2 the diagram or command line is invalid, 128+N stopped by signal N.)";

// Runs the chosen subcommand; every exception ends here as a message, never as an abort.
template <class Command>
int Guarded(Command command) {
  using namespace wiresim;
  try {
    return command();
  } catch (const DiagramError& e) {
    return cli::ReportDiagramError(e);
  } catch (const std::bad_alloc&) {
    std::cerr << "wiresim: error: out of memory\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "wiresim: error: " << e.what() << "\n";
    return 2;
  } catch (...) {
    std::cerr << "wiresim: error: unexpected failure\n";
    return 2;
  }
}

#ifdef WIRESIM_MPI_EXECUTABLE
// This wiresim is linked fully static (CMakeLists.txt), and a static program cannot load the
// MPI module. Under a launcher that started several ranks (LaunchedRanks, sweep_mpi.cc),
// it becomes wiresim-mpi, the same program linked dynamically, from its own directory, with
// the same arguments and environment. Returns only when that cannot be run: then the error.
int BecomeTheMpiExecutable(char** argv) {
  if (wiresim::cli::LaunchedRanks() <= 1) return 0;
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::string path = (exe.parent_path() / WIRESIM_MPI_EXECUTABLE).string();
  if (!error) ::execv(path.c_str(), argv);
  std::cerr << "wiresim: error: mpirun started several copies of wiresim, but its MPI "
            << "executable " << (error ? std::string(WIRESIM_MPI_EXECUTABLE) : path)
            << " cannot be run (" << std::strerror(error ? error.value() : errno)
            << "); each copy would run the same work into the same directory. Rebuild "
               "wiresim (target wiresim_mpi_executable), or run shards (--shard I/N) and "
               "wiresim sweep-merge\n";
  return 2;
}
#endif

// `wiresim run` and its options, on `app` (the whole command line's, or OnlyRun's).
CLI::App* AddRunCommand(CLI::App& app, wiresim::cli::RunArgs& args) {
  CLI::App* run = app.add_subcommand("run", "simulate a diagram; each Scope writes DIR/<name>.csv");
  run->add_option("diagram", args.diagram, "the diagram file")->required();
  run->add_option("-o,--output", args.output_dir, "output directory (default out)");
  run->add_option("--set", args.sets, "NAME=VALUE or BLOCK.PARAM=VALUE (VALUE is YAML)");
  run->add_option("--start-time", args.start_time, "override simulation.start_time");
  run->add_option("--stop-time", args.stop_time, "override simulation.stop_time");
  run->add_option("--solver", args.solver, "bdf | adams | rk4 | euler");
  run->add_option("--rel-tol", args.rel_tol, "override simulation.rel_tol");
  run->add_option("--abs-tol", args.abs_tol, "override simulation.abs_tol");
  run->add_option("--max-step", args.max_step,
                  "override simulation.max_step (auto, a number, or .inf for unbounded)");
  run->add_option("--output-interval", args.output_interval, "override simulation.output_interval");
  run->add_flag("-q,--quiet", args.quiet, "no progress bar, no summary");
  run->add_flag("--plot", args.plot, "then draw every Scope CSV (as wiresim plot DIR)");
  run->add_flag(
      "--events", args.events,
      "also write DIR/events.csv: crossings, mode changes, resets, time events, the Stop");
  return run;
}

// The top-level application, before its subcommands.
void DescribeApp(CLI::App& app) {
  app.footer(kFooter);
  app.set_version_flag("--version", "wiresim " WIRESIM_VERSION);
  app.require_subcommand(1);
}

// Whether the command line is `wiresim run` with nothing that could mean anything else: only
// run's own options, no help or version flag, no `--`, no argument that names another
// subcommand. Then an application of the run subcommand alone parses it as the whole one does:
// CLI11 builds every subcommand's options first (0.6 M instructions, a tenth of a whole run).
bool OnlyRun(int argc, char** argv) {
  static constexpr std::string_view kOptions[] = {
      "-o",       "--output",  "--set",     "--start-time", "--stop-time",
      "--solver", "--rel-tol", "--abs-tol", "--max-step",   "--output-interval",
      "-q",       "--quiet",   "--plot",    "--events"};
  static constexpr std::string_view kCommands[] = {"run",         "check", "graph",  "blocks",
                                                   "linearize",   "lqr",   "schema", "sweep",
                                                   "sweep-merge", "plot",  "report"};
  if (argc < 3 || std::string_view(argv[1]) != "run") return false;
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (std::find(std::begin(kCommands), std::end(kCommands), arg) != std::end(kCommands))
      return false;
    if (arg.empty() || arg[0] != '-') continue;
    const std::string_view name = arg.substr(0, arg.find('='));
    if (std::find(std::begin(kOptions), std::end(kOptions), name) == std::end(kOptions))
      return false;
  }
  return true;
}

// `wiresim run` parsed by an application of that subcommand alone (OnlyRun); false when the
// parse failed, and the whole application is to parse (and report) it.
bool ParseOnlyRun(int argc, char** argv, wiresim::cli::RunArgs* args) {
  CLI::App app{"wiresim"};
  DescribeApp(app);
  AddRunCommand(app, *args);
  try {
    app.parse(argc, argv);
    return true;
  } catch (const CLI::Error&) {
    *args = wiresim::cli::RunArgs();
    return false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wiresim::cli;
#ifdef WIRESIM_MPI_EXECUTABLE
  if (int status = BecomeTheMpiExecutable(argv); status != 0) return status;
#endif
  PrepareProcess();
  RunArgs run_args;
  if (OnlyRun(argc, argv) && ParseOnlyRun(argc, argv, &run_args))
    return CheckStdout(Guarded([&] { return Run(run_args); }));
  CLI::App app{"wiresim: a block-diagram simulation engine. Diagrams are YAML; Scopes write CSV."};
  DescribeApp(app);

  CLI::App* run = AddRunCommand(app, run_args);

  std::string diagram;
  std::vector<std::string> sets;
  CLI::App* check = app.add_subcommand(
      "check", "compile only; print blocks in execution order, states, zero crossings, rates");
  check->add_option("diagram", diagram, "the diagram file")->required();
  check->add_option("--set", sets, "NAME=VALUE or BLOCK.PARAM=VALUE");

  CLI::App* graph = app.add_subcommand("graph", "the compiled diagram as Graphviz DOT on stdout");
  graph->add_option("diagram", diagram, "the diagram file")->required();
  graph->add_option("--set", sets, "NAME=VALUE or BLOCK.PARAM=VALUE");

  std::string type;
  bool markdown = false;
  CLI::App* blocks = app.add_subcommand("blocks", "the block catalogue, or one type in detail");
  blocks->add_option("type", type, "a block type");
  blocks->add_flag("--markdown", markdown, "the whole catalogue as Markdown (docs/blocks.md)");

  bool tf = false;
  CLI::App* linearize = app.add_subcommand(
      "linearize", "linear model about the initial state: root Inports in, root Outports out");
  linearize->add_option("diagram", diagram, "the diagram file")->required();
  linearize->add_option("--set", sets, "NAME=VALUE or BLOCK.PARAM=VALUE");
  linearize->add_flag("--tf", tf, "also print each output/input transfer function");

  LqrArgs lqr_args;
  CLI::App* lqr = app.add_subcommand(
      "lqr", "design the TWBMR PID-LQR gains (prints YAML); see docs/reproduction.md");
  lqr->add_option("--q", lqr_args.q, "diagonal of Q: x, xdot, theta, thetadot, integral of x")
      ->expected(5);
  lqr->add_option("--r", lqr_args.r, "weight on Va^2");

  bool sweep_schema = false;
  CLI::App* schema =
      app.add_subcommand("schema", "the JSON Schema of the diagram file, for editors");
  schema->add_flag("--sweep", sweep_schema, "the schema of the sweep file instead");
  SweepArgs sweep_args;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "run a sweep file (grid, Monte Carlo); one row per run in DIR/summary.csv");
  sweep->add_option("sweep", sweep_args.sweep, "the sweep file")->required();
  sweep->add_option("-o,--output", sweep_args.output_dir, "output directory (default out)");
  sweep->add_option("--jobs", sweep_args.jobs, "worker threads (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  sweep->add_flag("--resume", sweep_args.resume, "keep the rows in DIR/summary.csv, run the rest");
  sweep->add_flag("--dry-run", sweep_args.dry_run, "print the run table; run nothing");
  sweep->add_option("--shard", sweep_args.shard, "I/N: only every N-th run from I (job arrays)");
  sweep->add_flag("-q,--quiet", sweep_args.quiet, "no progress bar, no summary line");
  sweep->add_flag("--recompile", sweep_args.recompile,
                  "compile every run anew instead of re-binding parameters (same results)");

  SweepMergeArgs merge_args;
  CLI::App* merge = app.add_subcommand(
      "sweep-merge", "join the shards of a sweep (--shard I/N directories) into one summary");
  merge->add_option("sweep", merge_args.sweep, "the sweep file the shards ran")->required();
  merge->add_option("shards", merge_args.shard_dirs, "the shards' output directories")->required();
  merge->add_option("-o,--output", merge_args.output_dir, "output directory (default out)");
  merge->add_flag("-q,--quiet", merge_args.quiet, "no summary line");

  std::string run_dir;
  CLI::App* plot = app.add_subcommand(
      "plot", "draw every Scope CSV of a run directory: DIR/<scope>.png and .svg (gnuplot)");
  plot->add_option("dir", run_dir, "the run's output directory")->required();

  std::string report_diagram;
  CLI::App* report = app.add_subcommand(
      "report", "DIR/report.html: the diagram, zoomable Scope plots, run.yaml, events (offline)");
  report->add_option("dir", run_dir, "the run's output directory")->required();
  report->add_option("--diagram", report_diagram, "the diagram (default: the one run.yaml names)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return CheckStdout(app.exit(e));
  } catch (const CLI::ParseError& e) {
    std::cerr << "wiresim: error: " << e.what() << "\n(run 'wiresim --help' for usage)\n";
    return 2;
  }

  int status = 2;
  if (run->parsed()) status = Guarded([&] { return Run(run_args); });
  if (check->parsed()) status = Guarded([&] { return Check(diagram, sets); });
  if (graph->parsed()) status = Guarded([&] { return Graph(diagram, sets); });
  if (blocks->parsed()) status = Guarded([&] { return Blocks(type, markdown); });
  if (linearize->parsed()) status = Guarded([&] { return Linearize(diagram, sets, tf); });
  if (lqr->parsed()) status = Guarded([&] { return Lqr(lqr_args); });
  if (schema->parsed()) status = Guarded([&] { return Schema(sweep_schema); });
  if (plot->parsed()) status = Guarded([&] { return Plot(run_dir); });
  if (report->parsed()) status = Guarded([&] { return Report(run_dir, report_diagram); });
  if (sweep->parsed()) status = Guarded([&] { return Sweep(sweep_args); });
  if (merge->parsed()) status = Guarded([&] { return SweepMerge(merge_args); });
  return CheckStdout(status);
}
