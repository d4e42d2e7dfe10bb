// A YAML parser's events into the located tree of engine/yaml_tree.h: shared by the two parsers
// of engine/yaml_parsers.h, so that both build exactly the same nodes.
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/yaml_tree.h"

namespace wiresim {

// Aliases copy the anchored tree: a file of a few lines can expand to billions of nodes (an
// "alias bomb"), or, through a chain of anchors each holding an alias to the last, nest far
// deeper than yaml-cpp's depth guard allows for what is written out. Both are bounded.
inline constexpr size_t kMaxAliasNodes = 1000000;
inline constexpr int kMaxHeight = 1000;

// Builds a YNode tree from a parser's events with an explicit stack, so that deep nesting costs
// heap, not C++ stack. Positions are 1-based; an anchor is a name ("" for none).
class TreeBuilder {
 public:
  explicit TreeBuilder(const std::string& file) : file_(YNode::InternFileName(file)) {}

  YNode TakeRoot() { return root_ ? std::move(*root_) : Node(YNode::Kind::kNull, 1, 1); }

  void OnNull(int line, int column, const std::string& anchor) {
    Add(Node(YNode::Kind::kNull, line, column), anchor);
  }
  void OnAlias(int line, int column, const std::string& anchor) {
    auto it = anchors_.find(anchor);
    if (it == anchors_.end()) throw DiagramError(Loc(line, column), "unknown alias");
    const Anchored& a = it->second;
    alias_nodes_ += a.count;
    if (alias_nodes_ > kMaxAliasNodes)
      throw DiagramError(Loc(line, column), "YAML aliases expand to more than " +
                                                std::to_string(kMaxAliasNodes) + " nodes");
    if (static_cast<int>(stack_.size()) + a.height > kMaxHeight)
      throw DiagramError(Loc(line, column), "YAML nested too deeply through aliases (more than " +
                                                std::to_string(kMaxHeight) + " levels)");
    Add(a.node, "", a.count, a.height);
  }
  void OnScalar(int line, int column, bool quoted, const std::string& anchor, std::string value) {
    bool plain_null = !quoted && (value == "~" || value == "null" || value == "Null" ||
                                  value == "NULL" || value.empty());
    if (plain_null && !InKeyPosition()) {
      OnNull(line, column, anchor);
      return;
    }
    if (!quoted && anchor.empty() && AddToCompactList(line, column, value)) return;
    YNode node = Node(YNode::Kind::kScalar, line, column);
    node.set_scalar(std::move(value), quoted);
    Add(std::move(node), anchor);
  }
  void OnSequenceStart(int line, int column, const std::string& anchor) {
    stack_.push_back({Node(YNode::Kind::kSequence, line, column), anchor, std::nullopt});
  }
  void OnMapStart(int line, int column, const std::string& anchor) {
    stack_.push_back({Node(YNode::Kind::kMapping, line, column), anchor, std::nullopt});
  }
  void OnCollectionEnd() { Close(); }

 private:
  struct Open {
    YNode node;
    std::string anchor;
    std::optional<YNode> pending_key;  // mappings: a key waiting for its value
    // Mappings of more than kScannedKeys keys: the line of each key so far. YNode::FindKey is a
    // linear scan, which made the duplicate check quadratic (minutes for a file of 100,000
    // blocks); a map for every mapping cost more than the rest of a small block's node.
    std::unordered_map<std::string, int> key_lines = {};
    // Sequences whose items so far are all plain scalars: those items, compactly.
    std::shared_ptr<ScalarList> compact = nullptr;
    size_t count = 1;  // nodes in this subtree so far
    int height = 1;    // levels in this subtree so far
  };
  struct Anchored {
    YNode node;
    size_t count;
    int height;
  };

  YNode Node(YNode::Kind kind, int line, int column) const {
    return YNode::Make(kind, file_, line, column);
  }
  SourceLoc Loc(int line, int column) const {
    return {file_ != nullptr ? *file_ : std::string(), line, column};
  }

  bool InKeyPosition() const {
    return !stack_.empty() && stack_.back().node.is_mapping() && !stack_.back().pending_key;
  }

  // A plain scalar in a sequence that holds only plain scalars so far joins its compact list.
  bool AddToCompactList(int line, int column, const std::string& value) {
    if (stack_.empty() || !stack_.back().node.is_sequence()) return false;
    Open& top = stack_.back();
    constexpr size_t kMaxTextBytes = 1u << 31;  // ScalarList's offsets are 32-bit
    if (top.node.size() > 0 && top.compact == nullptr) return false;
    if (top.compact == nullptr) top.compact = std::make_shared<ScalarList>();
    if (top.compact->text_bytes() + value.size() >= kMaxTextBytes) {
      FlushCompact(top);
      return false;
    }
    top.compact->Add(value, line, column);
    top.count += 1;
    top.height = std::max(top.height, 2);
    return true;
  }

  // The compact items of `open` become nodes: an item that is not a plain scalar follows.
  void FlushCompact(Open& open) {
    if (open.compact == nullptr) return;
    std::shared_ptr<ScalarList> list = std::move(open.compact);
    open.compact = nullptr;
    for (size_t i = 0; i < list->size(); ++i) {
      YNode item = Node(YNode::Kind::kScalar, list->line(i), list->column(i));
      item.set_scalar(std::string(list->text(i)), false);
      open.node.Append(std::move(item));
    }
  }

  void Close() {
    Open top = std::move(stack_.back());
    stack_.pop_back();
    if (top.compact != nullptr) top.node.SetCompact(std::move(top.compact));
    Add(std::move(top.node), top.anchor, top.count, top.height);
  }

  // `count` and `height` describe `node`'s subtree (1 and 1 for a scalar).
  void Add(YNode node, const std::string& anchor, size_t count = 1, int height = 1) {
    if (!anchor.empty()) anchors_[anchor] = {node, count, height};
    if (stack_.empty()) {
      root_ = std::move(node);
      return;
    }
    Open& top = stack_.back();
    top.count += count;
    top.height = std::max(top.height, height + 1);
    if (top.node.is_sequence()) {
      FlushCompact(top);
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
      if (const int first = FirstLineOfKey(top, node); first > 0) {
        throw DiagramError(node.loc(), "duplicate key '" + Excerpt(node.scalar()) +
                                           "' (first defined at line " + std::to_string(first) +
                                           ")");
      }
      top.pending_key = std::move(node);
      return;
    }
    top.node.Insert(std::move(*top.pending_key), std::move(node));
    top.pending_key.reset();
  }

  // The line where the mapping `open` already has `key`, or 0 (and `key` is noted).
  static int FirstLineOfKey(Open& open, const YNode& key) {
    constexpr size_t kScannedKeys = 8;
    const std::vector<YNode>& keys = open.node.keys();
    if (keys.size() < kScannedKeys) {
      for (const YNode& k : keys)
        if (k.scalar() == key.scalar()) return k.line();
      return 0;
    }
    if (open.key_lines.empty())
      for (const YNode& k : keys) open.key_lines.emplace(k.scalar(), k.line());
    auto [first, is_new] = open.key_lines.emplace(key.scalar(), key.line());
    return is_new ? 0 : first->second;
  }

  const std::string* file_;
  std::vector<Open> stack_;
  std::optional<YNode> root_;
  std::unordered_map<std::string, Anchored> anchors_;
  size_t alias_nodes_ = 0;  // nodes copied by aliases so far
};

}  // namespace wiresim
