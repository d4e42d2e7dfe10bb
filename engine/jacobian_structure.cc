#include "engine/jacobian_structure.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace wiresim {
namespace {

// A set of state indices, kept as its hull [lo, hi]; empty when lo > hi.
struct Hull {
  int lo = std::numeric_limits<int>::max();
  int hi = std::numeric_limits<int>::min();
  void Add(const Hull& h) {
    lo = std::min(lo, h.lo);
    hi = std::max(hi, h.hi);
  }
  bool empty() const { return lo > hi; }
};

Hull OwnStates(const CompiledDiagram& cd, int b) {
  Hull h;
  const int n = cd.flat.blocks[static_cast<size_t>(b)].block->num_states();
  if (n > 0) {
    h.lo = cd.info[static_cast<size_t>(b)].state_offset;
    h.hi = h.lo + n - 1;
  }
  return h;
}

// The states that input `i` of block `b` depends on, given the outputs' hulls so far.
Hull InputStates(const CompiledDiagram& cd, const std::vector<Hull>& out, int b, size_t i) {
  const int sig = cd.info[static_cast<size_t>(b)].input_signals[i];
  if (sig < 0) return {};
  return out[static_cast<size_t>(cd.signals[static_cast<size_t>(sig)].block)];
}

}  // namespace

JacobianBand ComputeJacobianBand(const CompiledDiagram& cd) {
  JacobianBand band;
  if (cd.num_states == 0 || !cd.loops.empty()) return band;
  const size_t nb = cd.flat.blocks.size();
  // Outputs in execution order: a direct-feedthrough input's source comes earlier.
  std::vector<Hull> out(nb);
  std::vector<bool> done(nb, false);
  for (const ScheduleItem& item : cd.schedule) {
    if (item.block < 0) return band;
    const int b = item.block;
    Hull h = OwnStates(cd, b);
    const auto& inputs = cd.flat.blocks[static_cast<size_t>(b)].block->inputs();
    for (size_t i = 0; i < inputs.size(); ++i)
      if (inputs[i].direct_feedthrough) h.Add(InputStates(cd, out, b, i));
    out[static_cast<size_t>(b)] = h;
    done[static_cast<size_t>(b)] = true;
  }
  // Every block not in the schedule: its outputs are its states (no feedthrough evaluated).
  for (size_t b = 0; b < nb; ++b)
    if (!done[b]) out[b] = OwnStates(cd, static_cast<int>(b));
  band.known = true;
  for (size_t b = 0; b < nb; ++b) {
    const Hull rows = OwnStates(cd, static_cast<int>(b));
    if (rows.empty()) continue;
    Hull cols = rows;
    const auto& inputs = cd.flat.blocks[b].block->inputs();
    for (size_t i = 0; i < inputs.size(); ++i)
      cols.Add(InputStates(cd, out, static_cast<int>(b), i));
    band.lower = std::max(band.lower, rows.hi - cols.lo);
    band.upper = std::max(band.upper, cols.hi - rows.lo);
  }
  return band;
}

SimulationSettings WithJacobianStructure(SimulationSettings s, const CompiledDiagram& cd) {
  const JacobianBand band = ComputeJacobianBand(cd);
  s.jacobian_lower = band.known ? band.lower : -1;
  s.jacobian_upper = band.known ? band.upper : -1;
  s.jacobian_pattern = nullptr;
  const bool wanted =
      s.linear_solver == LinearSolverKind::kSparse || s.linear_solver == LinearSolverKind::kBand ||
      (s.linear_solver == LinearSolverKind::kAuto && cd.num_states > kDenseAutoStates);
  if (!s.variable_step() || !wanted) return s;
  s.jacobian_pattern = ComputeJacobianPattern(cd);
  if (s.jacobian_pattern) {  // exact sets: never wider than the hulls, and known through loops
    s.jacobian_lower = s.jacobian_pattern->lower;
    s.jacobian_upper = s.jacobian_pattern->upper;
  }
  return s;
}

LinearSolverKind ResolveLinearSolver(const SimulationSettings& s, int num_states) {
  if (s.linear_solver != LinearSolverKind::kAuto) return s.linear_solver;
  if (num_states <= kDenseAutoStates) return LinearSolverKind::kDense;
  const bool band_known = s.jacobian_lower >= 0 && s.jacobian_upper >= 0;
  const long width = static_cast<long>(s.jacobian_lower) + s.jacobian_upper + 1;
  const bool narrow = band_known && 4 * width <= num_states;
  if (s.jacobian_pattern && HaveSparseSolver()) {
    // A band solver wins while the band is mostly the pattern (no index arithmetic, one DQ
    // group per band column); KLU once the band would be mostly zeros.
    if (narrow && static_cast<long>(num_states) * width <= 4 * s.jacobian_pattern->nnz())
      return LinearSolverKind::kBand;
    return LinearSolverKind::kSparse;
  }
  return narrow ? LinearSolverKind::kBand : LinearSolverKind::kDense;
}

}  // namespace wiresim
