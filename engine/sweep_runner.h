// Carrying out the runs of a sweep: each run applies its overrides as --set does, binds them to
// its worker's compiled diagram (re-binding the blocks they change, engine/rebind.h; or
// compiling from files read and parsed once), simulates with the Scopes captured in memory, and
// computes its metrics. Run() may be called from many threads at once, each with its own
// SweepWorker.
#pragma once

#include <csignal>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagram_file_cache.h"
#include "engine/rebind.h"
#include "engine/scope_data.h"
#include "engine/sweep_file.h"
#include "engine/sweep_table.h"

namespace wiresim {

enum class RunStatus { kOk, kStopped, kFailed, kInvalid };
const char* RunStatusName(RunStatus s);

struct RunResult {
  long run = 0;
  RunStatus status = RunStatus::kOk;
  double end_time = 0;
  long steps = 0;
  std::vector<std::optional<double>> metrics;  // parallel to SweepFile::metrics
  std::string message;                         // of a failed or invalid run
  std::unique_ptr<ScopeData> kept;             // the Scope data, when `keep` selects the run
  // Files the run's diagram was made from (diagram and data files) that its worker has not
  // reported with an earlier run: usually none. The output adds them to inputs.sha256 before
  // the run's row, so --resume checks data files that only some runs name.
  std::vector<std::string> files_read;
};

// What one worker thread keeps from run to run: its compiled diagram, the files its runs have
// reported in RunResult::files_read, and the buffers a run fills (the Scope data and its
// capture, the metrics' columns), reused while re-binding keeps the diagram's structure, so
// that a run allocates next to nothing of its own.
struct SweepWorker {
  std::unique_ptr<RebindableDiagram> diagram;
  std::vector<std::string> files_reported;
  std::unique_ptr<ScopeData> data;        // null after a run that kept its data
  std::unique_ptr<ScopeCapture> capture;  // into `data`, for the diagram of `captured`
  long captured = -1;                     // diagram->compiles() when `capture` was made
  std::vector<double> time, column;       // a metric's columns
};

class SweepRunner {
 public:
  explicit SweepRunner(const SweepFile& sweep);

  // The checks before any run: the diagram compiles with `set` applied, every name names
  // something, every metric names a Scope column and its arguments evaluate. Throws the first
  // DiagramError.
  void Validate();

  // Carries out run `run` on `worker`'s diagram (re-bound to the run's values), or with no
  // worker on a diagram compiled for this run alone; the results are the same byte for byte. A
  // run's own failure is its status; an interrupt (the flag set by a signal) throws
  // InterruptedError.
  RunResult Run(long run, const volatile std::sig_atomic_t* interrupt = nullptr,
                SweepWorker* worker = nullptr) const;

  const SweepFile& sweep() const { return sweep_; }
  const std::shared_ptr<DiagramFileCache>& cache() const { return cache_; }
  // The files DIR/inputs.sha256 lists after the sweep file: every diagram file read so far,
  // then the data files blocks read (FromFile's CSV) in the diagram with `set` applied.
  std::vector<std::string> InputPaths() const;

 private:
  void ComputeMetrics(const RunPoint& point, const ScopeData& data, SweepWorker* worker,
                      RunResult* r) const;
  CompileOptions BaseOptions() const;

  const SweepFile& sweep_;
  std::shared_ptr<DiagramFileCache> cache_;
  std::vector<std::string> data_files_;  // found by Validate()
  bool metric_args_ = false;             // some metric has arguments (so a workspace)
};

// The summary's header line and a run's row (each ending in a newline).
std::string SummaryHeader(const SweepFile& sweep);
std::string SummaryRow(const SweepFile& sweep, const RunResult& r);
// A messages.csv row ("run,status,message\n"), or "" for a run without a message.
std::string MessageRow(const RunResult& r);

}  // namespace wiresim
