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

// Limits, checked before anything is allocated: states, inputs and outputs each (the matrices
// are dense: 2,000 states is a 32 MB A and 4,000 evaluations of the diagram), and for --tf.
inline constexpr int kMaxLinearizeSize = 2000;
inline constexpr int kMaxTransferFunctionStates = 60;
inline constexpr long kMaxTransferFunctionPairs = 400;

// Throws DiagramError when the diagram has discrete states (not supported: say so), is larger
// than the limits above, or is not differentiable at the operating point (a NaN or an infinity
// in a matrix, naming the state or input).
Linearization LinearizeDiagram(CompiledDiagram& cd);

// The YAML that `wiresim linearize` prints: states, inputs, outputs, A, B, C, D, poles, and with
// `with_tf` a `tf` list with num and den per output/input pair (a DiagramError past the --tf
// limits above).
std::string LinearizationYaml(const Linearization& lin, bool with_tf);

}  // namespace wiresim::analysis
