// Parameter re-binding: one compiled diagram, many runs with different parameter values.
//
// A sweep runs the same diagram with other values of a few names. Compiling it anew for each
// run (flattening, evaluating every expression, instantiating every block, ordering) costs
// about as much as a short run itself. A RebindableDiagram compiles once; for each later set of
// values it re-instantiates only the blocks whose parameters those values can reach (found by
// the names their expressions mention, through workspaces and subsystem parameters), checks
// that each new instance has the structure of the one it replaces (ports and widths,
// feedthrough, states, zero crossings, sample time, recording, history), and swaps it in.
// Values that change the structure (a width, a Pade order, a subsystem's file) compile the
// diagram anew instead, which then serves the following runs. Either way the diagram is the
// one CompileDiagramFile would give for these values (docs/engine.md, "Tunable parameters").
//
// Not thread-safe: one per worker thread (the file cache it compiles from may be shared).
#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/compiler.h"

namespace wiresim {

class RebindableDiagram {
 public:
  // `options.overrides` is replaced by each Bind's; the rest (file cache, simulation settings)
  // holds for every run.
  RebindableDiagram(std::string path, CompileOptions options);

  // The diagram with `overrides` applied (as CompileOptions::overrides), valid until the next
  // Bind. Errors are those of CompileDiagramFile; after one, the previous diagram stays bound.
  CompiledDiagram& Bind(const std::vector<ValueOverride>& overrides);

  long compiles() const { return compiles_; }  // Binds that compiled the diagram anew
  long rebinds() const { return rebinds_; }    // Binds that re-bound in place

 private:
  bool TryRebind(const std::vector<ValueOverride>& overrides);

  std::string path_;
  CompileOptions options_;
  std::unique_ptr<CompiledDiagram> cd_;
  std::vector<ValueOverride> current_;          // the values cd_'s blocks were made from
  std::unordered_map<std::string, int> index_;  // flat block index by name
  long compiles_ = 0, rebinds_ = 0;
};

// Whether `fresh`, a new instance for block `b` of `cd`, can take its place: same ports, widths
// (given to `fresh` here), feedthrough, states, zero crossings, sample time, recording and
// history. Calls fresh's PropagateWidths and Setup as the compiler would.
bool SameStructure(const CompiledDiagram& cd, int b, Block& fresh);

}  // namespace wiresim
