#include "engine/sweep_output.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "engine/diagnostics.h"
#include "engine/sha256.h"

namespace wiresim {

namespace {

std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The resumed summary and messages are written as summary.csv.new and messages.csv.new first.
constexpr const char* kNewSuffix = ".new";

std::string Join(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace

long SummaryRowRun(const std::string& record) {
  long run = 0;
  size_t k = 0;
  for (; k < record.size() && record[k] >= '0' && record[k] <= '9'; ++k)
    run = run * 10 + (record[k] - '0');
  return k == 0 || k > 12 || k >= record.size() || record[k] != ',' ? -1 : run;
}

std::vector<std::string> CsvRecords(const std::string& text) {
  std::vector<std::string> records;
  bool quoted = false;
  size_t start = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '"') quoted = !quoted;
    if (text[i] == '\n' && !quoted) {
      records.push_back(text.substr(start, i + 1 - start));
      start = i + 1;
    }
  }
  return records;
}

SweepOutput::SweepOutput(const SweepFile& sweep, std::string dir,
                         std::function<bool(long)> expected)
    : sweep_(sweep), dir_(std::move(dir)), expected_(std::move(expected)) {}

void SweepOutput::LoadExisting() {
  const std::string summary_path = Join(dir_, "summary.csv");
  if (!std::filesystem::exists(summary_path)) return;
  const SourceLoc where{summary_path, 0, 0};
  // The data files earlier runs read stay listed, whether or not this session's runs read them.
  NoteFiles(CheckInputDigests(dir_, sweep_.path));
  std::vector<std::string> records = CsvRecords(ReadWhole(summary_path));
  if (records.empty() || records[0] != SummaryHeader(sweep_))
    throw DiagramError(where,
                       "--resume: the summary's header is not this sweep's; refusing to mix");
  const long total = sweep_.total_runs();
  for (size_t i = 1; i < records.size(); ++i) {
    const long run = SummaryRowRun(records[i]);
    if (run < 0 || run >= total || !expected_(run))
      throw DiagramError({summary_path, static_cast<int>(i + 1), 1},
                         "--resume: a row that is not a run of this sweep");
    Keep(run, {records[i], ""});
    last_loaded_ = std::max(last_loaded_, run);
  }
  for (const std::string& m : CsvRecords(ReadWhole(Join(dir_, "messages.csv")))) {
    const long run = SummaryRowRun(m);
    if (run >= 0 && rows_.count(run)) rows_[run].message = m;
  }
}

void SweepOutput::Begin() {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw DiagramError(
        {}, "cannot create output directory '" + dir_ + "'" + (ec ? ": " + ec.message() : ""));
  // A resumed summary is rewritten beside the old one, which stays until the new one holds all
  // its rows (ReplaceOldSummary): the rows loaded after a gap wait in memory for the runs that
  // fill it, and a process killed meanwhile must not take them with it.
  replacing_ = last_loaded_ >= 0;
  const std::string suffix = replacing_ ? kNewSuffix : "";
  summary_.open(Join(dir_, "summary.csv") + suffix, std::ios::binary | std::ios::trunc);
  messages_.open(Join(dir_, "messages.csv") + suffix, std::ios::binary | std::ios::trunc);
  if (!summary_ || !messages_) throw DiagramError({}, "cannot write the summary in '" + dir_ + "'");
  summary_ << SummaryHeader(sweep_);
  messages_ << "run,status,message\n";
  WriteReady();
}

void SweepOutput::Flush() {
  summary_.flush();
  messages_.flush();
  if (!summary_ || !messages_)
    throw std::runtime_error("cannot write the summary in '" + dir_ + "'");
  unflushed_ = false;
}

void SweepOutput::ReplaceOldSummary() {
  Flush();
  // The messages first: killed between the two renames, the old summary keeps its messages.
  for (const char* name : {"messages.csv", "summary.csv"}) {
    std::error_code ec;
    std::filesystem::rename(Join(dir_, name) + kNewSuffix, Join(dir_, name), ec);
    if (ec) throw std::runtime_error("cannot replace '" + Join(dir_, name) + "': " + ec.message());
  }
  replacing_ = false;
}

bool SweepOutput::Done(long run) const {
  // Every run before next_ that this process carries out has been written.
  return run < next_ ? expected_(run) : rows_.count(run) > 0;
}

void SweepOutput::Keep(long run, Rows rows) {
  if (!Done(run)) ++done_count_;
  rows_[run] = std::move(rows);
}

void SweepOutput::NoteFiles(const std::vector<std::string>& files) {
  for (const std::string& f : files)
    if (std::find(inputs_.begin(), inputs_.end(), f) == inputs_.end() &&
        !std::binary_search(extra_.begin(), extra_.end(), f))
      extra_.insert(std::upper_bound(extra_.begin(), extra_.end(), f), f);
}

void SweepOutput::WriteDigests(const std::vector<std::string>& files) {
  std::vector<std::string> first;  // `files` may be inputs_ itself
  for (const std::string& f : files)
    if (std::find(first.begin(), first.end(), f) == first.end()) first.push_back(f);
  std::vector<std::string> known = std::move(inputs_);
  known.insert(known.end(), extra_.begin(), extra_.end());
  inputs_ = std::move(first);
  extra_.clear();
  NoteFiles(known);
  std::vector<std::string> all = inputs_;
  all.insert(all.end(), extra_.begin(), extra_.end());
  WriteInputDigests(dir_, sweep_.path, all);
}

void SweepOutput::NoteRunFiles(const std::vector<std::string>& files) {
  if (files.empty()) return;
  const size_t known = inputs_.size() + extra_.size();
  NoteFiles(files);
  if (inputs_.size() + extra_.size() != known) WriteDigests(inputs_);
}

void SweepOutput::Add(const RunResult& r) {
  NoteRunFiles(r.files_read);
  if (r.kept) r.kept->WriteCsv(Join(Join(dir_, "runs"), std::to_string(r.run)));
  Keep(r.run, {SummaryRow(sweep_, r), MessageRow(r)});
  WriteReady();
}

void SweepOutput::AddRows(long run, std::string summary, std::string message,
                          const std::vector<std::string>& files_read) {
  NoteRunFiles(files_read);
  Keep(run, {std::move(summary), std::move(message)});
  WriteReady();
}

void SweepOutput::WriteRows(const Rows& rows) {
  summary_ << rows.summary;
  messages_ << rows.message;
}

void SweepOutput::WriteReady() {
  const long total = sweep_.total_runs();
  bool wrote = false;
  while (next_ < total) {
    auto it = rows_.find(next_);
    if (it != rows_.end()) {
      WriteRows(it->second);
      rows_.erase(it);
      wrote = true;
    } else if (expected_(next_)) {
      break;
    }
    ++next_;
  }
  if (replacing_ && next_ > last_loaded_) {
    ReplaceOldSummary();
    return;
  }
  unflushed_ = unflushed_ || wrote;
  FlushIfDue();
}

void SweepOutput::FlushIfDue() {
  // Flushed at most every 50 ms (and by Finish): two write calls per run were most of the
  // calling thread's work, which on a machine with as many workers as cores takes a core from
  // a worker. A kill between flushes loses rows done but not written; --resume runs them again.
  // The sweep's calling thread also calls this on every wake-up (at least every 100 ms), so a
  // row written just after a flush reaches the file then, not only with the next run's row.
  if (!unflushed_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_flush_ <= std::chrono::milliseconds(50)) return;
  last_flush_ = now;
  Flush();
}

void SweepOutput::Finish() {
  for (const auto& [run, rows] : rows_) WriteRows(rows);
  rows_.clear();
  if (replacing_) ReplaceOldSummary();  // interrupted before the gaps: still every old row
  summary_.close();
  messages_.close();
  if (!summary_ || !messages_)
    throw std::runtime_error("cannot write the summary in '" + dir_ + "'");
}

void WriteInputDigests(const std::string& dir, const std::string& sweep_path,
                       const std::vector<std::string>& files) {
  std::string text = Sha256OfFile(sweep_path) + "  " + sweep_path + "\n";
  for (const std::string& f : files) text += Sha256OfFile(f) + "  " + f + "\n";
  std::ofstream out(Join(dir, "inputs.sha256"), std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("cannot write '" + Join(dir, "inputs.sha256") + "'");
}

std::vector<std::string> CheckInputDigests(const std::string& dir, const std::string& sweep_path) {
  const std::string path = Join(dir, "inputs.sha256");
  const SourceLoc where{path, 0, 0};
  std::ifstream in(path);
  if (!in)
    throw DiagramError({Join(dir, "summary.csv"), 0, 0},
                       "--resume: no inputs.sha256 beside the summary; cannot tell which inputs "
                       "made it, refusing to mix");
  std::string line;
  int n = 0;
  std::vector<std::string> files;
  while (std::getline(in, line)) {
    ++n;
    const size_t sep = line.find("  ");
    if (sep != 64) throw DiagramError({path, n, 1}, "--resume: not a 'DIGEST  PATH' line");
    const std::string digest = line.substr(0, 64), file = line.substr(66);
    // The sweep file is compared by contents whatever path names it now.
    const std::string now_path = n == 1 ? sweep_path : file;
    std::string now;
    try {
      now = Sha256OfFile(now_path);
    } catch (const std::runtime_error&) {
      now = "missing";
    }
    if (now != digest)
      throw DiagramError({path, n, 67}, "--resume: '" + now_path +
                                            "' is not what the summary was made from (its "
                                            "SHA-256 differs); refusing to mix results");
    if (n > 1) files.push_back(file);
  }
  if (n == 0) throw DiagramError(where, "--resume: inputs.sha256 is empty");
  return files;
}

}  // namespace wiresim
