#include "engine/yaml_tree.h"

#include <algorithm>
#include <fstream>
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
    case Kind::kScalar:
      return "'" + scalar_ + "'";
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
      auto [first, is_new] = top.key_lines.emplace(node.scalar(), node.loc().line);
      if (!is_new) {
        throw DiagramError(node.loc(), "duplicate key '" + node.scalar() +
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

YNode ParseYaml(const std::string& text, const std::string& file_name) {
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
    SourceLoc loc{file_name, e.mark.is_null() ? 1 : e.mark.line + 1,
                  e.mark.is_null() ? 1 : e.mark.column + 1};
    throw DiagramError(loc, "malformed YAML: " + e.msg);
  }
}

YNode ParseYamlFile(const std::string& path, const SourceLoc& referenced_from) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DiagramError(referenced_from, "cannot open file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw DiagramError(referenced_from, "cannot read file '" + path + "'");
  return ParseYaml(text.str(), path);
}

}  // namespace wiresim
