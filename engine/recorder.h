// Recording: each recording block (a Scope) streams one CSV file as the run goes.
//
// Rows are appended to a buffer whole and written out with one write() when it fills, at
// least every second, and at the end, so an interrupted run leaves only complete rows on disk.
// The files are staged (engine/output_folder.h): written as DIR/.NAME.csv.partial under the
// folder's lock and renamed to DIR/NAME.csv when the recorder is finished or destroyed, so a
// second run never mixes its rows with this one's and an error before the run destroys nothing.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "engine/compiled_diagram.h"
#include "engine/output_folder.h"
#include "engine/record_sink.h"

namespace wiresim {

class Evaluator;

// A file could not be written: before the run it is a DiagramError; mid-run a SimulationError.
class Recorder : public RecordSink {
 public:
  // Creates and locks `dir` if needed and opens every file, writing the header. Throws
  // DiagramError, leaving the folder as it was.
  Recorder(const CompiledDiagram& cd, const std::string& dir);
  // Finishes (below) if that was not done; an error is written to stderr, as nothing can throw.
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
  // Writes out what is buffered, closes the files and renames them into place. Throws
  // std::runtime_error on an error (the files that can be renamed are).
  void Finish();
  const std::vector<std::string>& paths() const { return paths_; }
  static std::vector<std::string> ColumnNames(const CompiledDiagram& cd, int block);
  // Throws DiagramError for two Scopes whose names differ only in case (one file on macOS and
  // Windows); `wiresim check` calls it too.
  static void CheckScopeNames(const CompiledDiagram& cd);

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
  static void CheckFinite(const Evaluator& ev, int block, double t);
  void OpenFiles(const CompiledDiagram& cd);
  void CloseFiles();

  std::shared_ptr<OutputFolderLock> lock_;
  StagedFiles staged_;
  bool finished_ = false;
  std::vector<File> files_;
  std::vector<std::string> paths_;
  std::chrono::steady_clock::time_point last_flush_;
};

}  // namespace wiresim
