// What `wiresim check` and `wiresim graph` print, as text built from a compiled diagram: kept
// apart from the commands' printing and exit statuses so that the fuzz targets
// (tools/fuzz/) exercise exactly what the commands show.
#pragma once

#include <string>

#include "engine/compiled_diagram.h"

namespace wiresim::cli {

// The checks `check` and `graph` make beyond compiling, as `run` would make them: the
// simulation settings and the Scope names. Throws DiagramError, located.
void ValidateForInspection(const CompiledDiagram& cd);
// `wiresim check`'s report: blocks in execution order, states, crossings, rates, loops.
std::string CheckReport(const CompiledDiagram& cd, const std::string& diagram);
// The compiled diagram as Graphviz DOT (`wiresim graph`).
std::string DiagramDot(const CompiledDiagram& cd);

}  // namespace wiresim::cli
