// The registry of block types, filled by static registration in each block's file.
//
//   WIRESIM_REGISTER_BLOCK(GainInfo);   // GainInfo() returns a BlockTypeInfo
//
// The engine looks types up by the name a diagram writes; it knows none of them itself.
//
// Threads: every type is registered during static initialization, before main (the macro
// below; the structural types with the registry itself), and the registry is read-only after
// that, so any number of threads may compile diagrams at once. Register is not for later use.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/block.h"
#include "engine/params.h"

namespace wiresim {

// One port as the catalogue describes it (the real ports may depend on parameters).
struct PortDoc {
  std::string name{};         // "in", "in1..inN", "x"
  std::string width{};        // "inherited", "1", "rows of gain", ...
  std::string feedthrough{};  // "yes", "no", "when deg num = deg den" (inputs only)
  std::string description{};
};

// Written with designated initializers (blocks/kit.h); every field has a default.
struct BlockTypeInfo {
  std::string name{};
  std::string family{};  // Sources, Math and routing, Continuous, Discrete, Sinks, Structure, ...
  std::string description{};  // one paragraph
  std::vector<ParamSpec> params{};
  std::vector<PortDoc> inputs{};
  std::vector<PortDoc> outputs{};
  std::function<std::unique_ptr<Block>(const BlockParams&)> factory{};
  // Structural types (Subsystem, Inport, Outport) are handled by the compiler itself.
  bool structural = false;

  const ParamSpec* FindParam(const std::string& param) const;
};

class BlockRegistry {
 public:
  static BlockRegistry& Global();
  bool Register(BlockTypeInfo info);
  const BlockTypeInfo* Find(const std::string& name) const;
  std::vector<const BlockTypeInfo*> All() const;  // sorted by family, then name
  // The registered name nearest to `name` (edit distance), for "did you mean" hints.
  std::string Nearest(const std::string& name) const;

 private:
  std::map<std::string, BlockTypeInfo> types_;
};

// Edit distance, case-insensitive; used for suggestions.
int EditDistance(const std::string& a, const std::string& b);

// Every ZC block takes this parameter; declare it with ZeroCrossingParam().
ParamSpec ZeroCrossingParam();

}  // namespace wiresim

#define WIRESIM_CONCAT_INNER(a, b) a##b
#define WIRESIM_CONCAT(a, b) WIRESIM_CONCAT_INNER(a, b)
#define WIRESIM_REGISTER_BLOCK(info_function)                                        \
  static const bool WIRESIM_CONCAT(wiresim_registered_, __LINE__) [[maybe_unused]] = \
      ::wiresim::BlockRegistry::Global().Register(info_function())
