// The compiler: YAML files -> a CompiledDiagram.
//
//   load -> flatten subsystems (scoped workspaces, overrides, include cycles) -> evaluate
//   parameters -> instantiate blocks from the registry -> propagate widths -> check connections
//   -> sort by port-level direct feedthrough -> find algebraic loops (solve or report)
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/compiled_diagram.h"

namespace wiresim {

struct CompileOptions {
  // "NAME=VALUE" (a top-level workspace parameter) or "BLOCK.PARAM=VALUE" (a block parameter;
  // BLOCK may be dotted through subsystems). VALUE is YAML.
  std::vector<std::string> sets;
};

// Every error is a located DiagramError.
std::unique_ptr<CompiledDiagram> CompileDiagramFile(const std::string& path,
                                                    const CompileOptions& options = {});

// Steps, exposed for tests and tools.
FlatDiagram FlattenDiagram(const std::string& path, const CompileOptions& options);
std::unique_ptr<CompiledDiagram> CompileFlat(FlatDiagram flat);

}  // namespace wiresim
