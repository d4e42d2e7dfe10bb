#include "engine/recorder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

#include "engine/evaluator.h"
#include "engine/non_finite_signal.h"

namespace wiresim {

namespace {

void AppendNumber(std::string& out, double x) {
  char buf[40];
  if (std::isnan(x)) {
    out += "nan";
    return;
  }
  if (std::isinf(x)) {
    out += x > 0 ? "inf" : "-inf";
    return;
  }
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, res.ptr);
}

// Names that differ only in case are one file on macOS and Windows: refused everywhere, so
// that a diagram writes the same files on every system.
void CheckCaseCollision(std::map<std::string, const FlatBlock*>& seen, const FlatBlock& fb) {
  std::string folded = fb.name;
  for (char& c : folded) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto [it, is_new] = seen.emplace(folded, &fb);
  if (!is_new)
    throw DiagramError(fb.loc, "Scopes '" + it->second->name + "' and '" + fb.name +
                                   "' would write files whose names differ only in case (" +
                                   fb.name +
                                   ".csv), which are one file on macOS and Windows; "
                                   "rename one");
}

}  // namespace

std::vector<std::string> Recorder::ColumnNames(const CompiledDiagram& cd, int block) {
  std::vector<std::string> names{"time"};
  const Block& b = *cd.flat.blocks[block].block;
  for (const InputPort& p : b.inputs()) {
    if (p.width == 1) {
      names.push_back(p.name);
    } else {
      for (int k = 1; k <= p.width; ++k) names.push_back(p.name + "[" + std::to_string(k) + "]");
    }
  }
  return names;
}

Recorder::Recorder(const CompiledDiagram& cd, const std::string& dir)
    : lock_(OutputFolderLock::Acquire(dir)), staged_(lock_) {
  try {
    OpenFiles(cd);
    // A header that cannot be written (a full disk, a file size limit) is known before the
    // run: a DiagramError, as for a file that cannot be opened.
    Flush();
  } catch (const std::runtime_error& e) {
    CloseFiles();
    staged_.Discard();
    if (dynamic_cast<const DiagramError*>(&e) != nullptr) throw;
    throw DiagramError({}, e.what());
  }
  last_flush_ = std::chrono::steady_clock::now();
}

void Recorder::CheckScopeNames(const CompiledDiagram& cd) {
  std::map<std::string, const FlatBlock*> seen;
  for (const FlatBlock& fb : cd.flat.blocks)
    if (fb.block->records_inputs()) CheckCaseCollision(seen, fb);
}

void Recorder::OpenFiles(const CompiledDiagram& cd) {
  CheckScopeNames(cd);
  for (size_t b = 0; b < cd.flat.blocks.size(); ++b) {
    const FlatBlock& fb = cd.flat.blocks[b];
    const Block& block = *fb.block;
    if (!block.records_inputs()) continue;
    int fd = staged_.Open(fb.name + ".csv");
    File f{static_cast<int>(b), block.record_decimation(), fd, "",
           staged_.final_path(files_.size())};
    std::vector<std::string> names = ColumnNames(cd, static_cast<int>(b));
    for (size_t k = 0; k < names.size(); ++k) f.buffer += (k ? "," : "") + names[k];
    f.buffer += '\n';
    files_.push_back(std::move(f));
    paths_.push_back(files_.back().path);
  }
}

void Recorder::CloseFiles() {
  for (File& f : files_) {
    if (f.fd >= 0) ::close(f.fd);
    f.fd = -1;
  }
}

void Recorder::Finish() {
  if (finished_) return;
  finished_ = true;
  std::string error;
  for (File& f : files_) {
    try {
      WriteOut(f);
    } catch (const std::runtime_error& e) {
      if (error.empty()) error = e.what();
    }
  }
  CloseFiles();
  std::string rename_error = staged_.Commit();
  if (error.empty()) error = rename_error;
  if (!error.empty()) throw std::runtime_error(error);
}

Recorder::~Recorder() {
  try {
    Finish();
  } catch (const std::exception& e) {
    // A write error was most likely reported already by the run; a rename error was not.
    std::fprintf(stderr, "wiresim: error: %s\n", e.what());
  }
}

void Recorder::Record(const Evaluator& ev, double t, long grid_index, bool force) {
  for (File& f : files_) {
    if (!force && grid_index % f.decimation != 0) continue;
    if (t <= f.last_time) continue;  // never two rows at one instant
    const Block& b = *ev.diagram().flat.blocks[f.block].block;
    CheckFinite(ev, f.block, t);
    f.last_time = t;
    AppendNumber(f.buffer, t);
    for (size_t i = 0; i < b.inputs().size(); ++i) {
      for (double v : ev.input(f.block, static_cast<int>(i))) {
        f.buffer += ',';
        AppendNumber(f.buffer, v);
      }
    }
    f.buffer += '\n';
    if (f.buffer.size() > (1 << 16)) WriteOut(f);
  }
}

// A NaN or an infinity is not a result: the run fails at this instant (exit 1) with the rows
// before it kept, rather than write it into the CSV as if it were one.
void Recorder::CheckFinite(const Evaluator& ev, int block, double t) {
  const size_t inputs = ev.diagram().flat.blocks[block].block->inputs().size();
  for (size_t i = 0; i < inputs; ++i)
    for (double v : ev.input(block, static_cast<int>(i)))
      if (!std::isfinite(v))
        throw SimulationError(t, DescribeNonFiniteInput(ev, block, static_cast<int>(i)));
}

void Recorder::WriteOut(File& f) {
  if (f.fd < 0) return;
  size_t done = 0;
  while (done < f.buffer.size()) {
    ssize_t n = ::write(f.fd, f.buffer.data() + done, f.buffer.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      std::string why = std::strerror(errno);
      // A write cut short (a file size limit, a full disk) may have left part of a row: cut
      // the file back to the last whole row written, so that it holds only complete rows.
      size_t whole = done == 0 ? std::string::npos : f.buffer.rfind('\n', done - 1);
      size_t partial = done - (whole == std::string::npos ? 0 : whole + 1);
      off_t end = ::lseek(f.fd, 0, SEEK_CUR);
      if (partial > 0 && end >= static_cast<off_t>(partial)) {
        if (::ftruncate(f.fd, end - static_cast<off_t>(partial)) != 0) {
          // Nothing more to do: the error below is reported either way.
        }
      }
      f.buffer.clear();
      throw std::runtime_error("cannot write '" + f.path + "': " + why);
    }
    done += static_cast<size_t>(n);
  }
  f.buffer.clear();
}

void Recorder::Flush() {
  for (File& f : files_) WriteOut(f);
  last_flush_ = std::chrono::steady_clock::now();
}

void Recorder::FlushIfDue() {
  if (std::chrono::steady_clock::now() - last_flush_ > std::chrono::seconds(1)) Flush();
}

}  // namespace wiresim
