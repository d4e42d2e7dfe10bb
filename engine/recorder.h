// Recording: each recording block (a Scope) streams one CSV file as the run goes.
//
// Rows are appended to a buffer whole and written out with one write() when it fills, at
// least every second, and at the end, so an interrupted run leaves only complete rows on disk.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "engine/compiled_diagram.h"
#include "engine/record_sink.h"

namespace wiresim {

class Evaluator;

// A file could not be written: before the run it is a DiagramError; mid-run a SimulationError.
class Recorder : public RecordSink {
 public:
  // Creates `dir` if needed and opens every file, writing the header. Throws DiagramError.
  Recorder(const CompiledDiagram& cd, const std::string& dir);
  ~Recorder() override;
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Records every block whose decimation selects grid point `grid_index` (or all, when
  // `force`), at time `t`, from the evaluator's current signals.
  void Record(const Evaluator& ev, double t, long grid_index, bool force) override;
  // Writes out what is buffered; throws std::runtime_error on a write error.
  void Flush() override;
  // Flushes now if the last flush is older than a second.
  void FlushIfDue() override;
  const std::vector<std::string>& paths() const { return paths_; }
  static std::vector<std::string> ColumnNames(const CompiledDiagram& cd, int block);

 private:
  struct File {
    int block;
    int decimation;
    int fd;
    std::string buffer;
    std::string path;
    double last_time = -kInfinity;
  };
  void WriteOut(File& f);

  std::vector<File> files_;
  std::vector<std::string> paths_;
  std::chrono::steady_clock::time_point last_flush_;
};

}  // namespace wiresim
