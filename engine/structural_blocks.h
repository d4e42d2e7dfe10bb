// The three types that structure a diagram: Subsystem, Inport, Outport. They are part of the
// diagram language, so they live in the engine; the compiler flattens them away (Inport and
// Outport stay as pass-throughs that mark a subsystem's boundary and a diagram's root ports).
#pragma once

namespace wiresim {

inline constexpr const char* kSubsystemType = "Subsystem";
inline constexpr const char* kInportType = "Inport";
inline constexpr const char* kOutportType = "Outport";

// Registers the three types (idempotent); the compiler calls it before looking types up.
void RegisterStructuralBlocks();

}  // namespace wiresim
