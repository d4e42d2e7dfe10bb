// One diagram file, checked against the schema of diagram-format.md but not yet evaluated.
#pragma once

#include <string>
#include <vector>

#include "engine/yaml_tree.h"

namespace wiresim {

struct BlockEntry {
  std::string name;
  SourceLoc loc;  // of the block's name (the key)
  std::string type;
  SourceLoc type_loc;
  const YNode* node;  // the block's mapping: type and parameters
};

struct ConnectionEntry {
  std::string text;
  SourceLoc loc;
};

struct DiagramFile {
  std::string path;
  std::string name;
  std::string description;
  YNode root;                         // owns every node below
  const YNode* parameters = nullptr;  // mapping, or null when absent
  const YNode* simulation = nullptr;  // mapping, or null when absent
  std::vector<BlockEntry> blocks;
  std::vector<ConnectionEntry> connections;

  const BlockEntry* FindBlock(const std::string& name) const;
};

// Parses and checks one file: unknown or duplicate keys, block names, the shape of each entry.
// `referenced_from` locates "cannot open" errors (the Subsystem that names the file).
DiagramFile LoadDiagramFile(const std::string& path, const SourceLoc& referenced_from);
// The same, from text already in memory (tests, --set experiments).
DiagramFile LoadDiagramText(const std::string& text, const std::string& path);

// Fails with an error at the node when it is not a mapping / a scalar.
void RequireMapping(const YNode& node, const std::string& what);
const std::string& RequireScalar(const YNode& node, const std::string& what);

}  // namespace wiresim
