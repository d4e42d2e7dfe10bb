#include "engine/sweep_names.h"

#include <filesystem>

#include "engine/block_registry.h"
#include "engine/structural_blocks.h"

namespace wiresim {

namespace {

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void CheckParameter(const DiagramFile& file, const std::string& param, const std::string& full,
                    const SourceLoc& loc) {
  std::vector<std::string> known;
  if (file.parameters != nullptr) {
    for (const YNode& key : file.parameters->keys()) {
      if (key.scalar() == param) return;
      known.push_back(key.scalar());
    }
  }
  throw DiagramError(
      loc,
      "'" + full + "' names nothing: '" + file.path + "' has no parameter '" + param + "'" +
          (known.empty() ? " (it has no parameters)" : " (its parameters: " + Join(known) + ")"));
}

// `rest` is what remains of the name inside `path`: PARAM, BLOCK.PARAM, SUB.NAME, ...
void CheckIn(const std::string& path, const std::string& rest, const std::string& full,
             const SourceLoc& loc, DiagramFileCache& cache, const SweepFile& sweep) {
  std::shared_ptr<const DiagramFile> file = cache.Load(path, loc);
  const size_t dot = rest.find('.');
  if (dot == std::string::npos) return CheckParameter(*file, rest, full, loc);
  const std::string block = rest.substr(0, dot), inner = rest.substr(dot + 1);
  const BlockEntry* entry = file->FindBlock(block);
  if (entry == nullptr) {
    std::vector<std::string> known;
    for (const BlockEntry& b : file->blocks) known.push_back(b.name);
    throw DiagramError(loc, "'" + full + "' names nothing: '" + file->path + "' has no block '" +
                                block + "' (its blocks: " + Join(known) + ")");
  }
  RegisterStructuralBlocks();
  const BlockTypeInfo* info = BlockRegistry::Global().Find(entry->type);
  if (info == nullptr) return;  // an unknown type: the compile reports it, located
  const bool nested = inner.find('.') != std::string::npos;
  if (!nested && info->FindParam(inner) != nullptr) return;
  if (entry->type != kSubsystemType) {
    std::vector<std::string> known;
    for (const ParamSpec& p : info->params) known.push_back(p.name);
    throw DiagramError(loc, "'" + full + "' names nothing: block '" + block + "' (" + entry->type +
                                ") has no parameter '" + inner + "'" +
                                (known.empty() ? "" : " (known: " + Join(known) + ")"));
  }
  // A subsystem: its file as the sweep's `set` gives it, else as written.
  const YNode* file_node = entry->node->Find("file");
  std::string prefix = full.substr(0, full.size() - rest.size()) + block + ".file";
  for (const SweepSet& s : sweep.sets)
    if (s.name == prefix) file_node = s.value;
  if (file_node == nullptr || !file_node->is_scalar()) return;  // the compile reports it
  std::string child =
      (std::filesystem::path(file->path).parent_path() / file_node->scalar()).lexically_normal();
  CheckIn(child, inner, full, loc, cache, sweep);
}

}  // namespace

void CheckSweepNames(const SweepFile& sweep, DiagramFileCache& cache) {
  auto check = [&](const std::string& name, const SourceLoc& loc) {
    CheckIn(sweep.diagram, name, name, loc, cache, sweep);
  };
  for (const SweepSet& s : sweep.sets) check(s.name, s.loc);
  for (const SweepAxis& a : sweep.grid) check(a.name, a.loc);
  for (const SweepDraw& d : sweep.draws) check(d.name, d.loc);
}

}  // namespace wiresim
