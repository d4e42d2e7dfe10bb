// The compiler's width propagation (engine/compiler_widths.cc): every port's width from the
// widths the blocks declare and the wires between them.
#pragma once

#include <string>
#include <vector>

#include "engine/compiled_diagram.h"
#include "engine/diagnostics.h"

namespace wiresim {

// What the width solver did, counted for tests (tests/compiler_widths_test.cc): the work must
// stay linear in the diagram, which a count shows without timing anything.
struct WidthSolveStats {
  long rounds = 0;        // strict propagation to a fixed point, then a bolder pass
  long block_visits = 0;  // calls of a block's PropagateWidths
  long wire_visits = 0;   // wires looked at (a width carried across, or checked)
};

// "block.port", for messages.
std::string PortName(const FlatDiagram& d, int block, int port, bool output);

// Resolves the width of every port (`feed`: per block and input, the edge that feeds it, or
// -1) and writes it into the blocks' ports. Conflicts are collected in `errors`, one per block
// or wire; a width left unresolved is a DiagramError (thrown when no conflict was found).
WidthSolveStats SolveWidths(FlatDiagram& d, const std::vector<std::vector<int>>& feed,
                            ErrorCollector* errors);

}  // namespace wiresim
