#include "engine/diagram_file.h"

#include <filesystem>
#include <memory>

#include "engine/expression.h"

namespace wiresim {

const BlockEntry* DiagramFile::FindBlock(const std::string& name) const {
  for (const BlockEntry& b : blocks)
    if (b.name == name) return &b;
  return nullptr;
}

void RequireMapping(const YNode& node, const std::string& what) {
  if (!node.is_mapping())
    throw DiagramError(node.loc(), what + " must be a mapping, not " + node.KindName());
}

const std::string& RequireScalar(const YNode& node, const std::string& what) {
  if (!node.is_scalar())
    throw DiagramError(node.loc(), what + " must be a single value, not " + node.KindName());
  return node.scalar();
}

namespace {

void CheckKeys(const YNode& map, const std::vector<std::string>& known, const std::string& where) {
  for (const YNode& key : map.keys()) {
    bool ok = false;
    for (const std::string& k : known) ok = ok || k == key.scalar();
    if (!ok) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw DiagramError(key.loc(), "unknown key '" + Excerpt(key.scalar()) + "' in " + where +
                                        " (known: " + list + ")");
    }
  }
}

DiagramFile Build(YNode root, const std::string& path) {
  DiagramFile file;
  file.path = path;
  file.root = std::move(root);
  const YNode& r = file.root;
  if (r.is_null()) throw DiagramError({path, 1, 1}, "empty diagram file (expected 'wiresim: 1')");
  // Not even a mapping: some other file (a Subsystem's `file:` may name any path). Its text is
  // not quoted back: the message must not disclose what the file holds.
  if (!r.is_mapping())
    throw DiagramError({path, 1, 1}, "not a wiresim diagram: the file holds " +
                                         std::string(r.is_scalar() ? "text" : "a list") +
                                         ", not a mapping that starts with 'wiresim: 1'");
  CheckKeys(r,
            {"wiresim", "name", "description", "parameters", "simulation", "blocks", "connections"},
            "the diagram");

  const YNode* version = r.Find("wiresim");
  if (version == nullptr)
    throw DiagramError(r.loc(), "missing 'wiresim: 1' (the format version) at the top");
  if (!version->is_scalar() || version->scalar() != "1")
    throw DiagramError(version->loc(), "unsupported format version " + version->KindName() +
                                           " (this wiresim reads version 1)");

  file.name = std::filesystem::path(path).stem().string();
  if (const YNode* n = r.Find("name")) file.name = RequireScalar(*n, "'name'");
  if (const YNode* d = r.Find("description")) file.description = RequireScalar(*d, "'description'");

  if (const YNode* p = r.Find("parameters"); p != nullptr && !p->is_null()) {
    RequireMapping(*p, "'parameters'");
    for (const YNode& key : p->keys()) {
      if (!IsValidName(key.scalar()))
        throw DiagramError(key.loc(),
                           "'" + Excerpt(key.scalar()) +
                               "' is not a valid parameter name ([A-Za-z_][A-Za-z0-9_]*)");
    }
    file.parameters = p;
  }
  if (const YNode* s = r.Find("simulation"); s != nullptr && !s->is_null()) {
    RequireMapping(*s, "'simulation'");
    file.simulation = s;
  }

  const YNode* blocks = r.Find("blocks");
  if (blocks == nullptr) throw DiagramError(r.loc(), "missing 'blocks' (a diagram needs blocks)");
  RequireMapping(*blocks, "'blocks'");
  file.blocks.reserve(blocks->size());
  for (size_t i = 0; i < blocks->size(); ++i) {
    const YNode& key = blocks->keys()[i];
    const YNode& entry = blocks->items()[i];
    if (!IsValidName(key.scalar()))
      throw DiagramError(key.loc(), "'" + Excerpt(key.scalar()) +
                                        "' is not a valid block name ([A-Za-z_][A-Za-z0-9_]*)");
    if (!entry.is_mapping())
      throw DiagramError(entry.loc(), "block '" + key.scalar() +
                                          "' must be a mapping with a 'type', such as "
                                          "{type: Gain, gain: 2}, not " +
                                          entry.KindName());
    const YNode* type = entry.Find("type");
    if (type == nullptr)
      throw DiagramError(entry.loc(), "block '" + key.scalar() + "' has no 'type'");
    RequireScalar(*type, "the type of block '" + key.scalar() + "'");
    file.blocks.push_back({key.scalar(), key.loc(), type->scalar(), type->loc(), &entry});
  }

  if (const YNode* c = r.Find("connections"); c != nullptr && !c->is_null()) {
    if (!c->is_sequence())
      throw DiagramError(c->loc(),
                         "'connections' must be a list of strings such as "
                         "\"a -> b.in1\", not " +
                             c->KindName());
    file.connections.reserve(c->size());
    c->ForEachItem([&](const YNode& item) {
      if (!item.is_scalar())
        throw DiagramError(item.loc(),
                           "a connection must be a string such as \"a -> b.in1\", "
                           "not " +
                               item.KindName());
      file.connections.push_back({item.scalar(), item.loc()});
    });
  }
  return file;
}

}  // namespace

DiagramFile LoadDiagramFile(const std::string& path, const SourceLoc& referenced_from) {
  return Build(ParseYamlFile(path, referenced_from), path);
}

DiagramFile LoadDiagramText(const std::string& text, const std::string& path) {
  return Build(ParseYaml(text, path), path);
}

}  // namespace wiresim
