// A YAML document as a tree that remembers where every node was written.
//
// yaml-cpp's own Node keeps no marks for keys and silently accepts duplicate keys, so the loader
// builds this tree from yaml-cpp's event stream instead: every node knows its file, line and
// column, a duplicated key is an error at the second occurrence, and quoted scalars are told
// apart from plain ones (a quoted "300" is text, a plain 300 a number).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/diagnostics.h"

namespace wiresim {

// A list of plain scalars (a list of numbers above all), stored as their texts and positions:
// about 12 bytes and the text per item instead of a YNode each (a 12 MB table needed 1.5 GB).
class ScalarList;

class YNode {
 public:
  enum class Kind : uint8_t { kNull, kScalar, kSequence, kMapping };

  YNode();
  ~YNode();
  YNode(const YNode&);
  YNode(YNode&&) noexcept;
  YNode& operator=(const YNode&);
  YNode& operator=(YNode&&) noexcept;

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::kNull; }
  bool is_scalar() const { return kind_ == Kind::kScalar; }
  bool is_sequence() const { return kind_ == Kind::kSequence; }
  bool is_mapping() const { return kind_ == Kind::kMapping; }
  // Nodes keep their file name interned (one copy per file, not one per node).
  SourceLoc loc() const { return {file_ != nullptr ? *file_ : std::string(), line_, column_}; }
  int line() const { return line_; }
  int column() const { return column_; }
  // The interned file name (InternFileName), for building nodes at the same place cheaply.
  const std::string* interned_file() const { return file_; }

  // Scalars.
  const std::string& scalar() const { return scalar_; }
  bool quoted() const { return quoted_; }  // written with quotes or a block style (| or >)

  // Sequences: the items.  Mappings: the values, in file order (keys in keys()).
  // A sequence of plain scalars is stored compactly; items() expands it on first use (once,
  // thread-safe). Code that walks long lists reads them through is_compact() and item() instead.
  const std::vector<YNode>& items() const;
  // Mappings: the keys, each a scalar node (so that it has a location).
  const std::vector<YNode>& keys() const { return keys_; }
  size_t size() const;
  // Sequences stored compactly: every item is a plain scalar; item(i) builds it.
  bool is_compact() const { return compact_ != nullptr; }
  YNode item(size_t i) const;
  // Calls f(const YNode&) for each item of a sequence, building compact items one at a time
  // (items() would keep a node per item).
  template <typename F>
  void ForEachItem(F&& f) const {
    if (compact_ == nullptr) {
      for (const YNode& n : items_) f(n);
      return;
    }
    for (size_t i = 0; i < size(); ++i) f(item(i));
  }
  // Mappings: the value under `key`, or nullptr.
  const YNode* Find(const std::string& key) const;
  const YNode* FindKey(const std::string& key) const;

  // Human name of the kind, for messages: "a number", "a list", "a mapping", "nothing".
  std::string KindName() const;

  // Builders (used by the parser and by --set).
  static YNode Scalar(std::string value, bool quoted, const SourceLoc& loc);
  static YNode Null(const SourceLoc& loc);
  static YNode Sequence(const SourceLoc& loc);
  static YNode Mapping(const SourceLoc& loc);
  // The same, with the file name already interned (InternFileName).
  static YNode Make(Kind kind, const std::string* file, int line, int column);
  void Append(YNode item);
  void Insert(YNode key, YNode value) {
    keys_.push_back(std::move(key));
    items_.push_back(std::move(value));
  }
  // Replaces the value under `key` (which must exist), or appends the pair.
  void Set(const YNode& key, YNode value);
  // The parser: a sequence with no items yet takes `list` as its items.
  void SetCompact(std::shared_ptr<const ScalarList> list);
  void set_scalar(std::string value, bool quoted) {
    scalar_ = std::move(value);
    quoted_ = quoted;
  }

  // One lasting copy of each file name, shared by every node that names it.
  static const std::string* InternFileName(const std::string& file);

 private:
  const std::string* file_ = nullptr;  // interned; null: no location
  int line_ = 0;
  int column_ = 0;
  Kind kind_ = Kind::kNull;
  bool quoted_ = false;
  std::string scalar_;
  std::vector<YNode> keys_;
  std::vector<YNode> items_;
  std::shared_ptr<const ScalarList> compact_;  // sequences of plain scalars
};

// The items of a compact sequence: each one's text and where it was written.
class ScalarList {
 public:
  void Add(std::string_view text, int line, int column);
  size_t size() const { return ends_.size(); }
  size_t text_bytes() const { return texts_.size(); }
  std::string_view text(size_t i) const {
    const uint32_t begin = i == 0 ? 0 : ends_[i - 1];
    return std::string_view(texts_).substr(begin, ends_[i] - begin);
  }
  int line(size_t i) const { return positions_[i].line; }
  int column(size_t i) const { return positions_[i].column; }
  // The items as nodes, built on first use.
  const std::vector<YNode>& Expanded(const std::string* file) const;

 private:
  struct Position {
    int line;
    int column;
  };
  std::string texts_;           // the items' texts, one after another
  std::vector<uint32_t> ends_;  // where each text ends in texts_
  std::vector<Position> positions_;
  mutable std::once_flag expand_once_;
  mutable std::vector<YNode> expanded_;
};

// Parses one YAML document. Errors (malformed YAML, duplicate keys, several documents) are
// DiagramErrors located in `file_name`. An empty document gives a null node.
YNode ParseYaml(const std::string& text, const std::string& file_name);

// The largest diagram file read (a larger one is an error before it is read).
constexpr std::uintmax_t kMaxFileBytes = 64u << 20;

// Reads a diagram file whole: a regular file of at most kMaxFileBytes. Anything else (missing,
// a directory, a device such as /dev/zero, a FIFO, a symlink loop, too big) is a DiagramError
// at `referenced_from` that says why.
std::string ReadDiagramText(const std::string& path, const SourceLoc& referenced_from);

// Reads and parses a file; a missing or unreadable file is a DiagramError at `referenced_from`.
YNode ParseYamlFile(const std::string& path, const SourceLoc& referenced_from);

}  // namespace wiresim
