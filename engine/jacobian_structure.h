// Which derivatives depend on which states, from the diagram's structure, as the bandwidths of
// the Jacobian df/dx: what lets bdf and adams use a band linear solver (and a difference-quotient
// Jacobian of ml + mu + 1 right-hand-side evaluations instead of n) on large models.
#pragma once

#include <memory>
#include <vector>

#include "engine/compiled_diagram.h"
#include "engine/settings.h"
#include "engine/sparse_linear_solver.h"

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

// Which entries of the n x n Jacobian df/dx may be nonzero, in compressed-column form (CSC):
// the rows of column j are rows[col_start[j] .. col_start[j + 1]), ascending. The diagonal is
// always there: CVODE forms I - gamma J in place, and a sparse matrix that gained entries would
// change the pattern KLU factorized.
struct JacobianPattern {
  int n = 0;
  std::vector<int> col_start;  // n + 1 entries
  std::vector<int> rows;
  int lower = 0, upper = 0;  // the bandwidths of the pattern (ml, mu)
  long nnz() const { return static_cast<long>(rows.size()); }
};

// Block-level, as ComputeJacobianBand, but as sets of states rather than their hulls, and
// through algebraic loops (every output of a loop depends on everything the loop reads). Null
// when there are no states, or when the sets would hold more than a budget of about
// 40 (n + wires) + 10^7 entries (a structure that dense in effect: use the dense solver).
std::shared_ptr<const JacobianPattern> ComputeJacobianPattern(const CompiledDiagram& cd);

// `s` with the Jacobian's structure filled in for the variable-step solvers: jacobian_lower/
// upper (left at -1 when not known) and, for more than kDenseAutoStates states or when band or
// sparse is asked for, jacobian_pattern (null when not known; the band is then the pattern's).
SimulationSettings WithJacobianStructure(SimulationSettings s, const CompiledDiagram& cd);

// Up to this many states `auto` always takes the dense solver; the dense solver refuses more
// than kMaxDenseStates (an n x n matrix of 200 MB).
inline constexpr int kDenseAutoStates = 200;
inline constexpr int kMaxDenseStates = 5000;

// The linear solver `auto` resolves to (docs/user-guide.md, "Large models"): dense up to 200
// states or when the structure is unknown; above, band when the band is at most a quarter of
// the states and holds at most 4 times the pattern's nonzeros, else sparse when this build has
// KLU, else band when the band is at most a quarter of the states, else dense.
LinearSolverKind ResolveLinearSolver(const SimulationSettings& s, int num_states);

}  // namespace wiresim
