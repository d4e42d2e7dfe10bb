// A YAML document as a tree that remembers where every node was written.
//
// yaml-cpp's own Node keeps no marks for keys and silently accepts duplicate keys, so the loader
// builds this tree from yaml-cpp's event stream instead: every node knows its file, line and
// column, a duplicated key is an error at the second occurrence, and quoted scalars are told
// apart from plain ones (a quoted "300" is text, a plain 300 a number).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/diagnostics.h"

namespace wiresim {

class YNode {
 public:
  enum class Kind { kNull, kScalar, kSequence, kMapping };

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::kNull; }
  bool is_scalar() const { return kind_ == Kind::kScalar; }
  bool is_sequence() const { return kind_ == Kind::kSequence; }
  bool is_mapping() const { return kind_ == Kind::kMapping; }
  const SourceLoc& loc() const { return loc_; }

  // Scalars.
  const std::string& scalar() const { return scalar_; }
  bool quoted() const { return quoted_; }  // written with quotes or a block style (| or >)

  // Sequences: the items.  Mappings: the values, in file order (keys in keys()).
  const std::vector<YNode>& items() const { return items_; }
  // Mappings: the keys, each a scalar node (so that it has a location).
  const std::vector<YNode>& keys() const { return keys_; }
  size_t size() const { return items_.size(); }
  // Mappings: the value under `key`, or nullptr.
  const YNode* Find(const std::string& key) const;
  const YNode* FindKey(const std::string& key) const;

  // Human name of the kind, for messages: "a number", "a list", "a mapping", "nothing".
  std::string KindName() const;

  // Builders (used by the parser and by --set).
  static YNode Scalar(std::string value, bool quoted, SourceLoc loc);
  static YNode Null(SourceLoc loc);
  static YNode Sequence(SourceLoc loc);
  static YNode Mapping(SourceLoc loc);
  void Append(YNode item) { items_.push_back(std::move(item)); }
  void Insert(YNode key, YNode value) {
    keys_.push_back(std::move(key));
    items_.push_back(std::move(value));
  }
  // Replaces the value under `key` (which must exist), or appends the pair.
  void Set(const YNode& key, YNode value);

 private:
  Kind kind_ = Kind::kNull;
  SourceLoc loc_;
  std::string scalar_;
  bool quoted_ = false;
  std::vector<YNode> keys_;
  std::vector<YNode> items_;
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
