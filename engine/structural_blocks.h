// The three types that structure a diagram: Subsystem, Inport, Outport. They are part of the
// diagram language, so they live in the engine; the compiler flattens them away (Inport and
// Outport stay as pass-throughs that mark a subsystem's boundary and a diagram's root ports).
#pragma once

#include <vector>

#include "engine/block_registry.h"

namespace wiresim {

inline constexpr const char* kSubsystemType = "Subsystem";
inline constexpr const char* kInportType = "Inport";
inline constexpr const char* kOutportType = "Outport";

// The three types' catalogue entries; BlockRegistry::Global() registers them when it is built.
std::vector<BlockTypeInfo> StructuralBlockTypes();

// Nothing to do any more: the registry holds the structural types from the start. Kept so that
// code written when they were registered lazily still builds; new code need not call it.
inline void RegisterStructuralBlocks() {}

}  // namespace wiresim
