#include "engine/block_registry.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "engine/structural_blocks.h"

namespace wiresim {

const ParamSpec* BlockTypeInfo::FindParam(const std::string& param) const {
  for (const ParamSpec& p : params)
    if (p.name == param) return &p;
  return nullptr;
}

BlockRegistry& BlockRegistry::Global() {
  // Built once, by whichever static initializer (or thread) asks first: C++ initializes a
  // function-local static exactly once and makes the others wait. The structural types are
  // part of the language and are registered here, with the registry itself. (They used to be
  // registered lazily by the flattener's constructor: 8 threads compiling at once raced on the
  // map, a write against lookups, and ThreadSanitizer saw it.)
  static BlockRegistry registry = [] {
    BlockRegistry r;
    for (BlockTypeInfo& info : StructuralBlockTypes()) r.Register(std::move(info));
    return r;
  }();
  return registry;
}

bool BlockRegistry::Register(BlockTypeInfo info) {
  if (types_.count(info.name))
    throw std::logic_error("block type '" + info.name + "' registered twice");
  std::string name = info.name;
  types_.emplace(name, std::move(info));
  return true;
}

const BlockTypeInfo* BlockRegistry::Find(const std::string& name) const {
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<const BlockTypeInfo*> BlockRegistry::All() const {
  std::vector<const BlockTypeInfo*> all;
  for (const auto& [name, info] : types_) all.push_back(&info);
  std::stable_sort(all.begin(), all.end(), [](const BlockTypeInfo* a, const BlockTypeInfo* b) {
    return a->family != b->family ? a->family < b->family : a->name < b->name;
  });
  return all;
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                  std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string BlockRegistry::Nearest(const std::string& name) const {
  std::string best;
  int best_distance = 1 << 30;
  for (const auto& [candidate, info] : types_) {
    int d = EditDistance(name, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  // A suggestion further than half the word away is noise.
  if (best_distance > std::max<int>(2, static_cast<int>(name.size()) / 2)) return "";
  return best;
}

ParamSpec ZeroCrossingParam() {
  return {"zero_crossing",
          ParamKind::kBool,
          "true",
          false,
          "",
          "locate discontinuities as solver events (false: evaluate directly, no mode, no event)",
          false};
}

}  // namespace wiresim
