// The compiler: YAML files -> a CompiledDiagram.
//
//   load -> flatten subsystems (scoped workspaces, overrides, include cycles) -> evaluate
//   parameters -> instantiate blocks from the registry -> propagate widths -> check connections
//   -> sort by port-level direct feedthrough -> find algebraic loops (solve or report)
#pragma once

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/compiled_diagram.h"
#include "engine/compiler_widths.h"
#include "engine/yaml_tree.h"

namespace wiresim {

class DiagramFileCache;

// One override given as a parsed value (a sweep's `set`, grid and draws), resolved exactly as
// --set NAME=VALUE; errors about it are located at `loc`.
struct ValueOverride {
  std::string name;  // NAME, BLOCK.PARAM or SUB.NAME, as for --set
  YNode value;
  SourceLoc loc;
};

struct CompileOptions {
  // "NAME=VALUE" (a top-level workspace parameter) or "BLOCK.PARAM=VALUE" (a block parameter;
  // BLOCK may be dotted through subsystems). VALUE is YAML.
  std::vector<std::string> sets;
  // More overrides, already parsed; applied after `sets`.
  std::vector<ValueOverride> overrides;
  // Overrides of the top-level file's `simulation:` settings, key by key (a mapping), or null.
  const YNode* simulation = nullptr;
  // Where diagram files come from: read and parsed once for many compiles, or (null) from disk.
  std::shared_ptr<DiagramFileCache> file_cache;
  // The most blocks flattening may instantiate, counting subsystem blocks and their leaves: a
  // file that uses itself twice per level grows exponentially (31 files of 5 lines: 2^30
  // leaves), and must be a located error long before memory runs out.
  long max_blocks = 1000000;
  // Parameter re-binding (engine/rebind.h): when set, FlattenDiagram flattens partially. Only
  // the leaf blocks whose parameters these override names can reach (directly, through the
  // workspaces' expressions, or through a subsystem's parameters) are instantiated, and no
  // connection is resolved. A name that reaches a Subsystem's `file` throws StructuralChange.
  const std::set<std::string>* varying = nullptr;
};

// A partial flatten found that the varying names change which files make up the diagram.
class StructuralChange : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Every error is a located DiagramError.
std::unique_ptr<CompiledDiagram> CompileDiagramFile(const std::string& path,
                                                    const CompileOptions& options = {});

// What compiling did, counted for tests (engine/compiler_widths.h).
struct CompileStats {
  WidthSolveStats widths;
};

// Steps, exposed for tests and tools.
FlatDiagram FlattenDiagram(const std::string& path, const CompileOptions& options);
std::unique_ptr<CompiledDiagram> CompileFlat(FlatDiagram flat, CompileStats* stats = nullptr);

}  // namespace wiresim
