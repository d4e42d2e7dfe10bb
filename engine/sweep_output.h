// A sweep's output directory: summary.csv and messages.csv in run order, the kept runs' Scope
// CSVs under runs/<run>/, and inputs.sha256 (the digests --resume checks).
//
// Rows are written as soon as every run before them is written, so summary.csv always holds
// whole rows in run order; Finish() writes whatever is left (after an interrupt, the rows done
// beyond a gap), so a later --resume has only the missing runs to do. A row is dropped from
// memory once written: a sweep holds only the rows that wait for an earlier run (at most about
// one per worker), so its memory does not grow with the number of runs.
#pragma once

#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "engine/sweep_runner.h"

namespace wiresim {

class SweepOutput {
 public:
  // `expected(run)`: whether this process carries out the run (all runs, or one shard's).
  SweepOutput(const SweepFile& sweep, std::string dir, std::function<bool(long)> expected);

  // --resume: takes the rows of an existing DIR/summary.csv (and their messages). Throws a
  // DiagramError when the summary was made from other inputs or another sweep file.
  void LoadExisting();
  bool Done(long run) const;
  long done_count() const { return done_count_; }
  // Rows held in memory: done, but waiting for an earlier run before they can be written.
  size_t pending_rows() const { return rows_.size(); }

  // Creates DIR, truncates and starts both files (the rows already loaded are written again).
  void Begin();
  // One run's result: its rows (written when their turn comes) and its kept Scope CSVs.
  void Add(const RunResult& r);
  // A run's rows made elsewhere (another MPI rank), its kept CSVs already written.
  void AddRows(long run, std::string summary, std::string message);
  // Writes every row not yet written, in run order, and closes the files.
  void Finish();

  const std::string& dir() const { return dir_; }

 private:
  struct Rows {
    std::string summary, message;
  };
  void Keep(long run, Rows rows);
  void WriteReady();
  void WriteRows(const Rows& rows);

  const SweepFile& sweep_;
  std::string dir_;
  std::function<bool(long)> expected_;
  std::map<long, Rows> rows_;  // the rows known (loaded or done) and not yet written, by run
  long next_ = 0;              // the first run whose row is not yet written
  long done_count_ = 0;        // runs done or loaded, written or not
  std::ofstream summary_, messages_;
};

// DIR/inputs.sha256: "DIGEST  PATH" lines (as sha256sum prints them), the sweep file first,
// then every diagram file the sweep read.
void WriteInputDigests(const std::string& dir, const std::string& sweep_path,
                       const std::vector<std::string>& files);
// Throws a DiagramError when DIR has no digests or any input differs from them.
void CheckInputDigests(const std::string& dir, const std::string& sweep_path);

// Splits CSV text into records (a quoted field may hold line breaks); each keeps its newline.
// A last record without a newline (a row cut short) is dropped.
std::vector<std::string> CsvRecords(const std::string& text);
// The run number a summary or messages record starts with ("7,..."), or -1.
long SummaryRowRun(const std::string& record);

}  // namespace wiresim
