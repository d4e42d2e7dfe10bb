#include "engine/yaml_tree.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <sstream>
#include <unordered_map>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

namespace wiresim {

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

YNode YNode::Scalar(std::string value, bool quoted, SourceLoc loc) {
  YNode n;
  n.kind_ = Kind::kScalar;
  n.scalar_ = std::move(value);
  n.quoted_ = quoted;
  n.loc_ = std::move(loc);
  return n;
}
YNode YNode::Null(SourceLoc loc) {
  YNode n;
  n.loc_ = std::move(loc);
  return n;
}
YNode YNode::Sequence(SourceLoc loc) {
  YNode n;
  n.kind_ = Kind::kSequence;
  n.loc_ = std::move(loc);
  return n;
}
YNode YNode::Mapping(SourceLoc loc) {
  YNode n;
  n.kind_ = Kind::kMapping;
  n.loc_ = std::move(loc);
  return n;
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

namespace {

// Aliases copy the anchored tree: a file of a few lines can expand to billions of nodes (an
// "alias bomb"), or, through a chain of anchors each holding an alias to the last, nest far
// deeper than yaml-cpp's depth guard allows for what is written out. Both are bounded.
constexpr size_t kMaxAliasNodes = 1000000;
constexpr int kMaxHeight = 1000;

// Builds a YNode tree from yaml-cpp's events with an explicit stack, so that deep nesting costs
// heap, not C++ stack.
class TreeBuilder : public YAML::EventHandler {
 public:
  explicit TreeBuilder(std::string file) : file_(std::move(file)) {}

  YNode TakeRoot() { return root_ ? std::move(*root_) : YNode::Null({file_, 1, 1}); }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Add(YNode::Null(Loc(mark)), anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto it = anchors_.find(anchor);
    if (it == anchors_.end()) throw DiagramError(Loc(mark), "unknown alias");
    const Anchored& a = it->second;
    alias_nodes_ += a.count;
    if (alias_nodes_ > kMaxAliasNodes)
      throw DiagramError(Loc(mark), "YAML aliases expand to more than " +
                                        std::to_string(kMaxAliasNodes) + " nodes");
    if (static_cast<int>(stack_.size()) + a.height > kMaxHeight)
      throw DiagramError(Loc(mark), "YAML nested too deeply through aliases (more than " +
                                        std::to_string(kMaxHeight) + " levels)");
    Add(a.node, 0, a.count, a.height);
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    // yaml-cpp tags non-plain scalars (quoted, literal, folded) with "!".
    bool quoted = tag == "!";
    bool plain_null = !quoted && (value == "~" || value == "null" || value == "Null" ||
                                  value == "NULL" || value.empty());
    if (plain_null && !InKeyPosition()) {
      Add(YNode::Null(Loc(mark)), anchor);
      return;
    }
    Add(YNode::Scalar(value, quoted, Loc(mark)), anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    stack_.push_back({YNode::Sequence(Loc(mark)), anchor, std::nullopt});
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    stack_.push_back({YNode::Mapping(Loc(mark)), anchor, std::nullopt});
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Open {
    YNode node;
    YAML::anchor_t anchor;
    std::optional<YNode> pending_key;  // mappings: a key waiting for its value
    // Mappings: the line of each key so far. YNode::FindKey is a linear scan, which made the
    // duplicate check quadratic (minutes for a file of 100,000 blocks).
    std::unordered_map<std::string, int> key_lines = {};
    size_t count = 1;  // nodes in this subtree so far
    int height = 1;    // levels in this subtree so far
  };
  struct Anchored {
    YNode node;
    size_t count;
    int height;
  };

  SourceLoc Loc(const YAML::Mark& m) const { return {file_, m.line + 1, m.column + 1}; }

  bool InKeyPosition() const {
    return !stack_.empty() && stack_.back().node.is_mapping() && !stack_.back().pending_key;
  }

  void Close() {
    Open top = std::move(stack_.back());
    stack_.pop_back();
    Add(std::move(top.node), top.anchor, top.count, top.height);
  }

  // `count` and `height` describe `node`'s subtree (1 and 1 for a scalar).
  void Add(YNode node, YAML::anchor_t anchor, size_t count = 1, int height = 1) {
    if (anchor != 0) anchors_[anchor] = {node, count, height};
    if (stack_.empty()) {
      root_ = std::move(node);
      return;
    }
    Open& top = stack_.back();
    top.count += count;
    top.height = std::max(top.height, height + 1);
    if (top.node.is_sequence()) {
      top.node.Append(std::move(node));
      return;
    }
    if (!top.pending_key) {
      if (!node.is_scalar())
        throw DiagramError(node.loc(),
                           "a mapping key must be a plain name, not " + node.KindName());
      // YAML 1.1's merge key: yaml-cpp passes it on as a key named "<<", which then read as a
      // parameter or "has no 'type'". wiresim does not merge mappings.
      if (node.scalar() == "<<" && !node.quoted())
        throw DiagramError(node.loc(),
                           "merge keys ('<<') are not supported: write the keys out in full");
      auto [first, is_new] = top.key_lines.emplace(node.scalar(), node.loc().line);
      if (!is_new) {
        throw DiagramError(node.loc(), "duplicate key '" + Excerpt(node.scalar()) +
                                           "' (first defined at line " +
                                           std::to_string(first->second) + ")");
      }
      top.pending_key = std::move(node);
      return;
    }
    top.node.Insert(std::move(*top.pending_key), std::move(node));
    top.pending_key.reset();
  }

  std::string file_;
  std::vector<Open> stack_;
  std::optional<YNode> root_;
  std::map<YAML::anchor_t, Anchored> anchors_;
  size_t alias_nodes_ = 0;  // nodes copied by aliases so far
};

}  // namespace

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

namespace {

// The line and column (1-based) of byte `pos` of `text`.
SourceLoc LocOfByte(const std::string& text, size_t pos, const std::string& file_name) {
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {file_name, line, static_cast<int>(pos - line_start) + 1};
}

// A NUL byte is never YAML; yaml-cpp would print the text around it raw.
void RejectNulBytes(const std::string& text, const std::string& file_name) {
  size_t nul = text.find('\0');
  if (nul != std::string::npos)
    throw DiagramError(LocOfByte(text, nul, file_name),
                       "the file holds a NUL byte: not a text file (a binary file, or UTF-16?)");
}

// The first line at or before `last_line` whose indentation holds a tab, or 0. yaml-cpp reports
// a tab in the indentation as "illegal map value" or worse, lines later.
int LineWithTabIndentation(const std::string& text, int last_line) {
  int line = 1;
  size_t start = 0;
  while (start <= text.size() && line <= last_line) {
    size_t i = start;
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) {
      if (text[i] == '\t') return line;
      ++i;
    }
    size_t end = text.find('\n', start);
    if (end == std::string::npos) break;
    start = end + 1;
    ++line;
  }
  return 0;
}

// yaml-cpp's messages, in wiresim's words where it has a better one.
DiagramError YamlError(const YAML::Exception& e, const std::string& text,
                       const std::string& file_name) {
  SourceLoc loc{file_name, e.mark.is_null() ? 1 : e.mark.line + 1,
                e.mark.is_null() ? 1 : e.mark.column + 1};
  if (int tab_line = LineWithTabIndentation(text, loc.line); tab_line > 0)
    return DiagramError({file_name, tab_line, 1},
                        "a tab in the indentation: YAML indents with spaces only");
  return DiagramError(loc, "malformed YAML: " + e.msg);
}

}  // namespace

YNode ParseYaml(const std::string& text, const std::string& file_name) {
  RejectNulBytes(text, file_name);
  std::istringstream in(text);
  TreeBuilder builder(file_name);
  try {
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(builder)) return YNode::Null({file_name, 1, 1});
    YNode root = builder.TakeRoot();
    TreeBuilder extra(file_name);
    if (parser.HandleNextDocument(extra))
      throw DiagramError({file_name, 1, 1}, "a diagram file holds one YAML document, not several");
    return root;
  } catch (const YAML::DeepRecursion& e) {
    throw DiagramError(
        {file_name, e.mark.line + 1, e.mark.column + 1},
        "YAML nested too deeply (more than " + std::to_string(e.depth()) + " levels)");
  } catch (const YAML::Exception& e) {
    throw YamlError(e, text, file_name);
  }
}

YNode ParseYamlFile(const std::string& path, const SourceLoc& referenced_from) {
  return ParseYaml(ReadDiagramText(path, referenced_from), path);
}

}  // namespace wiresim
