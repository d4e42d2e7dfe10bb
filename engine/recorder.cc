#include "engine/recorder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "engine/evaluator.h"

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

Recorder::Recorder(const CompiledDiagram& cd, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw DiagramError({}, "cannot create output directory '" + dir +
                               "': " + (ec ? ec.message() : "a file of that name exists"));
  for (size_t b = 0; b < cd.flat.blocks.size(); ++b) {
    const Block& block = *cd.flat.blocks[b].block;
    if (!block.records_inputs()) continue;
    std::string path = (std::filesystem::path(dir) / (cd.flat.blocks[b].name + ".csv")).string();
    int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw DiagramError({}, "cannot write '" + path + "': " + std::strerror(errno));
    File f{static_cast<int>(b), block.record_decimation(), fd, "", path};
    std::vector<std::string> names = ColumnNames(cd, static_cast<int>(b));
    for (size_t k = 0; k < names.size(); ++k) f.buffer += (k ? "," : "") + names[k];
    f.buffer += '\n';
    files_.push_back(std::move(f));
    paths_.push_back(path);
  }
  // A header that cannot be written (a full disk, a file that is /dev/full) is known before the
  // run: a DiagramError, as for a file that cannot be opened (it escaped the CLI's handler).
  try {
    Flush();
  } catch (const std::runtime_error& e) {
    for (File& f : files_) ::close(f.fd);
    throw DiagramError({}, e.what());
  }
  last_flush_ = std::chrono::steady_clock::now();
}

Recorder::~Recorder() {
  for (File& f : files_) {
    try {
      WriteOut(f);
    } catch (...) {
      // Destruction after an error: the error was reported already.
    }
    ::close(f.fd);
  }
}

void Recorder::Record(const Evaluator& ev, double t, long grid_index, bool force) {
  for (File& f : files_) {
    if (!force && grid_index % f.decimation != 0) continue;
    if (t <= f.last_time) continue;  // never two rows at one instant
    f.last_time = t;
    AppendNumber(f.buffer, t);
    const Block& b = *ev.diagram().flat.blocks[f.block].block;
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

void Recorder::WriteOut(File& f) {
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
