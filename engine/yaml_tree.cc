#include "engine/yaml_tree.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <unordered_set>

#include "engine/yaml_parsers.h"

namespace wiresim {

YNode::YNode() = default;
YNode::~YNode() = default;
YNode::YNode(const YNode&) = default;
YNode::YNode(YNode&&) noexcept = default;
YNode& YNode::operator=(const YNode&) = default;
YNode& YNode::operator=(YNode&&) noexcept = default;

const std::string* YNode::InternFileName(const std::string& file) {
  if (file.empty()) return nullptr;
  // Never freed: a process reads a bounded number of files, and every node of every tree may
  // point here, including trees shared between threads (DiagramFileCache).
  static std::mutex mutex;
  static std::unordered_set<std::string>* names = new std::unordered_set<std::string>();
  std::lock_guard<std::mutex> lock(mutex);
  return &*names->insert(file).first;
}

const std::vector<YNode>& YNode::items() const {
  return compact_ != nullptr ? compact_->Expanded(file_) : items_;
}

size_t YNode::size() const { return compact_ != nullptr ? compact_->size() : items_.size(); }

YNode YNode::item(size_t i) const {
  if (compact_ == nullptr) return items_[i];
  YNode n = Make(Kind::kScalar, file_, compact_->line(i), compact_->column(i));
  n.scalar_ = std::string(compact_->text(i));
  return n;
}

void YNode::Append(YNode item) {
  if (compact_ != nullptr) {  // --set appending to a list read compactly
    items_ = compact_->Expanded(file_);
    compact_.reset();
  }
  items_.push_back(std::move(item));
}

void YNode::SetCompact(std::shared_ptr<const ScalarList> list) { compact_ = std::move(list); }

void ScalarList::Add(std::string_view text, int line, int column) {
  texts_ += text;
  ends_.push_back(static_cast<uint32_t>(texts_.size()));
  positions_.push_back({line, column});
}

const std::vector<YNode>& ScalarList::Expanded(const std::string* file) const {
  std::call_once(expand_once_, [&] {
    expanded_.reserve(size());
    for (size_t i = 0; i < size(); ++i) {
      expanded_.push_back(YNode::Make(YNode::Kind::kScalar, file, line(i), column(i)));
      expanded_.back().set_scalar(std::string(text(i)), false);
    }
  });
  return expanded_;
}

const YNode* YNode::Find(const std::string& key) const {
  for (size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i].scalar_ == key) return &items_[i];
  return nullptr;
}

const YNode* YNode::FindKey(const std::string& key) const {
  for (const YNode& k : keys_)
    if (k.scalar_ == key) return &k;
  return nullptr;
}

std::string YNode::KindName() const {
  switch (kind_) {
    case Kind::kNull:
      return "nothing";
    case Kind::kScalar: {
      std::string quoted = Excerpt(scalar_);  // built in place: GCC 12 warns on "'" + s + "'"
      quoted.insert(quoted.begin(), '\'');
      return quoted += '\'';
    }
    case Kind::kSequence:
      return "a list";
    case Kind::kMapping:
      return "a mapping";
  }
  return "?";
}

YNode YNode::Make(Kind kind, const std::string* file, int line, int column) {
  YNode n;
  n.kind_ = kind;
  n.file_ = file;
  n.line_ = line;
  n.column_ = column;
  return n;
}

YNode YNode::Scalar(std::string value, bool quoted, const SourceLoc& loc) {
  YNode n = Make(Kind::kScalar, InternFileName(loc.file), loc.line, loc.column);
  n.scalar_ = std::move(value);
  n.quoted_ = quoted;
  return n;
}
YNode YNode::Null(const SourceLoc& loc) {
  return Make(Kind::kNull, InternFileName(loc.file), loc.line, loc.column);
}
YNode YNode::Sequence(const SourceLoc& loc) {
  return Make(Kind::kSequence, InternFileName(loc.file), loc.line, loc.column);
}
YNode YNode::Mapping(const SourceLoc& loc) {
  return Make(Kind::kMapping, InternFileName(loc.file), loc.line, loc.column);
}

void YNode::Set(const YNode& key, YNode value) {
  for (size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i].scalar_ == key.scalar_) {
      items_[i] = std::move(value);
      return;
    }
  }
  Insert(key, std::move(value));
}

std::string ReadDiagramText(const std::string& path, const SourceLoc& referenced_from) {
  std::string quoted = Excerpt(path, 200);
  quoted.insert(quoted.begin(), '\'');
  quoted += '\'';
  // O_NONBLOCK: opening a FIFO would otherwise wait for a writer forever.
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0)
    throw DiagramError(referenced_from, "cannot open file " + quoted + ": " + std::strerror(errno));
  struct stat st;
  std::string problem;
  if (::fstat(fd, &st) != 0) {
    problem = std::strerror(errno);
  } else if (S_ISDIR(st.st_mode)) {
    problem = "it is a directory";
  } else if (!S_ISREG(st.st_mode)) {
    // /dev/zero, /dev/urandom, a FIFO, a socket: read forever, or block.
    problem = "it is not a regular file (a device, a FIFO or a socket)";
  } else if (static_cast<std::uintmax_t>(st.st_size) > kMaxFileBytes) {
    problem = "it is " + std::to_string(st.st_size) + " bytes; a diagram file may have at most " +
              std::to_string(kMaxFileBytes) + " (64 MiB)";
  }
  if (!problem.empty()) {
    ::close(fd);
    throw DiagramError(referenced_from, "cannot read file " + quoted + ": " + problem);
  }
  std::string text(static_cast<size_t>(st.st_size), '\0');
  size_t done = 0;
  while (done < text.size()) {
    ssize_t n = ::pread(fd, text.data() + done, text.size() - done, static_cast<off_t>(done));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) problem = std::strerror(errno);
    if (n <= 0) break;  // a file that shrank while read: what was there
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  if (!problem.empty())
    throw DiagramError(referenced_from, "cannot read file " + quoted + ": " + problem);
  text.resize(done);
  return text;
}

YNode ParseYaml(const std::string& text, const std::string& file_name) {
  if (std::optional<YNode> tree = ParseYamlFast(text, file_name)) return std::move(*tree);
  return ParseYamlWithYamlCpp(text, file_name);
}

YNode ParseYamlFile(const std::string& path, const SourceLoc& referenced_from) {
  return ParseYaml(ReadDiagramText(path, referenced_from), path);
}

}  // namespace wiresim
