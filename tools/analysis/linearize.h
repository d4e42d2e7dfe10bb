// Numerical linearization of a compiled diagram, like Simulink's linmod: about the diagram's
// initial state at its start time, with its top-level Inports as inputs (at 0) and its
// top-level Outports as outputs. Central differences of the right-hand side and the outputs,
// with every mode frozen at the operating point.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "engine/compiled_diagram.h"

namespace wiresim::analysis {

struct Linearization {
  std::vector<std::string> states, inputs, outputs;
  Eigen::MatrixXd A, B, C, D;
};

// Throws DiagramError when the diagram has discrete states (not supported: say so).
Linearization LinearizeDiagram(CompiledDiagram& cd);

// The YAML that `wiresim linearize` prints: states, inputs, outputs, A, B, C, D, poles, and with
// `with_tf` a `tf` list with num and den per output/input pair.
std::string LinearizationYaml(const Linearization& lin, bool with_tf);

}  // namespace wiresim::analysis
