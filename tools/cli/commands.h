// The wiresim subcommands. Each returns the process exit status:
// 0 success, 1 the simulation failed after it started, 2 the diagram or command line is invalid.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace wiresim {
struct CompiledDiagram;
}

namespace wiresim::cli {

struct RunArgs {
  std::string diagram;
  std::string output_dir = "out";
  std::vector<std::string> sets;
  // Simulation settings as written on the command line, each read like the file's
  // simulation key of the same name (a YAML value: a number, .inf, an expression).
  std::optional<std::string> start_time, stop_time, rel_tol, abs_tol, max_step, output_interval;
  std::optional<std::string> solver;
  bool quiet = false;
  bool plot = false;    // then `wiresim plot` on the output directory
  bool events = false;  // DIR/events.csv
};

int Run(const RunArgs& args);
int Check(const std::string& diagram, const std::vector<std::string>& sets);
int Graph(const std::string& diagram, const std::vector<std::string>& sets);
int Blocks(const std::string& type, bool markdown);
int Linearize(const std::string& diagram, const std::vector<std::string>& sets, bool tf);
struct LqrArgs {
  std::vector<double> q;  // diagonal of Q: x, xdot, theta, thetadot, integral of x
  std::optional<double> r;
};
int Lqr(const LqrArgs& args);
// The JSON Schema of the diagram file (or, with `sweep`, of the sweep file) on stdout.
int Schema(bool sweep);
// One PNG and one SVG per Scope CSV of a run directory, through gnuplot.
int Plot(const std::string& dir);
// DIR/report.html: the diagram, every Scope as a zoomable plot, run.yaml and events.csv.
int Report(const std::string& dir, const std::string& diagram);

struct SweepArgs {
  std::string sweep;
  std::string output_dir = "out";
  int jobs = 0;  // 0: the number of cores
  bool resume = false, dry_run = false, quiet = false;
  bool recompile = false;  // compile every run anew instead of re-binding (a check)
  std::string shard;       // "I/N": every N-th run from I
};
int Sweep(const SweepArgs& args);

struct SweepMergeArgs {
  std::string sweep;
  std::vector<std::string> shard_dirs;
  std::string output_dir = "out";
  bool quiet = false;
};
int SweepMerge(const SweepMergeArgs& args);

// Prints a DiagramError as FILE:LINE:COL: error: MESSAGE and returns 2.
int ReportDiagramError(const std::exception& e);

// The process-wide guards of main(): descriptors 0-2 open, the descriptor limit raised.
void PrepareProcess();
// Flushes stdout; a write error (a full disk, a closed pipe) is reported and gives status 1.
int CheckStdout(int status);

}  // namespace wiresim::cli
