// Where recorded rows go. The event loop calls Record at every output time (and once more at
// the instant a Stop block ends the run), with the evaluator holding that instant's signals.
// The CSV Recorder is one sink; a sweep or the Python bindings add their own through
// RunOptions::extra_sinks to keep Scope data in memory.
#pragma once

namespace wiresim {

class Evaluator;

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  // Records the blocks whose decimation selects grid point `grid_index` (or every recording
  // block, when `force`) at time `t`, from the evaluator's current signals
  // (Evaluator::input(block, port) of each recording block).
  virtual void Record(const Evaluator& ev, double t, long grid_index, bool force) = 0;
  // Called on every pass of the event loop and every few thousand rows: a sink that buffers
  // may write out what it holds (the Recorder does, once a second).
  virtual void FlushIfDue() {}
  // At the end of the run, whether it succeeded or not.
  virtual void Flush() {}
};

}  // namespace wiresim
