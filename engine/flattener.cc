// Flattening: diagram files -> one list of leaf blocks and wires.
//
// Each file gets its own workspace, evaluated in order with the overrides its parent (or the
// command line) gives. Blocks are instantiated from the registry with evaluated parameters;
// Subsystem blocks recurse into their file with the prefix "name."; connections are resolved
// within the file that writes them, a subsystem's ports mapping onto its Inport and Outport
// blocks.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include "engine/block_registry.h"
#include "engine/compiler.h"
#include "engine/diagram_file.h"
#include "engine/diagram_file_cache.h"
#include "engine/expression.h"
#include "engine/structural_blocks.h"

namespace wiresim {

namespace {

// A value given from outside a file for one of its parameters.
struct ParamOverride {
  YNode value;
  const Workspace* workspace;  // evaluate in this workspace; nullptr: the file's own
  SourceLoc loc;               // of the override's name, for "no such parameter"
  bool used = false;
  bool varies = false;  // a partial flatten (re-binding): the value may differ from the compiled
};

// A block parameter set from the command line: "block.param" or deeper through subsystems.
struct BlockOverride {
  std::string path;  // what remains after this file's block name: "param" or "inner.param"
  YNode value;
  SourceLoc loc;
  bool used = false;
  bool varies = false;
};

struct FileOverrides {
  std::map<std::string, ParamOverride> params;
  std::map<std::string, std::vector<BlockOverride>> blocks;  // by block name
};

// What a file looks like from the parent: its ports, by name, as flat block indices.
struct FilePorts {
  std::vector<std::pair<std::string, int>> inputs;   // Inport blocks
  std::vector<std::pair<std::string, int>> outputs;  // Outport blocks
};

// A name of this file's namespace: a leaf block, or a subsystem with its ports.
struct LocalEntity {
  int leaf = -1;
  FilePorts ports;
  std::string type;
  bool failed = false;  // its error is reported; connections to it are not checked
};

// Thrown by FindEntity for a connection to a block whose own error was reported: the
// connection's errors would only repeat it.
struct ConnectsFailedBlock {};

std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// True when an identifier of `node` (any scalar, any depth) is one of `names`: whether a value
// can depend on them. It over-approximates (a text that merely looks like a name counts), which
// only makes a re-binding re-instantiate one block too many.
bool MentionsAny(const YNode& node, const std::set<std::string>& names) {
  if (names.empty()) return false;
  if (node.is_scalar()) {
    const std::string& text = node.scalar();
    auto is_start = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
    auto is_part = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (size_t i = 0; i < text.size();) {
      if (!is_start(text[i])) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j < text.size() && is_part(text[j])) ++j;
      if (names.count(text.substr(i, j - i))) return true;
      i = j;
    }
    return false;
  }
  bool mentions = false;
  node.ForEachItem([&](const YNode& item) { mentions = mentions || MentionsAny(item, names); });
  return mentions;
}

// A parameter's default, parsed once per process: yaml-cpp's parser costs more than the rest
// of instantiating a small block, and a sweep's re-binding instantiates blocks once per run.
YNode ParsedDefault(const ParamSpec& spec) {
  static std::mutex mutex;
  static std::map<std::pair<std::string, std::string>, YNode> parsed;
  std::lock_guard<std::mutex> lock(mutex);
  auto key = std::make_pair(spec.name, spec.default_value);
  auto it = parsed.find(key);
  if (it == parsed.end())
    it = parsed.emplace(key, ParseYaml(spec.default_value, "<default of " + spec.name + ">")).first;
  return it->second;
}

// Room for `more` elements in `v`, growing it geometrically (many small subsystem files each
// reserving exactly would copy the vector once per file).
template <typename T>
void Reserve(std::vector<T>& v, size_t more) {
  if (v.capacity() < v.size() + more) v.reserve(std::max(v.size() + more, 2 * v.capacity()));
}

std::string Trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t");
  size_t e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

class Flattener {
 public:
  Flattener(FlatDiagram* out, const CompileOptions& options, ErrorCollector* errors)
      : out_(out), options_(options), errors_(errors) {}

  // The top-level file is open too: a subsystem naming it is a cycle.
  void OpenRoot(const std::string& canonical) { include_stack_.push_back(canonical); }

  FilePorts Instantiate(const std::string& path, const std::string& prefix, FileOverrides overrides,
                        const SourceLoc& ref, int depth, const SourceLoc& owner_loc) {
    if (depth > kMaxDepth)
      throw DiagramError(ref, "subsystems nested more than " + std::to_string(kMaxDepth) + " deep");
    files_.push_back(options_.file_cache
                         ? options_.file_cache->Load(path, ref)
                         : std::make_shared<const DiagramFile>(LoadDiagramFile(path, ref)));
    if (std::find(out_->files_read.begin(), out_->files_read.end(), path) == out_->files_read.end())
      out_->files_read.push_back(path);
    const DiagramFile& file = *files_.back();
    workspaces_.push_back(std::make_unique<Workspace>());
    Workspace& ws = *workspaces_.back();
    EvaluateWorkspace(file, overrides, ws);
    if (partial()) TaintWorkspace(file, overrides, ws);
    if (depth == 0) {
      out_->name = file.name;
      out_->path = path;
      out_->settings = ReadTopSettings(file, ws);
      for (const std::string& name : ws.names()) out_->parameters.push_back({name, *ws.Find(name)});
    }

    // Room for the file's blocks and wires at once: grown by doubling, a 100,000-block file's
    // vectors held up to three times their size while their elements moved.
    Reserve(out_->blocks, file.blocks.size());
    Reserve(out_->edges, file.connections.size());
    std::map<std::string, LocalEntity> local;
    FilePorts ports;
    for (const BlockEntry& entry : file.blocks) {
      std::vector<BlockOverride> block_sets;
      if (auto it = overrides.blocks.find(entry.name); it != overrides.blocks.end()) {
        for (BlockOverride& o : it->second) o.used = true;
        block_sets = it->second;
      }
      LocalEntity entity = CollectingErrors(file, entry, prefix, ws, block_sets, depth);
      if (entity.leaf < 0 && entity.type.empty()) continue;  // a partial flatten skipped it
      if (entity.leaf >= 0) {
        const FlatBlock& fb = out_->blocks[entity.leaf];
        if (fb.role == StructuralRole::kInport) ports.inputs.push_back({entry.name, entity.leaf});
        if (fb.role == StructuralRole::kOutport) ports.outputs.push_back({entry.name, entity.leaf});
        out_->blocks[entity.leaf].parent_loc = owner_loc;
      }
      local.emplace(entry.name, std::move(entity));
    }
    for (const auto& [name, list] : overrides.blocks)
      for (const BlockOverride& o : list)
        if (!o.used)
          throw DiagramError(o.loc,
                             "--set: '" + file.path + "' has no block '" + prefix + name + "'");

    if (!partial()) {
      for (const ConnectionEntry& c : file.connections) {
        try {
          AddConnection(c, local, prefix);
        } catch (const ConnectsFailedBlock&) {
        } catch (const DiagramErrors&) {
          throw;
        } catch (const DiagramError& e) {
          errors_->Add(e);
        }
      }
    }
    return ports;
  }

  // Every block's own errors are independent of the others': each is collected (up to 20, as
  // compilers do) and the block is left out, with the connections that name it.
  LocalEntity CollectingErrors(const DiagramFile& file, const BlockEntry& entry,
                               const std::string& prefix, const Workspace& ws,
                               const std::vector<BlockOverride>& sets, int depth) {
    const size_t errors_before = errors_->size();
    LocalEntity entity;
    try {
      entity = InstantiateBlock(file, entry, prefix, ws, sets, depth);
    } catch (const DiagramErrors&) {
      throw;
    } catch (const DiagramError& e) {
      errors_->Add(e);
      entity.type = entry.type;
    }
    // A subsystem with errors inside has ports missing: connections to it would only repeat.
    entity.failed = errors_->size() > errors_before;
    return entity;
  }

  // Parses a --set argument into the overrides of the top-level file.
  static void AddSet(const std::string& arg, FileOverrides* top) {
    SourceLoc loc{"--set " + arg, 0, 0};
    size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
      throw DiagramError(loc, "--set expects NAME=VALUE or BLOCK.PARAM=VALUE, got '" + arg + "'");
    std::string name = Trim(arg.substr(0, eq));
    YNode value = ParseYaml(arg.substr(eq + 1), "--set " + name);
    if (value.is_null()) throw DiagramError(loc, "--set " + name + ": the value is empty");
    AddOverride(name, std::move(value), loc, top);
  }

  // One override of the top-level file: NAME, BLOCK.PARAM or SUB.NAME.
  static void AddOverride(const std::string& name, YNode value, const SourceLoc& loc,
                          FileOverrides* top) {
    size_t dot = name.find('.');
    if (dot == std::string::npos) {
      if (!IsValidName(name)) throw DiagramError(loc, "--set: '" + name + "' is not a name");
      top->params[name] = {std::move(value), nullptr, loc};
    } else {
      top->blocks[name.substr(0, dot)].push_back({name.substr(dot + 1), std::move(value), loc});
    }
  }

  // A partial flatten: marks the top-level overrides whose names vary.
  static void MarkVarying(const std::set<std::string>& varying, FileOverrides* top) {
    for (auto& [name, o] : top->params) o.varies = varying.count(name) > 0;
    for (auto& [block, list] : top->blocks)
      for (BlockOverride& o : list) o.varies = varying.count(block + "." + o.path) > 0;
  }

 private:
  static constexpr int kMaxDepth = 2000;

  // The top file's settings, with the caller's overrides (a sweep's `simulation:`) key by key.
  SimulationSettings ReadTopSettings(const DiagramFile& file, const Workspace& ws) {
    const SourceLoc file_loc{file.path, 1, 1};
    if (options_.simulation == nullptr)
      return ReadSimulationSettings(file.simulation, ws, file_loc);
    YNode merged = file.simulation ? *file.simulation : YNode::Mapping(file_loc);
    for (size_t i = 0; i < options_.simulation->size(); ++i)
      merged.Set(options_.simulation->keys()[i], options_.simulation->items()[i]);
    return ReadSimulationSettings(&merged, ws, file_loc);
  }

  bool partial() const { return options_.varying != nullptr; }

  // A partial flatten: the names of `ws` whose values may differ from the compiled diagram's
  // (an override that varies, or an expression over such names), in the order defined.
  void TaintWorkspace(const DiagramFile& file, const FileOverrides& overrides,
                      const Workspace& ws) {
    std::set<std::string>& tainted = tainted_[&ws];
    if (file.parameters == nullptr) return;
    for (size_t i = 0; i < file.parameters->size(); ++i) {
      const std::string& name = file.parameters->keys()[i].scalar();
      auto it = overrides.params.find(name);
      // An override from a parent's mapping carries its taint from the parent's workspace; one
      // from the command line (or a sweep) is evaluated here, over the names before it.
      const bool from_parent = it != overrides.params.end() && it->second.workspace != nullptr;
      const YNode& node =
          it != overrides.params.end() ? it->second.value : file.parameters->items()[i];
      if ((it != overrides.params.end() && it->second.varies) ||
          (!from_parent && MentionsAny(node, tainted)))
        tainted.insert(name);
    }
  }

  void EvaluateWorkspace(const DiagramFile& file, FileOverrides& overrides, Workspace& ws) {
    if (file.parameters != nullptr) {
      for (size_t i = 0; i < file.parameters->size(); ++i) {
        const YNode& key = file.parameters->keys()[i];
        const YNode* node = &file.parameters->items()[i];
        const Workspace* eval_ws = &ws;
        if (auto it = overrides.params.find(key.scalar()); it != overrides.params.end()) {
          it->second.used = true;
          node = &it->second.value;
          if (it->second.workspace != nullptr) eval_ws = it->second.workspace;
        }
        Value v = EvaluateValue(*node, *eval_ws, "parameter '" + key.scalar() + "'",
                                {/*allow_non_finite=*/true});
        ws.Define(key.scalar(), std::move(v), key.loc());
      }
    }
    for (const auto& [name, o] : overrides.params) {
      if (o.used) continue;
      throw DiagramError(o.loc,
                         "'" + file.path + "' has no parameter '" + name + "'" +
                             (ws.empty() ? " (it has no parameters)"
                                         : " (its parameters: " + JoinNames(ws.names()) + ")"));
    }
  }

  LocalEntity InstantiateBlock(const DiagramFile& file, const BlockEntry& entry,
                               const std::string& prefix, const Workspace& ws,
                               const std::vector<BlockOverride>& sets, int depth) {
    // Every message names the block by its flattened name, "mid.leaf.gain", as the CSVs do.
    const std::string full_name = prefix + entry.name;
    if (++instantiated_ > options_.max_blocks)  // every later block would say the same
      errors_->Fatal(
          DiagramError(entry.loc, "block '" + full_name + "': the diagram flattens to more than " +
                                      std::to_string(options_.max_blocks) +
                                      " blocks (subsystems included); is a subsystem file used "
                                      "several times at every level of a deep nesting?"));
    const BlockRegistry& registry = BlockRegistry::Global();
    const BlockTypeInfo* info = registry.Find(entry.type);
    if (info == nullptr) {
      std::string near = registry.Nearest(entry.type);
      throw DiagramError(entry.type_loc,
                         "block '" + full_name + "': unknown block type '" + entry.type + "'" +
                             (near.empty() ? "" : "; did you mean '" + near + "'?") +
                             " (`wiresim blocks` lists them)");
    }
    // The parameters as written, then the command line's on top.
    const YNode& written = *entry.node;
    YNode params = YNode::Make(YNode::Kind::kMapping, written.interned_file(), written.line(),
                               written.column());
    for (size_t i = 0; i < written.size(); ++i) {
      const YNode& key = written.keys()[i];
      if (key.scalar() == "type") continue;
      if (info->FindParam(key.scalar()) == nullptr)  // (a node's loc() copies its file name)
        CheckParamName(*info, full_name, key.scalar(), key.loc());
      params.Insert(key, written.items()[i]);
    }
    std::vector<BlockOverride> deeper;
    for (const BlockOverride& o : sets) {
      const bool own_param = info->FindParam(o.path) != nullptr;
      if (o.path.find('.') == std::string::npos && (own_param || entry.type != kSubsystemType)) {
        CheckParamName(*info, full_name, o.path, o.loc);
        params.Set(YNode::Scalar(o.path, false, o.loc), o.value);
      } else if (entry.type == kSubsystemType) {
        deeper.push_back(o);
      } else {
        throw DiagramError(o.loc, "--set: block '" + full_name + "' is a " + entry.type +
                                      ", not a Subsystem, so '" + o.path + "' names nothing");
      }
    }

    if (entry.type == kSubsystemType) {
      for (const BlockOverride& o : sets)
        if (partial() && o.varies && o.path.find('.') == std::string::npos)
          throw StructuralChange("parameter '" + o.path + "' of subsystem '" + full_name +
                                 "' may change");
      return InstantiateSubsystem(file, entry, params, ws, deeper, full_name, depth);
    }
    if (partial() && !BlockVaries(params, sets, ws)) return {};

    BlockParams bp(full_name, &ws);
    bp.set_diagram_path(file.path);
    bp.set_files_read(&out_->files_read);
    for (const ParamSpec& spec : info->params)
      EvaluateParam(spec, params, entry, full_name, ws, &bp);
    FlatBlock fb;
    fb.name = full_name;
    fb.type = entry.type;
    fb.loc = entry.loc;
    fb.depth = depth;
    if (entry.type == kInportType) fb.role = StructuralRole::kInport;
    if (entry.type == kOutportType) fb.role = StructuralRole::kOutport;
    try {
      fb.block = info->factory(bp);
    } catch (const ParamError& e) {
      const YNode* node = params.Find(e.param());
      throw DiagramError(node ? node->loc() : entry.loc, "block '" + full_name + "' (" +
                                                             entry.type + "): parameter '" +
                                                             e.param() + "': " + e.what());
    } catch (const WidthError& e) {
      throw DiagramError(entry.loc, "block '" + full_name + "' (" + entry.type + "): " + e.what());
    }
    out_->blocks.push_back(std::move(fb));
    LocalEntity entity;
    entity.leaf = static_cast<int>(out_->blocks.size()) - 1;
    entity.type = entry.type;
    return entity;
  }

  // A partial flatten: whether the block's parameters may differ from the compiled diagram's.
  bool BlockVaries(const YNode& params, const std::vector<BlockOverride>& sets,
                   const Workspace& ws) {
    for (const BlockOverride& o : sets)
      if (o.varies) return true;
    return MentionsAny(params, tainted_[&ws]);
  }

  LocalEntity InstantiateSubsystem(const DiagramFile& file, const BlockEntry& entry,
                                   const YNode& params, const Workspace& ws,
                                   const std::vector<BlockOverride>& deeper,
                                   const std::string& full_name, int depth) {
    const YNode* file_node = params.Find("file");
    if (file_node == nullptr)
      throw DiagramError(entry.loc, "block '" + full_name +
                                        "' (Subsystem): missing required "
                                        "parameter 'file'");
    const std::string& rel = RequireScalar(*file_node, "parameter 'file'");
    std::filesystem::path base = std::filesystem::path(file.path).parent_path();
    std::string child_path = (base / rel).lexically_normal().string();
    std::string canonical = child_path;
    // A partial flatten walks files that the full compile before it has checked (and
    // canonicalizing costs a readlink per path component, per run).
    if (!partial()) {
      std::error_code ec;
      canonical = std::filesystem::weakly_canonical(child_path, ec).string();
      if (ec) canonical = child_path;
      for (const std::string& open : include_stack_) {
        if (open == canonical) {
          std::string chain;
          for (const std::string& s : include_stack_) chain += s + " -> ";
          throw DiagramError(file_node->loc(), "subsystem file '" + rel + "' includes itself (" +
                                                   chain + canonical + ")");
        }
      }
    }
    FileOverrides child;
    bool child_varies = false;
    if (const YNode* p = params.Find("parameters"); p != nullptr && !p->is_null()) {
      RequireMapping(*p, "parameter 'parameters' of block '" + full_name + "'");
      for (size_t i = 0; i < p->size(); ++i) {
        ParamOverride& o = child.params[p->keys()[i].scalar()];
        o = {p->items()[i], &ws, p->keys()[i].loc()};
        o.varies = partial() && MentionsAny(o.value, tainted_[&ws]);
        child_varies = child_varies || o.varies;
      }
    }
    for (const BlockOverride& o : deeper) {
      size_t dot = o.path.find('.');
      child_varies = child_varies || o.varies;
      if (dot == std::string::npos) {
        // --set SUB.NAME=VALUE: a parameter of the subsystem's workspace, read as YAML and
        // evaluated there, over the names before it (as --set NAME=VALUE at the top level).
        child.params[o.path] = {o.value, nullptr, o.loc};
        child.params[o.path].varies = o.varies;
        continue;
      }
      child.blocks[o.path.substr(0, dot)].push_back({o.path.substr(dot + 1), o.value, o.loc});
      child.blocks[o.path.substr(0, dot)].back().varies = o.varies;
    }
    if (partial()) {
      // Which file the subsystem is decides the structure: no re-binding can change it.
      if (MentionsAny(*file_node, tainted_[&ws]))
        throw StructuralChange("the file of subsystem '" + full_name + "' may change");
      if (!child_varies) {
        LocalEntity untouched;
        untouched.type = kSubsystemType;
        return untouched;  // nothing inside can differ
      }
    }
    include_stack_.push_back(canonical);
    LocalEntity entity;
    entity.type = kSubsystemType;
    entity.ports = Instantiate(child_path, full_name + ".", std::move(child), file_node->loc(),
                               depth + 1, entry.loc);
    include_stack_.pop_back();
    return entity;
  }

  static void CheckParamName(const BlockTypeInfo& info, const std::string& full_name,
                             const std::string& name, const SourceLoc& loc) {
    if (info.FindParam(name) != nullptr) return;
    std::vector<std::string> known;
    for (const ParamSpec& p : info.params) known.push_back(p.name);
    throw DiagramError(
        loc,
        "block '" + full_name + "': unknown parameter '" + name + "' for " + info.name +
            (known.empty() ? " (it takes no parameters)" : " (known: " + JoinNames(known) + ")"));
  }

  void EvaluateParam(const ParamSpec& spec, const YNode& params, const BlockEntry& entry,
                     const std::string& full_name, const Workspace& ws, BlockParams* bp) {
    const YNode* node = params.Find(spec.name);
    YNode default_node;
    if (node != nullptr) {
      bp->MarkSet(spec.name);
    } else {
      if (spec.required)
        throw DiagramError(entry.loc, "block '" + full_name + "' (" + entry.type +
                                          "): missing required parameter '" + spec.name + "'");
      if (spec.default_value.empty()) return;  // optional, no default: the block checks IsSet
      default_node = ParsedDefault(spec);
      node = &default_node;
    }
    const std::string what = "block '" + full_name + "': parameter '" + spec.name + "'";
    switch (spec.kind) {
      case ParamKind::kScalar:
      case ParamKind::kInteger:
      case ParamKind::kVector:
      case ParamKind::kMatrix:
      case ParamKind::kNumeric: {
        Value v = EvaluateValue(*node, ws, what, {spec.allow_non_finite});
        CheckShape(spec, v, *node, what);
        bp->SetNumeric(spec.name, std::move(v));
        break;
      }
      case ParamKind::kBool: {
        const std::string& s = node->is_scalar() ? node->scalar() : "";
        if (node->is_scalar() && !node->quoted() &&
            (s == "true" || s == "True" || s == "false" || s == "False")) {
          bp->SetBool(spec.name, s == "true" || s == "True");
        } else {
          throw DiagramError(node->loc(),
                             what + ": expected true or false, not " + node->KindName());
        }
        break;
      }
      case ParamKind::kText:
        bp->SetText(spec.name, RequireChoice(spec, *node, RequireScalar(*node, what), what));
        break;
      case ParamKind::kNamesOrCount:
        bp->SetNames(spec.name, NamesOrCount(*node, what, ws));
        break;
      case ParamKind::kMapping:
        RequireMapping(*node, what);
        bp->SetMapping(spec.name, *node);
        break;
    }
  }

  // A text parameter with a list of choices takes one of them, written exactly.
  static std::string RequireChoice(const ParamSpec& spec, const YNode& node, std::string text,
                                   const std::string& what) {
    if (spec.choices.empty()) return text;
    for (const std::string& c : spec.choices)
      if (c == text) return text;
    std::string known;
    for (const std::string& c : spec.choices) known += (known.empty() ? "'" : ", '") + c + "'";
    throw DiagramError(node.loc(), what + ": '" + text + "' is not one of " + known);
  }

  static void CheckShape(const ParamSpec& spec, const Value& v, const YNode& node,
                         const std::string& what) {
    auto fail = [&](const std::string& expected) {
      throw DiagramError(node.loc(), what + ": expected " + expected + ", got " + v.ShapeName());
    };
    switch (spec.kind) {
      case ParamKind::kScalar:
        if (!v.is_scalar()) fail("a scalar");
        break;
      case ParamKind::kInteger:
        if (!v.is_scalar()) fail("a whole number");
        if (v.scalar() != std::floor(v.scalar()) || std::abs(v.scalar()) > 1e9)
          throw DiagramError(node.loc(),
                             what + ": expected a whole number, got " + FormatDouble(v.scalar()));
        break;
      case ParamKind::kVector:
        if (v.is_matrix() && v.rows() != 1 && v.cols() != 1) fail("a vector");
        break;
      default:
        break;
    }
  }

  static std::vector<std::string> NamesOrCount(const YNode& node, const std::string& what,
                                               const Workspace& ws) {
    std::vector<std::string> names;
    if (node.is_sequence()) {
      std::set<std::string> seen;
      node.ForEachItem([&](const YNode& item) {
        if (!item.is_scalar() || !IsValidName(item.scalar()))
          throw DiagramError(item.loc(), what + ": expected a port name, not " + item.KindName());
        if (!seen.insert(item.scalar()).second)
          throw DiagramError(item.loc(), what + ": duplicate name '" + item.scalar() + "'");
        names.push_back(item.scalar());
      });
      return names;
    }
    Value v = EvaluateValue(node, ws, what);
    if (!v.is_scalar() || v.scalar() != std::floor(v.scalar()) || v.scalar() < 1 ||
        v.scalar() > 10000)
      throw DiagramError(node.loc(), what +
                                         ": expected a list of names or a count from 1 to "
                                         "10000");
    for (int i = 1; i <= static_cast<int>(v.scalar()); ++i)
      names.push_back("in" + std::to_string(i));
    return names;
  }

  // ---- connections ----

  struct Endpoint {
    std::string block, port;  // port empty: the block's only port
    SourceLoc loc;
  };

  static Endpoint ParseEndpoint(const std::string& text, const ConnectionEntry& c) {
    Endpoint e;
    e.loc = c.loc;
    std::string t = Trim(text);
    size_t dot = t.find('.');
    e.block = dot == std::string::npos ? t : t.substr(0, dot);
    e.port = dot == std::string::npos ? "" : t.substr(dot + 1);
    if (!IsValidName(e.block) || (dot != std::string::npos && !IsValidName(e.port)))
      throw DiagramError(c.loc, "cannot parse connection '" + c.text + "': '" + t +
                                    "' is not BLOCK or BLOCK.PORT");
    return e;
  }

  void AddConnection(const ConnectionEntry& c, const std::map<std::string, LocalEntity>& local,
                     const std::string& prefix) {
    size_t arrow = c.text.find("->");
    if (arrow == std::string::npos || c.text.find("->", arrow + 2) != std::string::npos)
      throw DiagramError(
          c.loc, "cannot parse connection '" + c.text + "': expected 'SOURCE -> DEST[, DEST...]'");
    Endpoint src = ParseEndpoint(c.text.substr(0, arrow), c);
    auto [src_block, src_port] = Resolve(src, local, prefix, /*is_source=*/true);
    std::string rest = c.text.substr(arrow + 2);
    size_t start = 0;
    while (true) {
      size_t comma = rest.find(',', start);
      std::string piece =
          rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (Trim(piece).empty())
        throw DiagramError(c.loc, "cannot parse connection '" + c.text + "': an empty destination");
      Endpoint dst = ParseEndpoint(piece, c);
      auto [dst_block, dst_port] = Resolve(dst, local, prefix, /*is_source=*/false);
      out_->edges.push_back({src_block, src_port, dst_block, dst_port, c.loc});
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }

  const LocalEntity& FindEntity(const Endpoint& e, const std::map<std::string, LocalEntity>& local,
                                const std::string& prefix) {
    auto it = local.find(e.block);
    if (it == local.end()) {
      std::string near;
      int best = 3;
      for (const auto& [name, entity] : local) {
        int d = EditDistance(name, e.block);
        if (d < best) {
          best = d;
          near = name;
        }
      }
      throw DiagramError(e.loc, "connection names unknown block '" + prefix + e.block + "'" +
                                    (near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
    if (it->second.failed) throw ConnectsFailedBlock{};
    return it->second;
  }

  // A connection's end as (flat block, port). A subsystem's port is its Inport's input or its
  // Outport's output, port 0 either way.
  std::pair<int, int> Resolve(const Endpoint& e, const std::map<std::string, LocalEntity>& local,
                              const std::string& prefix, bool is_source) {
    const LocalEntity& entity = FindEntity(e, local, prefix);
    // The port's names are gathered only for the message: a copy of them per wire was a
    // tenth of flattening a 100,000-block chain.
    std::vector<std::string> names;
    if (entity.leaf >= 0) {
      const Block& b = *out_->blocks[entity.leaf].block;
      const size_t count = is_source ? b.outputs().size() : b.inputs().size();
      if (e.port.empty() && count == 1) return {entity.leaf, 0};
      const int k = e.port.empty() ? -1 : is_source ? b.FindOutput(e.port) : b.FindInput(e.port);
      if (k >= 0) return {entity.leaf, k};
      if (is_source) {
        for (const OutputPort& p : b.outputs()) names.push_back(p.name);
      } else {
        for (const InputPort& p : b.inputs()) names.push_back(p.name);
      }
    } else {
      const auto& ports = is_source ? entity.ports.outputs : entity.ports.inputs;
      if (e.port.empty() && ports.size() == 1) return {ports[0].second, 0};
      for (const auto& [name, idx] : ports)
        if (name == e.port) return {idx, 0};
      for (const auto& [name, idx] : ports) names.push_back(name);
    }
    return PortError(e, entity, names, is_source, prefix);
  }

  [[noreturn]] std::pair<int, int> PortError(const Endpoint& e, const LocalEntity& entity,
                                             const std::vector<std::string>& names, bool is_source,
                                             const std::string& prefix) {
    const std::string kind = is_source ? "output" : "input";
    const std::string full = prefix + e.block;
    const std::string desc = "block '" + full + "' (" + entity.type + ")";
    if (e.port.empty()) {
      if (names.empty()) throw DiagramError(e.loc, desc + " has no " + kind);
      throw DiagramError(e.loc, desc + " has several " + kind + "s (" + JoinNames(names) +
                                    "): name one, as " + e.block + "." + names[0]);
    }
    std::string hint;
    if (entity.leaf >= 0) {
      const Block& b = *out_->blocks[entity.leaf].block;
      if (is_source && b.FindInput(e.port) >= 0) hint = "; '" + e.port + "' is an input";
      if (!is_source && b.FindOutput(e.port) >= 0) hint = "; '" + e.port + "' is an output";
    }
    throw DiagramError(e.loc, desc + " has no " + kind + " '" + e.port + "'" + hint + " (" + kind +
                                  "s: " + (names.empty() ? "none" : JoinNames(names)) + ")");
  }

  FlatDiagram* out_;
  const CompileOptions& options_;
  ErrorCollector* errors_;
  std::vector<std::shared_ptr<const DiagramFile>> files_;
  long instantiated_ = 0;  // blocks so far, against options_.max_blocks
  std::vector<std::unique_ptr<Workspace>> workspaces_;
  std::vector<std::string> include_stack_;
  std::map<const Workspace*, std::set<std::string>> tainted_;  // a partial flatten's
};

}  // namespace

FlatDiagram FlattenDiagram(const std::string& path, const CompileOptions& options) {
  FlatDiagram flat;
  FileOverrides top;
  for (const std::string& s : options.sets) Flattener::AddSet(s, &top);
  for (const ValueOverride& o : options.overrides)
    Flattener::AddOverride(o.name, o.value, o.loc, &top);
  if (options.varying != nullptr) Flattener::MarkVarying(*options.varying, &top);
  ErrorCollector errors;
  Flattener flattener(&flat, options, &errors);
  if (options.varying == nullptr) {
    std::error_code ec;
    std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
    flattener.OpenRoot(ec ? path : canonical);
  }
  try {
    flattener.Instantiate(path, "", std::move(top), SourceLoc{path, 0, 0}, 0, {});
  } catch (const DiagramErrors&) {
    throw;
  } catch (const DiagramError& e) {
    errors.Fatal(e);  // with the independent errors found before it
  }
  errors.ThrowIfAny();
  return flat;
}

}  // namespace wiresim
