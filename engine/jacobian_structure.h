// Which derivatives depend on which states, from the diagram's structure, as the bandwidths of
// the Jacobian df/dx: what lets bdf and adams use a band linear solver (and a difference-quotient
// Jacobian of ml + mu + 1 right-hand-side evaluations instead of n) on large models.
#pragma once

#include "engine/compiled_diagram.h"
#include "engine/settings.h"

namespace wiresim {

struct JacobianBand {
  bool known = false;  // false: an algebraic loop (or no states); treat the Jacobian as dense
  int lower = 0;       // ml: the largest i - j with df_i/dx_j possibly nonzero
  int upper = 0;       // mu: the largest j - i
};

// Block-level and conservative: a block's derivatives depend on all its own states and all its
// inputs; its outputs on all its own states and its direct-feedthrough inputs. Each output then
// depends on an interval (hull) of state indices, propagated in execution order, so the cost is
// linear in the wires. Exact for chains of one-state blocks.
JacobianBand ComputeJacobianBand(const CompiledDiagram& cd);

// `s` with jacobian_lower/upper set from ComputeJacobianBand (left at -1 when not known).
SimulationSettings WithJacobianStructure(SimulationSettings s, const CompiledDiagram& cd);

// The linear solver `auto` resolves to: band when the structure is known, the model has more
// than 200 states and the band is at most a quarter of them; else dense.
LinearSolverKind ResolveLinearSolver(const SimulationSettings& s, int num_states);

}  // namespace wiresim
