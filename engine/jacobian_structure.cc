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
  return s;
}

LinearSolverKind ResolveLinearSolver(const SimulationSettings& s, int num_states) {
  if (s.linear_solver != LinearSolverKind::kAuto) return s.linear_solver;
  const bool known = s.jacobian_lower >= 0 && s.jacobian_upper >= 0;
  if (known && num_states > 200 && 4 * (s.jacobian_lower + s.jacobian_upper + 1) <= num_states)
    return LinearSolverKind::kBand;
  return LinearSolverKind::kDense;
}

}  // namespace wiresim
