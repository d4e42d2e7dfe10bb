// Checks that every name of a sweep (set, grid, draws) names something in the diagram, as
// --set NAME=VALUE would resolve it, before any run: NAME a top-level parameter, BLOCK.PARAM a
// block's parameter, SUB.NAME a subsystem's parameter, SUB.BLOCK.PARAM deeper.
#pragma once

#include "engine/diagram_file_cache.h"
#include "engine/sweep_file.h"

namespace wiresim {

// Throws a DiagramError at the name in the sweep file for the first name that names nothing.
void CheckSweepNames(const SweepFile& sweep, DiagramFileCache& cache);

}  // namespace wiresim
