#include "engine/sweep_merge.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "engine/diagnostics.h"
#include "engine/sweep_output.h"
#include "engine/sweep_runner.h"

namespace wiresim {

namespace {

namespace fs = std::filesystem;

std::string ReadWhole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// One row of the merged output, and the shard it came from.
struct MergedRow {
  std::string summary, message;
  size_t shard = 0;
};

void ReadShard(const SweepFile& sweep, const std::vector<std::string>& shards, size_t k,
               std::map<long, MergedRow>* rows) {
  const fs::path dir = shards[k];
  const std::string summary_path = (dir / "summary.csv").string();
  if (!fs::is_regular_file(summary_path))
    throw DiagramError({dir.string(), 0, 0}, "sweep-merge: no summary.csv in this directory");
  CheckInputDigests(dir.string(), sweep.path);
  std::vector<std::string> records = CsvRecords(ReadWhole(summary_path));
  if (records.empty() || records[0] != SummaryHeader(sweep))
    throw DiagramError({summary_path, 1, 1},
                       "sweep-merge: the header is not this sweep's; refusing to mix");
  std::map<long, std::string> messages;
  for (const std::string& m : CsvRecords(ReadWhole(dir / "messages.csv"))) {
    const long run = SummaryRowRun(m);
    if (run >= 0) messages[run] = m;
  }
  for (size_t i = 1; i < records.size(); ++i) {
    const long run = SummaryRowRun(records[i]);
    const SourceLoc where{summary_path, static_cast<int>(i + 1), 1};
    if (run < 0 || run >= sweep.total_runs())
      throw DiagramError(where, "sweep-merge: a row that is not a run of this sweep");
    auto [it, is_new] = rows->emplace(run, MergedRow{records[i], messages[run], k});
    if (!is_new)
      throw DiagramError(where, "sweep-merge: run " + std::to_string(run) + " is also in '" +
                                    shards[it->second.shard] + "'");
  }
}

// "3, 7, 8 and 12 more" for an error message.
std::string MissingRuns(const SweepFile& sweep, const std::map<long, MergedRow>& rows) {
  std::string list;
  long shown = 0, missing = 0;
  for (long i = 0; i < sweep.total_runs(); ++i) {
    if (rows.count(i)) continue;
    ++missing;
    if (shown < 10) list += (shown++ ? ", " : "") + std::to_string(i);
  }
  if (missing > shown) list += " and " + std::to_string(missing - shown) + " more";
  return std::to_string(missing) + " run" + (missing == 1 ? "" : "s") + " missing: " + list;
}

// The first shard's inputs.sha256, then the lines of the other shards' that it lacks: a data
// file only some runs name (a grid over FromFile's `file`) may be in some shards only. Every
// shard's digests were checked against the files as they are now, so a path has one digest.
std::string MergedDigests(const std::vector<std::string>& shard_dirs) {
  std::string text;
  std::set<std::string> lines;
  for (size_t k = 0; k < shard_dirs.size(); ++k) {
    std::istringstream in(ReadWhole(fs::path(shard_dirs[k]) / "inputs.sha256"));
    int n = 0;
    for (std::string line; std::getline(in, line);)
      if ((++n > 1 || k == 0) && lines.insert(line).second) text += line + "\n";
  }
  return text;
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

}  // namespace

long MergeSweepShards(const SweepFile& sweep, const std::vector<std::string>& shard_dirs,
                      const std::string& dir) {
  if (shard_dirs.empty()) throw DiagramError({}, "sweep-merge: no shard directory given");
  std::error_code ec;
  for (const std::string& s : shard_dirs)
    if (fs::equivalent(s, dir, ec))
      throw DiagramError({s, 0, 0}, "sweep-merge: the output directory is one of the shards");
  std::map<long, MergedRow> rows;
  for (size_t k = 0; k < shard_dirs.size(); ++k) ReadShard(sweep, shard_dirs, k, &rows);
  if (static_cast<long>(rows.size()) != sweep.total_runs())
    throw DiagramError({sweep.path, 0, 0},
                       "sweep-merge: " + MissingRuns(sweep, rows) +
                           " (merge once every shard has finished; a shard cut short finishes "
                           "with its command and --resume)");
  std::string summary = SummaryHeader(sweep), messages = "run,status,message\n";
  for (const auto& [run, row] : rows) {
    summary += row.summary;
    messages += row.message;
  }
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw std::runtime_error("cannot create directory '" + dir + "'");
  for (const std::string& s : shard_dirs) {
    const fs::path kept = fs::path(s) / "runs";
    if (fs::is_directory(kept))
      fs::copy(kept, fs::path(dir) / "runs",
               fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
  WriteFile(fs::path(dir) / "inputs.sha256", MergedDigests(shard_dirs));
  WriteFile(fs::path(dir) / "messages.csv", messages);
  WriteFile(fs::path(dir) / "summary.csv", summary);
  return static_cast<long>(rows.size());
}

}  // namespace wiresim
