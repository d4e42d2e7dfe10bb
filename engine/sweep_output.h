// A sweep's output directory: summary.csv and messages.csv in run order, the kept runs' Scope
// CSVs under runs/<run>/, and inputs.sha256 (the digests --resume checks).
//
// Rows are written in run order as soon as every run before them is written, and flushed to the
// file at most every 50 ms; Finish() writes whatever is left (after an interrupt, the rows done
// beyond a gap), so a later --resume has only the missing runs to do (a process killed
// outright may leave a last row cut short, which --resume drops and runs again). A row is dropped
// from memory once written: a sweep holds only the rows that wait for an earlier run (at most about
// one per worker), so its memory does not grow with the number of runs.
#pragma once

#include <chrono>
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

  // Creates DIR and starts both files. On --resume the rows loaded are written again into
  // summary.csv.new and messages.csv.new, which replace the old files (one rename each) once they
  // hold every loaded row: until then a process killed outright leaves the old files whole.
  void Begin();
  // Writes DIR/inputs.sha256: the sweep file, then `files` (SweepRunner::InputPaths), then
  // every other file a run reported (RunResult::files_read) or the loaded digests listed,
  // sorted, so that the list does not depend on which worker read a file first.
  void WriteDigests(const std::vector<std::string>& files);
  // One run's result: its rows (written when their turn comes) and its kept Scope CSVs. A file
  // the run reports that inputs.sha256 does not list yet is added to it before the rows.
  void Add(const RunResult& r);
  // A run's rows made elsewhere (another MPI rank), its kept CSVs already written.
  void AddRows(long run, std::string summary, std::string message,
               const std::vector<std::string>& files_read = {});
  // Flushes the rows written since the last flush if that was more than 50 ms ago. Writing a
  // row calls it; the sweep's calling thread calls it on every wake-up too, so that a row done
  // reaches the file within about 0.1 s even when no other row follows it for a long time.
  void FlushIfDue();
  // Writes every row not yet written, in run order, and closes the files.
  void Finish();

  const std::string& dir() const { return dir_; }

 private:
  struct Rows {
    std::string summary, message;
  };
  void Keep(long run, Rows rows);
  void NoteFiles(const std::vector<std::string>& files);
  // A run's files: noted, and inputs.sha256 written again when one is new (before its rows).
  void NoteRunFiles(const std::vector<std::string>& files);
  void WriteReady();
  void WriteRows(const Rows& rows);
  void Flush();              // both files, or throw
  void ReplaceOldSummary();  // flush, rename the .new files over the old ones

  const SweepFile& sweep_;
  std::string dir_;
  std::function<bool(long)> expected_;
  std::map<long, Rows> rows_;  // the rows known (loaded or done) and not yet written, by run
  long next_ = 0;              // the first run whose row is not yet written
  long done_count_ = 0;        // runs done or loaded, written or not
  long last_loaded_ = -1;      // the last run LoadExisting found, -1 for none
  bool replacing_ = false;     // writing the .new files of a resumed summary
  bool unflushed_ = false;     // rows written since the last flush
  std::ofstream summary_, messages_;
  std::chrono::steady_clock::time_point last_flush_{};
  std::vector<std::string> inputs_;  // the files of the last WriteDigests, in its order
  std::vector<std::string> extra_;   // files beyond those, sorted
};

// DIR/inputs.sha256: "DIGEST  PATH" lines (as sha256sum prints them), the sweep file first,
// then every diagram file the sweep read.
void WriteInputDigests(const std::string& dir, const std::string& sweep_path,
                       const std::vector<std::string>& files);
// Throws a DiagramError when DIR has no digests or any input differs from them. Returns the
// files listed after the sweep file.
std::vector<std::string> CheckInputDigests(const std::string& dir, const std::string& sweep_path);

// Splits CSV text into records (a quoted field may hold line breaks); each keeps its newline.
// A last record without a newline (a row cut short) is dropped.
std::vector<std::string> CsvRecords(const std::string& text);
// The run number a summary or messages record starts with ("7,..."), or -1.
long SummaryRowRun(const std::string& record);

}  // namespace wiresim
