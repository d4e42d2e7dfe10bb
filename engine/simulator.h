// Runs a compiled diagram from start_time to stop_time: one event loop over a Stepper (CVODE's
// bdf and adams, or fixed-step rk4 and euler), landing exactly on time events (sample hits,
// block time events, the stop time), locating state events on the stepper's dense output,
// switching modes there and restarting the stepper, and recording the Scopes on the output
// grid (docs/engine.md).
#pragma once

#include <csignal>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/compiled_diagram.h"
#include "engine/evaluator.h"
#include "engine/event_log.h"
#include "engine/record_sink.h"
#include "engine/recorder.h"

namespace wiresim {

struct SimulationStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long events = 0;          // time events and state events handled
  long zero_crossings = 0;  // of which state events
  double start_time = 0;
  double final_time = 0;
  double wall_seconds = 0;
  bool stopped_by_block = false;
  std::string stop_message;
};

struct RunOptions {
  std::string output_dir = "out";
  bool record = true;
  // Called now and then with the simulated time (progress bars).
  std::function<void(double)> progress;
  // Set asynchronously (SIGINT, SIGTERM): the run stops at the next step, keeping its rows.
  const volatile std::sig_atomic_t* interrupt = nullptr;
  // More places for the rows, besides the CSV files (which `record` controls): a sweep or the
  // Python bindings keep Scope data in memory. Not owned; they must outlive the run.
  std::vector<RecordSink*> extra_sinks;
  // Write DIR/events.csv (engine/event_log.h): the located crossings, mode changes, resets,
  // time events and the Stop, in order.
  bool events = false;
  // Or keep those rows here (not owned; must outlive the run), e.g. for the Python bindings.
  EventLog* event_log = nullptr;
};

// The run was interrupted by a signal; rows up to `time_sec` are on disk.
class InterruptedError : public std::runtime_error {
 public:
  InterruptedError(double time_sec, int signal)
      : std::runtime_error("interrupted"), time_sec_(time_sec), signal_(signal) {}
  double time_sec() const { return time_sec_; }
  int signal() const { return signal_; }

 private:
  double time_sec_;
  int signal_;
};

class Simulator {
 public:
  Simulator(const CompiledDiagram& cd, RunOptions options);
  ~Simulator();

  // Runs to the stop time. Throws SimulationError (exit 1) or InterruptedError; the CSV rows
  // reached are on disk either way. The recorder is opened in the constructor, so an output
  // directory that cannot be written is a DiagramError before anything runs.
  SimulationStats Run();
  const std::vector<std::string>& output_files() const;
  // The statistics of the last Run(), also after it threw (the steps taken up to a failure).
  const SimulationStats& stats() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wiresim
